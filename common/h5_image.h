#pragma once
// HDF5 files built in memory and written out with checked system calls: HDF5's own disk writes cannot report
// a full disk cleanly (its error paths leave the file open and the library crashes at exit), so every vasotone
// HDF5 output (tables, run results) is assembled with the core driver and saved by save_h5_image.
#include <string>

#include "common/h5.h"

namespace vasotone {

// A file access property list for an in-memory file (core driver, no backing store) with strong close. The
// file format stays the earliest one: an image of a 1.8-format file taken while it is open carries the
// "open for writing" superblock flags and cannot be opened afterwards (HDF5 1.10).
h5::Handle in_memory_fapl();
// Flushes `file` and writes its image to `path` (created if missing; a symlink there is refused): IoError naming `shown` (the
// final name) if the image cannot be taken or written whole (disk full, quota, I/O error).
void save_h5_image(const h5::File& file, const std::string& path, const std::string& shown);

}  // namespace vasotone
