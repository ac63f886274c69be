// Checkpoint records of table builds (offline/tables/checkpoint.h).
#include "offline/tables/checkpoint.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/errors.h"
#include "common/hash.h"
#include "common/input_file.h"

namespace vasotone::offline {

namespace {
constexpr char kMagic[8] = {'V', 'T', 'C', 'K', 'P', 'T', '0', '1'};
constexpr std::uint32_t kRecordMagic = 0x31524b43u;

std::size_t n_doubles(const CheckpointLayout& L) {
  // c_no, c_ros, lambda_a, lambda_s, sweep p, sweep A, then 11 scalars: fit[4], rms, 3 media means,
  // unloaded area, seconds, has_transient (0/1); then transient weights and their rms
  return 2 * std::size_t(L.n_nodes) + 2 * std::size_t(L.n_elements) + 2 * std::size_t(L.n_sweep) + 11 +
         table::kTransientRates + 1 + 1 + table::kMaxTransientRows * table::kTransientRates;
}

void put(std::vector<char>& buf, const void* p, std::size_t n) {
  const char* c = static_cast<const char*>(p);
  buf.insert(buf.end(), c, c + n);
}
void put_doubles(std::vector<char>& buf, const std::vector<double>& v, int n, const char* what) {
  if (static_cast<int>(v.size()) != n)
    throw std::logic_error(std::string("checkpoint: point field ") + what + " has the wrong size");
  put(buf, v.data(), v.size() * sizeof(double));
}
}  // namespace

std::size_t CheckpointLayout::record_bytes() const {
  return 4 + 4 + n_doubles(*this) * sizeof(double) + table::kStatsColumns * 4 + 8;
}

std::uint64_t checkpoint_key(const std::string& hashed_canonical, const table::Grid& g, int n_nodes, int n_elements,
                             int n_sweep) {
  const std::string text = "schema " + std::to_string(table::kSchemaVersion) + "\n" + hashed_canonical + g.canonical() +
                           std::to_string(n_nodes) + " " + std::to_string(n_elements) + " " + std::to_string(n_sweep);
  return hash::fnv1a(text.data(), text.size());
}

std::vector<CheckpointRecord> read_checkpoint(const std::string& path, const CheckpointLayout& L,
                                              std::size_t* valid_bytes) {
  std::vector<CheckpointRecord> out;
  if (valid_bytes) *valid_bytes = 0;
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return out;                                      // none yet
  const std::string all = read_bounded_file(path, "checkpoint", std::size_t{1} << 40);  // regular files only
  if (all.size() < L.header_bytes()) return out;  // torn header: treated as empty
  std::uint64_t key = 0;
  std::memcpy(&key, all.data() + 8, 8);
  if (std::memcmp(all.data(), kMagic, 8) != 0 || key != L.key)
    throw InputError("checkpoint " + path +
                     " belongs to another build (different parameters, grid or mesh): delete it, or pass --fresh");
  std::size_t pos = L.header_bytes();
  const std::size_t rb = L.record_bytes(), nd = n_doubles(L);
  while (pos + rb <= all.size()) {
    const char* r = all.data() + pos;
    std::uint32_t magic;
    std::memcpy(&magic, r, 4);
    std::uint64_t sum;
    std::memcpy(&sum, r + rb - 8, 8);
    if (magic != kRecordMagic || hash::fnv1a(r, rb - 8) != sum) break;  // torn or damaged: stop here
    CheckpointRecord rec;
    std::int32_t index;
    std::memcpy(&index, r + 4, 4);
    rec.index = index;
    std::vector<double> d(nd);
    std::memcpy(d.data(), r + 8, nd * sizeof(double));
    std::int32_t s[table::kStatsColumns];
    std::memcpy(s, r + 8 + nd * sizeof(double), sizeof s);
    auto take = [&, k = std::size_t(0)](int n) mutable {
      std::vector<double> v(d.begin() + k, d.begin() + k + n);
      k += n;
      return v;
    };
    table::PointData& P = rec.data;
    P.c_no = take(L.n_nodes);
    P.c_ros = take(L.n_nodes);
    P.lambda_a = take(L.n_elements);
    P.lambda_s = take(L.n_elements);
    P.sweep_pressure = take(L.n_sweep);
    P.sweep_area = take(L.n_sweep);
    const auto tail = take(11);
    const auto tr = take(table::kTransientRates + 1);
    const auto rows = take(1 + table::kMaxTransientRows * table::kTransientRates);
    P.transient_rows = static_cast<int>(rows[0]);
    std::copy(rows.begin() + 1, rows.end(), &P.transient_row_weights[0][0]);
    P.has_transient = tail[10] != 0.0;
    std::copy(tr.begin(), tr.begin() + table::kTransientRates, P.transient_weights);
    P.transient_rms = tr[table::kTransientRates];
    P.fit = Eq27::from_array({tail[0], tail[1], tail[2], tail[3]});
    P.fit_rms = tail[4];
    P.media.no_ratio = tail[5];
    P.media.ros_ratio = tail[6];
    P.media.lambda_a = tail[7];
    P.unloaded_area = tail[8];
    rec.seconds = tail[9];
    P.stats = {s[0], s[1], s[2], s[3]};
    out.push_back(std::move(rec));
    pos += rb;
  }
  if (valid_bytes) *valid_bytes = pos;
  return out;
}

int checkpoint_record_count(const std::string& path, const CheckpointLayout& L) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0 || st.st_size < static_cast<off_t>(L.header_bytes())) return 0;
  return static_cast<int>((static_cast<std::size_t>(st.st_size) - L.header_bytes()) / L.record_bytes());
}

CheckpointWriter::CheckpointWriter(const std::string& path, const CheckpointLayout& L) : path_(path), layout_(L) {
  std::size_t valid = 0;
  read_checkpoint(path, L, &valid);  // throws for another build's file
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);  // never a symlink
  if (fd_ < 0) throw IoError("checkpoint " + path + ": cannot open for writing: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw IoError("checkpoint " + path + " is not a regular file");
  }
  if (valid < L.header_bytes()) {
    // New (or torn-header) file: write the header.
    char header[16];
    std::memcpy(header, kMagic, 8);
    std::memcpy(header + 8, &L.key, 8);
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, header, 16, 0) != 16)
      throw InputError("checkpoint " + path + ": cannot write the header");
    valid = 16;
  } else if (::ftruncate(fd_, static_cast<off_t>(valid)) != 0) {  // drop a torn record
    throw InputError("checkpoint " + path + ": cannot truncate the torn tail");
  }
  if (::lseek(fd_, static_cast<off_t>(valid), SEEK_SET) < 0) throw InputError("checkpoint " + path + ": seek failed");
}

CheckpointWriter::~CheckpointWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void CheckpointWriter::append(int index, const table::PointData& P, double seconds) {
  const CheckpointLayout& L = layout_;
  std::vector<char> buf;
  buf.reserve(L.record_bytes());
  const std::uint32_t magic = kRecordMagic;
  const std::int32_t idx = index;
  put(buf, &magic, 4);
  put(buf, &idx, 4);
  put_doubles(buf, P.c_no, L.n_nodes, "c_no");
  put_doubles(buf, P.c_ros, L.n_nodes, "c_ros");
  put_doubles(buf, P.lambda_a, L.n_elements, "lambda_a");
  put_doubles(buf, P.lambda_s, L.n_elements, "lambda_s");
  put_doubles(buf, P.sweep_pressure, L.n_sweep, "sweep_pressure");
  put_doubles(buf, P.sweep_area, L.n_sweep, "sweep_area");
  const Eq27::Array fit = P.fit.to_array();
  const double tail[11] = {fit[0],            fit[1],             fit[2],
                           fit[3],            P.fit_rms,          P.media.no_ratio,
                           P.media.ros_ratio,  P.media.lambda_a, P.unloaded_area,
                           seconds,           P.has_transient ? 1.0 : 0.0};
  put(buf, tail, sizeof tail);
  put(buf, P.transient_weights, sizeof P.transient_weights);
  put(buf, &P.transient_rms, sizeof(double));
  const double n_rows = P.transient_rows;
  put(buf, &n_rows, sizeof(double));
  put(buf, &P.transient_row_weights[0][0], sizeof P.transient_row_weights);
  const std::int32_t s[table::kStatsColumns] = {P.stats.tone_iterations, P.stats.chem_iterations, P.stats.fe_iterations,
                                                P.stats.fit_evaluations};
  put(buf, s, sizeof s);
  const std::uint64_t sum = hash::fnv1a(buf.data(), buf.size());
  put(buf, &sum, 8);
  if (buf.size() != L.record_bytes()) throw std::logic_error("checkpoint: record size mismatch");
  std::size_t written = 0;
  while (written < buf.size()) {
    const ssize_t n = ::write(fd_, buf.data() + written, buf.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError("checkpoint " + path_ + ": write failed: " + std::strerror(errno) + " (disk full?)");
    }
    written += static_cast<std::size_t>(n);
  }
  ::fsync(fd_);
}

}  // namespace vasotone::offline
