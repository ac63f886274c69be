#pragma once
// `vasotone tables build [GRID.toml] [--out FILE.h5 | --tables DIR] [--shard K/N] [--fresh]` (also under mpirun -np N)
// and `vasotone tables train [GRID] [--table FILE | --tables DIR]` (without a file: the table store's, by hash): the table commands that run the full FE model (docs/tables.md; the
// others are runtime/commands/tables_command.h). app/fe/tables_build_command.cpp binds the options and prints.
#include <memory>
#include <string>
#include <vector>

#include "common/json.h"
#include "common/table/table_io.h"
#include "offline/tables/builder.h"
#include "offline/tables/parallel.h"
#include "runtime/commands/command_input.h"
#include "runtime/reduced/reduced_transient_data.h"

namespace vasotone::commands {

// The parameters of a build from grid file g: defaults + --config, then the grid's `set` list, then --set (the
// command line's win).
Parameters load_with_grid(const ConfigInput& input, const table::GridFile& g);

struct TablesBuildOptions {
  ConfigInput input;
  std::string grid_file, out;  // empty grid: the store's (default_store_grid); empty out: the store's file for the
                               // build's parameter hash (runtime/local/table_store.h)
  std::string tables;          // the store folder for an empty out (empty: default_table_store)
  std::string shard;   // K/N; empty: every point
  bool fresh = false;  // discard checkpoints of an earlier run instead of resuming
  LineSink log;        // progress lines (every rank's own)
  std::shared_ptr<offline::Communicator> comm;  // the ranks that share the points; null: world_communicator()
};

struct TablesBuildResult {
  std::string file, parameter_hash;
  int rank = 0, ranks = 1;  // this process's MPI rank (only rank 0 reports) and the number of ranks
  offline::BuildSummary summary;
};

// Collective under mpirun. Throws InputError (grid file, options), SolverError (a point failed).
TablesBuildResult run_tables_build(const TablesBuildOptions& o);
Json tables_build_json(const TablesBuildResult& r);
std::string tables_build_text(const TablesBuildResult& r);

// `tables train GRID --table FILE`: the reduced transient model of a complete table (docs/tables.md section 7.1).
struct TablesTrainOptions {
  ConfigInput input;
  std::string grid_file, table;  // empty: as TablesBuildOptions (the store's grid; the store's file of the hash)
  std::string tables;            // the store folder for an empty table
  int threads = 2, chemistry_modes = 30;
  LineSink log;  // progress lines
};

struct TablesTrainResult {
  std::string file;
  table::Grid grid;                       // the table's axes (variant names)
  std::vector<ReducedVariant> variants;   // written to FILE's /reduced
  double seconds = 0;
};

// Throws InputError when the table is incomplete or was built with other parameters or axes.
TablesTrainResult run_tables_train(const TablesTrainOptions& o);
Json tables_train_json(const TablesTrainResult& r);
std::string tables_train_text(const TablesTrainResult& r);

}  // namespace vasotone::commands
