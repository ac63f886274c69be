// Data checksum of table files (common/table/table_io.h, docs/tables.md "Integrity"): XXH64 over every dataset of
// the file, in the fixed order of their full paths, each as its stored bytes (little-endian file types) with
// its path, type and shape. Variable-length strings are hashed by their characters.
#include "common/table/table_checksum.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <vector>

#include <fmt/format.h>

#include "common/errors.h"
#include "common/hash.h"

namespace vasotone::table {

namespace {

// Hash of a chunked dataset's stored chunks (compressed bytes as written, with each chunk's filter mask), in
// the order of the chunk grid: no decompression, so a read of the table verifies it in milliseconds.
bool hash_chunks(hid_t ds, const std::vector<hsize_t>& dims, std::uint64_t& h) {
  const h5::Handle dcpl(H5Dget_create_plist(ds), H5Pclose);
  std::vector<hsize_t> chunk(dims.size(), 0);
  const bool chunked =
      H5Pget_layout(dcpl.get()) == H5D_CHUNKED &&
      H5Pget_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()) == static_cast<int>(dims.size());
  if (!chunked || dims.empty()) return false;
  std::vector<hsize_t> count(dims.size()), offset(dims.size(), 0);
  double n_chunks = 1;
  for (std::size_t d = 0; d < dims.size(); ++d) {
    if (chunk[d] == 0) return false;
    count[d] = (dims[d] + chunk[d] - 1) / chunk[d];
    n_chunks *= double(count[d]);
  }
  if (n_chunks > 1e7) throw InputError("more than 1e7 chunks");
  std::string record;
  std::vector<unsigned char> buf;
  for (long long c = 0; c < static_cast<long long>(n_chunks); ++c) {
    long long rest = c;
    for (std::size_t d = dims.size(); d-- > 0;) {
      offset[d] = static_cast<hsize_t>(rest % static_cast<long long>(count[d])) * chunk[d];
      rest /= static_cast<long long>(count[d]);
    }
    hsize_t bytes = 0;
    if (H5Dget_chunk_storage_size(ds, offset.data(), &bytes) < 0) bytes = 0;  // unallocated chunk
    if (bytes > kMaxDatasetBytes) throw InputError("a chunk larger than " + std::to_string(kMaxDatasetBytes >> 20) + " MiB");
    std::uint32_t filters = 0;
    buf.resize(static_cast<std::size_t>(bytes));
    if (bytes > 0 && H5Dread_chunk(ds, H5P_DEFAULT, offset.data(), &filters, buf.data()) < 0)
      throw InputError("a chunk is unreadable (truncated file?)");
    record += fmt::format("{}:{}:{:016x},", static_cast<unsigned long long>(bytes), filters,
                          hash::xxh64(buf.data(), buf.size()));
  }
  h = hash::xxh64(record.data(), record.size());
  return true;
}

// Appends one dataset's line (path, type size, rank, content hash, dims) to `record`; false for a group.
bool dataset_record(hid_t file, const std::string& name, const std::string& path, std::string& record) {
  const h5::Handle handle(H5Oopen(file, name.c_str(), H5P_DEFAULT), H5Oclose);
  const hid_t obj = handle.get();
  if (obj < 0) throw InputError("table " + path + ": cannot open " + name + " to checksum it (damaged file?)");
  if (H5Iget_type(obj) != H5I_DATASET) return false;
  const h5::Handle type_handle(H5Dget_type(obj), H5Tclose), space_handle(H5Dget_space(obj), H5Sclose);
  const hid_t type = type_handle.get(), space = space_handle.get();
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  const std::size_t size = H5Tget_size(type);
  const bool vstr = H5Tis_variable_str(type) > 0;
  std::uint64_t h = 0;
  std::string fail;
  bool chunked = false;
  if (n < 0 || rank < 0 || size == 0) {
    fail = "unreadable shape or type";
  } else if (!vstr && static_cast<double>(n) * static_cast<double>(size) > double(kMaxDatasetBytes)) {
    fail = "larger than " + std::to_string(kMaxDatasetBytes >> 20) + " MiB";
  } else if (vstr) {
    std::vector<char*> s(static_cast<std::size_t>(n), nullptr);
    if (n > 0 && H5Dread(obj, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()) < 0) fail = "unreadable (truncated file?)";
    std::string all;
    for (char* c : s) {
      const std::string v = c ? c : "";
      all += std::to_string(v.size()) + ":" + v;
    }
    if (fail.empty() && n > 0) H5Dvlen_reclaim(type, space, H5P_DEFAULT, s.data());
    h = hash::xxh64(all.data(), all.size());
  } else if (H5Tdetect_class(type, H5T_VLEN) > 0 || H5Tdetect_class(type, H5T_REFERENCE) > 0) {
    fail = "of a type vasotone does not write";
  } else {
    try {
      chunked = hash_chunks(obj, dims, h);
    } catch (const InputError& e) {
      fail = e.what();
    }
    if (fail.empty() && !chunked) {  // contiguous or compact: the stored bytes as read in the file's own type
      std::vector<unsigned char> bytes(static_cast<std::size_t>(n) * size);
      if (n > 0 && H5Dread(obj, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()) < 0)
        fail = "unreadable (truncated file?)";
      h = hash::xxh64(bytes.data(), bytes.size());
    }
  }
  if (!fail.empty()) throw InputError("table " + path + ": dataset " + name + " " + fail);
  record += name + fmt::format("|{}|{}|{}{:016x}|", size, rank, chunked ? "chunks:" : "", h);
  for (hsize_t d : dims) record += std::to_string(d) + ",";
  record += "\n";
  return true;
}

}  // namespace

std::string data_checksum(const h5::File& file) {
  const std::string& path = file.name();
  std::vector<std::string> names = file.link_names("table " + path + ": cannot list its datasets (damaged file?)");
  std::sort(names.begin(), names.end());
  std::string record;
  for (const auto& n : names) dataset_record(file.id(), "/" + n, path, record);
  return fmt::format("xxh64:{:016x}", hash::xxh64(record.data(), record.size()));
}

bool accept_table_without_checksum() {
  // Schema 2 requires /data_checksum (schema-1 tables, which predate it, are refused by their version).
  return false;
}

}  // namespace vasotone::table
