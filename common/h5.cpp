// common/h5.h
#include "common/input_file.h"
#include "common/h5.h"

#include <algorithm>
#include <type_traits>
#include <utility>

#include "common/errors.h"

namespace vasotone::h5 {

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = std::exchange(o.id_, -1);
    close_ = o.close_;
  }
  return *this;
}

herr_t Handle::reset() {
  herr_t status = 0;
  if (id_ >= 0 && close_) status = close_(id_);
  id_ = -1;
  return status;
}

QuietErrors::QuietErrors() {
  H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

QuietErrors::~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

void Report::fail(const std::string& what) const {
  const std::string message = prefix + what + suffix;
  if (kind == Kind::io) throw IoError(message);
  throw InputError(message);
}

// ---- Object: attributes ----------------------------------------------------------------------------
namespace {

Handle scalar_space() { return Handle(H5Screate(H5S_SCALAR), H5Sclose); }

// A fixed-length string type of `size` bytes (at least 1), NUL-terminated.
Handle string_type(std::size_t size, Charset cs) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!type.ok() || H5Tset_size(type.get(), std::max<std::size_t>(1, size)) < 0 ||
      H5Tset_strpad(type.get(), H5T_STR_NULLTERM) < 0 ||
      H5Tset_cset(type.get(), cs == Charset::utf8 ? H5T_CSET_UTF8 : H5T_CSET_ASCII) < 0)
    return Handle();
  return type;
}

Handle variable_string_type(Charset cs) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!type.ok() || H5Tset_size(type.get(), H5T_VARIABLE) < 0 ||
      H5Tset_cset(type.get(), cs == Charset::utf8 ? H5T_CSET_UTF8 : H5T_CSET_ASCII) < 0)
    return Handle();
  return type;
}

}  // namespace

std::string Object::attribute_path(const std::string& name) const { return (path_ == "/" ? "/" : path_ + "/") + name; }

bool Object::has_attribute(const std::string& name) const {
  const QuietErrors quiet;
  return H5Aexists(id(), name.c_str()) > 0;
}

void Object::remove_attribute(const std::string& name) const {
  if (H5Adelete(id(), name.c_str()) < 0) fail("cannot remove attribute " + attribute_path(name));
}

void Object::write_attribute(const std::string& name, const std::string& value, Charset cs) const {
  const Handle type = string_type(value.size(), cs), space = scalar_space();
  const Handle a(
      type.ok() && space.ok() ? H5Acreate2(id(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT) : -1,
      H5Aclose);
  std::string buf = value;
  buf.resize(std::max<std::size_t>(1, value.size()), '\0');
  if (!a.ok() || H5Awrite(a.get(), type.get(), buf.data()) < 0) fail("attribute " + attribute_path(name));
}

void Object::write_attribute(const std::string& name, double value) const {
  const Handle space = scalar_space();
  const Handle a(
      space.ok() ? H5Acreate2(id(), name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT) : -1,
      H5Aclose);
  if (!a.ok() || H5Awrite(a.get(), H5T_NATIVE_DOUBLE, &value) < 0) fail("attribute " + attribute_path(name));
}

void Object::write_attribute(const std::string& name, std::int64_t value) const {
  const Handle space = scalar_space();
  const Handle a(space.ok() ? H5Acreate2(id(), name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT) : -1,
                 H5Aclose);
  if (!a.ok() || H5Awrite(a.get(), H5T_NATIVE_INT64, &value) < 0) fail("attribute " + attribute_path(name));
}

Handle Object::open_attribute(const std::string& name) const {
  if (!has_attribute(name)) fail("attribute " + attribute_path(name) + " missing");
  Handle a(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.ok()) fail("attribute " + attribute_path(name) + " unreadable");
  return a;
}

std::string Object::attribute_string(const std::string& name) const {
  const Handle a = open_attribute(name);
  const std::string at = "attribute " + attribute_path(name);
  const Handle ftype(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(ftype.get()) != H5T_STRING) fail(at + " is not a string");
  if (H5Tis_variable_str(ftype.get()) > 0) fail(at + ": variable-length strings not expected");
  std::string buf(H5Tget_size(ftype.get()), '\0');
  const Handle mtype(H5Tcopy(ftype.get()), H5Tclose);
  if (H5Aread(a.get(), mtype.get(), buf.data()) < 0) fail(at + " unreadable");
  return std::string(buf.c_str());
}

double Object::attribute_double(const std::string& name) const {
  const Handle a = open_attribute(name);
  double v = 0;
  if (H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v) < 0) fail("attribute " + attribute_path(name) + " is not a number");
  return v;
}

std::int64_t Object::attribute_int(const std::string& name) const {
  const Handle a = open_attribute(name);
  std::int64_t v = 0;
  if (H5Aread(a.get(), H5T_NATIVE_INT64, &v) < 0) fail("attribute " + attribute_path(name) + " is not an integer");
  return v;
}

// ---- Dataset ---------------------------------------------------------------------------------------
std::vector<hsize_t> Dataset::dims() const {
  const Handle space(H5Dget_space(id()), H5Sclose);
  const int rank = space.ok() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  std::vector<hsize_t> d(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), d.data(), nullptr);
  return d;
}

std::string Dataset::shape() const {
  std::string s;
  for (hsize_t x : dims()) s += (s.empty() ? "" : " x ") + std::to_string(x);
  return s.empty() ? "scalar" : s;
}

hsize_t Dataset::size() const {
  const Handle space(H5Dget_space(id()), H5Sclose);
  const hssize_t n = space.ok() ? H5Sget_simple_extent_npoints(space.get()) : -1;
  return n > 0 ? static_cast<hsize_t>(n) : 0;
}

namespace {
// "float64", "int32", "uint8", "string", ... for messages.
std::string type_name(hid_t type) {
  const H5T_class_t c = H5Tget_class(type);
  const std::size_t bits = 8 * H5Tget_size(type);
  if (c == H5T_FLOAT) return "float" + std::to_string(bits);
  if (c == H5T_INTEGER) return (H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(bits);
  if (c == H5T_STRING) return "string";
  return "a non-numeric type";
}
}  // namespace

// Values are read as stored, never converted between kinds: a double dataset must be IEEE float64 (an integer or
// float32 dataset where doubles are expected is refused, not converted), an integer one an integer type of at most
// T's width and, for an unsigned T, unsigned (widening, as u8 -> int32, is exact).
template <class T>
void Dataset::check_type() const {
  const Handle type(H5Dget_type(id()), H5Tclose);
  if (!type.ok()) fail("dataset " + path() + " unreadable (no type)");
  const H5T_class_t c = H5Tget_class(type.get());
  const std::size_t bytes = H5Tget_size(type.get());
  bool ok = false;
  if constexpr (std::is_floating_point_v<T>) {
    ok = c == H5T_FLOAT && bytes == sizeof(T);
  } else {
    const bool file_signed = H5Tget_sign(type.get()) != H5T_SGN_NONE;
    ok = c == H5T_INTEGER && bytes <= sizeof(T) && (std::is_signed_v<T> || !file_signed) &&
         (bytes < sizeof(T) || file_signed == std::is_signed_v<T>);
  }
  if (!ok) {
    const std::string want = std::is_floating_point_v<T>
                                 ? "float" + std::to_string(8 * sizeof(T))
                                 : (std::is_signed_v<T> ? "int" : "uint") + std::to_string(8 * sizeof(T));
    fail("dataset " + path() + " has type " + type_name(type.get()) + ", expected " + want +
         " (values are not converted between types)");
  }
}

template <class T>
std::vector<T> Dataset::read() const {
  check_type<T>();
  std::vector<T> v(static_cast<std::size_t>(size()));
  if (!v.empty() && H5Dread(id(), Type<T>::native(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    fail("dataset " + path() + " unreadable (truncated file?)");
  return v;
}

std::vector<std::string> Dataset::read_strings() const {
  const Handle type = variable_string_type(Charset::utf8);
  const Handle space(H5Dget_space(id()), H5Sclose);
  const hsize_t n = size();
  std::vector<char*> ptr(static_cast<std::size_t>(n), nullptr);
  if (n > 0 && H5Dread(id(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptr.data()) < 0)
    fail("dataset " + path() + " unreadable (truncated file?)");
  std::vector<std::string> out;
  for (char* c : ptr) out.emplace_back(c ? c : "");
  if (n > 0) H5Dvlen_reclaim(type.get(), space.get(), H5P_DEFAULT, ptr.data());
  return out;
}

template <class T>
void Dataset::write_element(hsize_t k, T value) const {
  const Handle file_space(H5Dget_space(id()), H5Sclose);
  const std::vector<hsize_t> d = dims();
  if (!file_space.ok() || d.empty() || d.size() > 2 || k >= size())
    fail("dataset " + path() + ": no element " + std::to_string(k));
  const hsize_t start[2] = {d.size() == 2 ? k / d[1] : k, d.size() == 2 ? k % d[1] : 0}, one[2] = {1, 1};
  const Handle mem_space(H5Screate_simple(1, one, nullptr), H5Sclose);
  if (H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, one, nullptr) < 0 ||
      H5Dwrite(id(), Type<T>::native(), mem_space.get(), file_space.get(), H5P_DEFAULT, &value) < 0)
    fail("dataset " + path() + ": cannot write element " + std::to_string(k));
}

template <class T>
void Dataset::append(const std::vector<T>& values) const {
  const std::vector<hsize_t> d = dims();
  if (d.size() != 1) fail("dataset " + path() + ": cannot append (not 1-D)");
  if (values.empty()) return;
  const hsize_t start = d[0], n = values.size(), total = start + n;
  if (H5Dset_extent(id(), &total) < 0) fail("dataset " + path() + ": cannot append (not extendible?)");
  const Handle file_space(H5Dget_space(id()), H5Sclose), mem_space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  if (!file_space.ok() || !mem_space.ok() ||
      H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &start, nullptr, &n, nullptr) < 0 ||
      H5Dwrite(id(), Type<T>::native(), mem_space.get(), file_space.get(), H5P_DEFAULT, values.data()) < 0)
    fail("dataset " + path() + ": cannot append " + std::to_string(n) + " values");
}

// ---- Group -----------------------------------------------------------------------------------------
std::string Group::child_path(const std::string& name) const {
  if (!name.empty() && name[0] == '/') return name;
  return (path() == "/" ? "/" : path() + "/") + name;
}

bool Group::exists(const std::string& name) const {
  const QuietErrors quiet;  // "no" is an answer, not an error to print
  std::size_t pos = 0;
  while (true) {
    pos = name.find('/', pos + 1);
    const std::string part = name.substr(0, pos);
    if (H5Lexists(id(), part.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) return true;
  }
}

Group Group::create_group(const std::string& name) const {
  Handle g(H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.ok()) fail("group " + child_path(name));
  return Group(std::move(g), child_path(name), report_);
}

Group Group::open_group(const std::string& name) const {
  if (!exists(name)) fail("group " + child_path(name) + " missing");
  Handle g(H5Gopen2(id(), name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.ok()) fail("cannot open group " + child_path(name));
  return Group(std::move(g), child_path(name), report_);
}

Dataset Group::open(const std::string& name) const {
  if (!exists(name)) fail("dataset " + child_path(name) + " missing");
  Handle ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.ok()) fail("cannot open dataset " + child_path(name));
  return Dataset(std::move(ds), child_path(name), report_);
}

void Group::remove(const std::string& name) const {
  if (H5Ldelete(id(), name.c_str(), H5P_DEFAULT) < 0) fail("cannot remove " + child_path(name));
}

void Group::link_external(const std::string& name, const std::string& file, const std::string& object) const {
  if (H5Lcreate_external(file.c_str(), object.c_str(), id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0)
    fail("cannot link " + child_path(name) + " to " + file + ":" + object);
}

Dataset Group::create_dataset(const std::string& name, hid_t type, hid_t space, Layout layout,
                              const std::vector<hsize_t>& dims) const {
  const std::string at = "dataset " + child_path(name);
  const Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!dcpl.ok() || (!layout.timestamps && H5Pset_obj_track_times(dcpl.get(), 0) < 0)) fail(at);
  const bool filled = !dims.empty() && std::all_of(dims.begin(), dims.end(), [](hsize_t d) { return d > 0; });
  if (layout.extendible) {
    const hsize_t chunk = 256;
    if (dims.size() != 1 || H5Pset_chunk(dcpl.get(), 1, &chunk) < 0) fail(at + " (extendible: 1-D only)");
  } else if (layout.compress && filled) {
    std::vector<hsize_t> chunk = dims;  // one row per chunk (a 1-D dataset: one chunk)
    if (chunk.size() > 1) chunk[0] = 1;
    if (H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()) < 0 || H5Pset_shuffle(dcpl.get()) < 0 ||
        H5Pset_deflate(dcpl.get(), 6) < 0)
      fail(at);
  }
  Handle ds(
      type >= 0 && space >= 0 ? H5Dcreate2(id(), name.c_str(), type, space, H5P_DEFAULT, dcpl.get(), H5P_DEFAULT) : -1,
      H5Dclose);
  if (!ds.ok()) fail(at);
  return Dataset(std::move(ds), child_path(name), report_);
}

template <class T>
Dataset Group::write(const std::string& name, const std::vector<T>& data, const std::vector<hsize_t>& dims,
                     Layout layout) const {
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  VASOTONE_EXPECT(n == data.size() && !dims.empty());
  const std::vector<hsize_t> unlimited(dims.size(), H5S_UNLIMITED);
  const Handle space(
      H5Screate_simple(static_cast<int>(dims.size()), dims.data(), layout.extendible ? unlimited.data() : nullptr),
      H5Sclose);
  Dataset ds = create_dataset(name, Type<T>::file(), space.get(), layout, dims);
  if (n > 0 && H5Dwrite(ds.id(), Type<T>::native(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail("dataset " + ds.path());
  return ds;
}

Dataset Group::write_text(const std::string& name, const std::string& value, Charset cs, Layout layout) const {
  const Handle type = string_type(value.size(), cs), space = scalar_space();
  Dataset ds = create_dataset(name, type.get(), space.get(), layout, {});
  std::string buf = value;
  buf.resize(std::max<std::size_t>(1, value.size()), '\0');
  if (H5Dwrite(ds.id(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0) fail("dataset " + ds.path());
  return ds;
}

Dataset Group::write_strings(const std::string& name, const std::vector<std::string>& values, Charset cs, Layout layout,
                             bool scalar) const {
  VASOTONE_EXPECT(!scalar || values.size() == 1);
  const hsize_t n = values.size();
  const Handle type = variable_string_type(cs);
  const Handle space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
  Dataset ds = create_dataset(name, type.get(), space.get(), layout, {});
  std::vector<const char*> ptr;
  for (const auto& s : values) ptr.push_back(s.c_str());
  if (!ptr.empty() && H5Dwrite(ds.id(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptr.data()) < 0)
    fail("dataset " + ds.path());
  return ds;
}

// ---- File ------------------------------------------------------------------------------------------
File File::open(const std::string& path, Mode mode, Report report, const std::string& failure, hid_t fapl) {
  check_file_name(path, "HDF5 file");
  if (report.prefix.empty()) report.prefix = path + ": ";
  Handle f(H5Fopen(path.c_str(), mode == Mode::read ? H5F_ACC_RDONLY : H5F_ACC_RDWR, fapl), H5Fclose);
  if (!f.ok()) {
    if (!failure.empty()) Report{report.kind, "", ""}.fail(failure);
    report.fail("cannot open the file");
  }
  return File(std::move(f), path, std::make_shared<const Report>(std::move(report)));
}

File File::create(const std::string& path, Report report, const std::string& failure, hid_t fapl) {
  check_file_name(path, "HDF5 file");
  if (report.prefix.empty()) report.prefix = path + ": ";
  const Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  Handle f(fcpl.ok() ? H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl) : -1, H5Fclose);
  if (!f.ok()) {
    if (!failure.empty()) Report{report.kind, "", ""}.fail(failure);
    report.fail("cannot create the file");
  }
  return File(std::move(f), path, std::make_shared<const Report>(std::move(report)));
}

void File::flush(const std::string& failure) const {
  if (H5Fflush(id(), H5F_SCOPE_GLOBAL) >= 0) return;
  if (!failure.empty()) Report{report().kind, "", ""}.fail(failure);
  fail("flush failed");
}

namespace {
herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->emplace_back(name);
  return 0;
}
}  // namespace

std::vector<std::string> File::link_names(const std::string& failure) const {
  std::vector<std::string> names;
  if (H5Lvisit(id(), H5_INDEX_NAME, H5_ITER_INC, collect_name, &names) >= 0) return names;
  if (!failure.empty()) Report{report().kind, "", ""}.fail(failure);
  fail("cannot list its objects (damaged file?)");
}

void File::close() {
  if (h_.reset() < 0) fail("closing the file");
}

bool is_hdf5(const std::string& path) { return H5Fis_hdf5(path.c_str()) > 0; }

// The element types of Type<T>.
template std::vector<double> Dataset::read<double>() const;
template std::vector<std::int32_t> Dataset::read<std::int32_t>() const;
template std::vector<std::int64_t> Dataset::read<std::int64_t>() const;
template std::vector<std::uint8_t> Dataset::read<std::uint8_t>() const;
template void Dataset::check_type<double>() const;
template void Dataset::check_type<std::int32_t>() const;
template void Dataset::check_type<std::int64_t>() const;
template void Dataset::check_type<std::uint8_t>() const;
template void Dataset::write_element<double>(hsize_t, double) const;
template void Dataset::append<double>(const std::vector<double>&) const;
template void Dataset::write_element<std::int32_t>(hsize_t, std::int32_t) const;
template void Dataset::write_element<std::int64_t>(hsize_t, std::int64_t) const;
template void Dataset::write_element<std::uint8_t>(hsize_t, std::uint8_t) const;
template Dataset Group::write<double>(const std::string&, const std::vector<double>&, const std::vector<hsize_t>&,
                                      Layout) const;
template Dataset Group::write<std::int32_t>(const std::string&, const std::vector<std::int32_t>&,
                                            const std::vector<hsize_t>&, Layout) const;
template Dataset Group::write<std::int64_t>(const std::string&, const std::vector<std::int64_t>&,
                                            const std::vector<hsize_t>&, Layout) const;
template Dataset Group::write<std::uint8_t>(const std::string&, const std::vector<std::uint8_t>&,
                                            const std::vector<hsize_t>&, Layout) const;

}  // namespace vasotone::h5
