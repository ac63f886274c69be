#pragma once
// Integrity of table files (docs/tables.md, "Integrity"): the data checksum every table writer stores as the
// root attribute /data_checksum and every reader verifies. The declarations that need no HDF5 type are in
// common/table/table_io.h; this header adds the ones taking an open file.
#include <string>

#include "common/h5.h"
#include "common/table/table_io.h"

namespace vasotone::table {

// Checksum of every dataset of the open file: "xxh64:" + 16 hex digits. InputError naming the file and
// dataset if a dataset cannot be read or is larger than kMaxDatasetBytes.
std::string data_checksum(const h5::File& file);

}  // namespace vasotone::table
