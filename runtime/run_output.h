#pragma once
// Outputs of `vasotone run`: one HDF5 file (slow-time series, the fast-time waveforms of every slow step,
// the effective parameters embedded) and a CSV of the slow-time series. Both are written under a
// temporary name and renamed when complete; a run that failed part-way is written as
// results-incomplete.h5 / slow-incomplete.csv with complete = 0, so it never looks like a finished run.
#include <string>

#include "common/json.h"
#include "common/parameters.h"
#include "runtime/network.h"
#include "runtime/scenario_runner.h"

namespace vasotone {

struct RunOutputPaths {
  std::string h5, csv;
};

// The --json object: {"scenario", "tau_b_Pa", "complete", "steps": [...]} (keys in docs/cli.md).
Json scenario_json(const ScenarioResult& r, const Parameters& p);
RunOutputPaths write_run_outputs(const std::string& dir, const ScenarioResult& r, const Parameters& p,
                                 const Network& net);

}  // namespace vasotone
