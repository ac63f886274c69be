#pragma once
// The table store (issue 26, docs/tables.md "The table store"): the tables of a folder found by the parameter
// hash they were built with (table::parameter_hash, common/table/table_io.h), so that every active segment with an
// artery of its own (network.segments.NAME.local) finds its table. The folder is `--tables DIR`, else
// $VASOTONE_TABLES, else the folder of the shipped table (default_table_path(), runtime/local/local_model.h).
// A table for hash H is looked for as DIR/H.h5 first, then among every other *.h5 of DIR by its /parameter_hash
// attribute (two or more of them with H are refused: InputError naming them); the hashes read are cached per process
// (keyed by path, size and modification time).
#include <functional>
#include <string>
#include <vector>

#include "common/parameters.h"

namespace vasotone {

// $VASOTONE_TABLES if set, else the folder of default_table_path().
std::string default_table_store();

class TableStore {
 public:
  explicit TableStore(std::string dir) : dir_(std::move(dir)) {}
  const std::string& dir() const { return dir_; }
  // The table of the store built with parameter hash `hash`, or empty when there is none. A file that is not
  // a readable table is skipped (the table model reports a damaged file when it is used). InputError when DIR/HASH.h5
  // is missing and several other files carry the hash.
  std::string find(const std::string& hash) const;
  // Where a table for `hash` is built into: DIR/HASH.h5.
  std::string path_for(const std::string& hash) const { return dir_ + "/" + hash + ".h5"; }

 private:
  std::string dir_;
};

// The commands that build the table of a segment's parameters into the store (steady points, then the
// reduced transient model: docs/tables.md), as one shell line: `vasotone tables build GRID --set ... --out
// FILE && vasotone tables train GRID --set ... --table FILE`, with every local-model key that differs from the
// grid's defaults as a --set (table_build_sets). grid is the grid file (pipelines/grids/fast.toml of the source
// tree).
std::string table_build_command(const Parameters& segment_params, const std::string& grid, const std::string& out);
// Those --set assignments ("section.key=value", config units): every hashed key whose value differs from what a
// build of `grid` gives without them (the defaults with the grid's own `set` list), so the table built with them
// has the segment's parameter hash.
std::vector<std::string> table_build_sets(const Parameters& segment_params, const std::string& grid);
// Builds the table of `grid` with those assignments into `out` (steady points, then the reduced transient model):
// the FE executable's hook (`run --build-tables`), empty without the FE model.
using TableBuilder =
    std::function<void(const std::vector<std::string>& sets, const std::string& grid, const std::string& out)>;
// The grid the store's tables are built on: pipelines/grids/fast.toml beside the shipped table's folder (issue 26
// item 3: about 5 min a table on 2 cores; tables/default.h5 itself is built on pipelines/grids/default.toml).
std::string default_store_grid();
// The minutes a build of `grid` (points on `ranks` MPI ranks, then the training on 2 threads) takes on an idle
// 2-core machine, from the measured costs of the default and the fast grid's builds (docs/tables.md sections 10,
// 10.1: per steady point, per training schedule run); 0 when the grid cannot be read.
double estimated_build_minutes(const std::string& grid, int ranks);

}  // namespace vasotone
