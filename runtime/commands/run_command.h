#pragma once
// `vasotone run SCENARIO.toml [--full] [--table FILE | --tables DIR [--build-tables]] [--fallback full|error] [--out
// DIR]`: a paper study on the slow time scale (issue 6), on the tables (fast) or the full FE model (app/run_command.cpp
// binds and prints).
#include <string>

#include "common/json.h"
#include "common/parameters.h"
#include "runtime/commands/command_input.h"
#include "runtime/local/local_model.h"
#include "runtime/output/run_output.h"
#include "runtime/coupling/scenario_runner.h"
#include "runtime/local/table_store.h"

namespace vasotone::commands {

struct RunOptions {
  ConfigInput input;             // input.config: a preset applied before the scenario file
  std::string scenario;          // the scenario file (a config file with a [scenario] section)
  std::string table;             // empty: the table store's table of each segment's parameters
  std::string tables;            // the table store folder (--tables); empty: $VASOTONE_TABLES or tables/
  std::string out_dir;           // empty: out/<scenario name>
  Fallback fallback = Fallback::Full;  // "full" | "error": when the table does not cover a query
  bool full = false;             // the full FE local model at every evaluation (needs full_factory)
  bool build_tables = false;     // build a missing table of a segment into the store first (needs build_table)
  TableBuilder build_table;      // empty without the FE model
  std::string build_grid;        // the grid of those builds; empty: the store's (default_store_grid)
  // Under an MPI launcher (offline::distribute_run): this process's rank and the number of ranks. The ranks share
  // --build-tables' builds (required then); rank > 0 stops once every segment has its local model (no run, no
  // outputs, no lines: RunResult::helper_rank), rank 0 runs the study.
  int rank = 0, ranks = 1;
  bool allow_long = false;       // run a study estimated at over an hour or 4 GiB anyway
  bool write_outputs = true;     // false: no out/ folder, checkpoints or results files (the Python module)
  bool own_signals = true;       // SIGINT / SIGTERM handlers for the run; false: stop on interrupt_requested()
                                 // (common/interrupt.h) alone (the Python module)
  LocalModelFactory full_factory;  // empty without the FE model
  LineSink note;                 // the one-line summary before the run
  LineSink notify;               // the local model's notes (a fallback taken, ...)
  LineSink progress;             // one line per slow step
};

struct RunResult {
  Parameters parameters;
  ScenarioResult scenario;
  RunOutputPaths paths;  // results.h5 + slow.csv (or the -incomplete pair)
  int signal = 0;        // SIGINT / SIGTERM that stopped the run, 0 if none
  bool helper_rank = false;  // rank > 0 of an MPI launch: it helped build the tables and ran nothing
  // 0 complete; 128 + signal when interrupted; 2 when bad input stopped it mid-run; 1 otherwise.
  int exit_code() const;
};

// SIGINT / SIGTERM during the slow steps stop the run after the current step (handlers restored on return; with
// own_signals), as does interrupt_requested(); a checkpoint (results-incomplete.h5) every few seconds of computing
// (with write_outputs). Throws InputError / IoError before the run.
RunResult run_study(const RunOptions& o);
Json run_json(const RunResult& r);
std::string run_text(const RunResult& r);

}  // namespace vasotone::commands
