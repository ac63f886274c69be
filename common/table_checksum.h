#pragma once
// Integrity of table files (docs/tables.md, "Integrity"): the data checksum every table writer stores as the
// root attribute /data_checksum and every reader verifies. The declarations that need no HDF5 type are in
// common/table_io.h; this header adds the ones taking an open file.
#include <hdf5.h>

#include <string>

#include "common/table_io.h"

namespace vasotone::table {

// Checksum of every dataset of the open file (path only names it in messages): "xxh64:" + 16 hex digits.
// InputError naming the file and dataset if a dataset cannot be read or is larger than kMaxDatasetBytes.
std::string data_checksum(hid_t file, const std::string& path);

}  // namespace vasotone::table
