#pragma once
// Append-only checkpoint of a table build: one fixed-size binary record per finished grid point, each
// with its own checksum, behind a header that names the build (a hash of the parameters, the grid and
// the array sizes). A build killed at any moment leaves at most one torn record at the end, which the
// reader drops (and the writer truncates away before appending). Records carry the exact doubles, so a
// resumed build assembles a table bitwise equal to an uninterrupted one.
//
// File layout (little-endian, native doubles):
//   header : "VTCKPT01" (8 bytes), uint64 build key
//   record : uint32 0x31524b43 ("CKR1"), int32 point index, n_double doubles, kStatsColumns int32,
//            uint64 FNV-1a of everything in the record before it
#include <cstdint>
#include <string>
#include <vector>

#include "common/table/table_io.h"

namespace vasotone::offline {

struct CheckpointLayout {
  int n_nodes = 0, n_elements = 0, n_sweep = 0;
  std::uint64_t key = 0;  // build key: parameters, grid, sizes
  std::size_t record_bytes() const;
  std::size_t header_bytes() const { return 16; }
};

// Build key of a table build.
std::uint64_t checkpoint_key(const std::string& hashed_canonical, const table::Grid& g, int n_nodes, int n_elements,
                             int n_sweep);

struct CheckpointRecord {
  int index = -1;
  table::PointData data;
  double seconds = 0;
};

// Every valid record of `path` (empty if the file does not exist). InputError if the header belongs to
// another build. *valid_bytes receives the length of the valid prefix.
std::vector<CheckpointRecord> read_checkpoint(const std::string& path, const CheckpointLayout& layout,
                                              std::size_t* valid_bytes = nullptr);
// Number of complete records, from the file size alone (progress of other ranks).
int checkpoint_record_count(const std::string& path, const CheckpointLayout& layout);

class CheckpointWriter {
 public:
  // Opens `path` for appending: creates it with a header, or truncates it to its valid prefix.
  CheckpointWriter(const std::string& path, const CheckpointLayout& layout);
  ~CheckpointWriter();
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;
  // Appends one record and flushes it to the operating system (fflush + fsync).
  void append(int index, const table::PointData& d, double seconds);

 private:
  std::string path_;
  CheckpointLayout layout_;
  int fd_ = -1;
};

}  // namespace vasotone::offline
