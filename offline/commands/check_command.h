#pragma once
// `vasotone check consistency [--table FILE] [--scenario FILE ...] [--points K] [--seed S] [--json|--markdown]`
// (issue 7): runs each scenario on the table path and on the full FE path (the scenario runner with the two
// LocalModel implementations, as `vasotone run` and `vasotone run --full` do), compares the runs
// (runtime/analysis/consistency.h) and, with --points, the table against full FE solves at random off-grid points.
// Exit 0 when every comparison passes, 1 otherwise, 2 when it refuses (InputError: a table built with other
// parameters, an unreadable or incomplete table, bad input). app/fe/check_command.cpp binds and prints.
#include <cstdint>
#include <string>
#include <vector>

#include "common/json.h"
#include "common/table/table_io.h"
#include "runtime/commands/command_input.h"
#include "runtime/analysis/consistency.h"
#include "runtime/local/local_model.h"

namespace vasotone::commands {

struct ConsistencyOptions {
  ConfigInput input;  // input.config must be empty (scenarios come with --scenario); input.sets apply to all
  std::string table_file;          // empty: the shipped tables/default.h5
  Fallback fallback = Fallback::Full;  // table path: "full" | "error"
  std::vector<std::string> scenarios;  // empty: every pipelines/scenarios/*.toml
  int points = 0;                  // random off-grid point checks
  std::uint64_t seed = 1;
  bool points_only = false, allow_long = false;
  LocalModelFactory full_factory;  // the full FE model (required)
  LineSink log;                    // progress, notes and verdict lines (stderr)
  LineSink progress;               // one line per slow step (VASOTONE_VERBOSE); empty: none
};

// The table of a check, as the report names it.
struct CheckedTable {
  std::string path, sha;
  table::TableData t;
};

struct ScenarioReport {
  std::string file;
  consistency::RunComparison cmp;
  std::size_t steps = 0;
  double seconds_table = 0, seconds_full = 0;
  int iterations_table = 0, iterations_full = 0;
  int table_steps_on_full = 0;     // slow steps in which the table path handed a segment to the full model
  std::vector<std::string> notes;  // the table path's fallback notes
};

struct PointReport {
  consistency::PointQuery q;
  std::string variant;
  consistency::PointResult r;
  LocalResponse table, full;
};

struct ConsistencyResult {
  CheckedTable ct;
  int points = 0;  // requested
  std::uint64_t seed = 1;
  std::vector<ScenarioReport> reports;
  std::vector<PointReport> prs;
  consistency::PointThresholds pth;
  consistency::PointResult worst;  // the largest differences over the points
  bool points_pass = true, all_pass = true;
  int exit_code() const { return all_pass ? 0 : 1; }
};

ConsistencyResult run_consistency(const ConsistencyOptions& o);
Json consistency_json(const ConsistencyResult& r);
std::string consistency_text(const ConsistencyResult& r);
std::string consistency_markdown(const ConsistencyResult& r);  // docs/consistency.md

}  // namespace vasotone::commands
