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

// The --out directory of one run, taken before anything is computed: created if missing and checked writable
// (IoError naming it otherwise), locked against a second run into it (DIR/.vasotone-run.lock, an flock that
// the system releases however the process ends; InputError naming the other run's pid), and cleared of an
// earlier run's outputs (results*.h5, slow*.csv), so that a failing run never leaves the last run's
// results.h5 beside its own results-incomplete.h5. The lock is held while the object lives.
class RunDirectory {
 public:
  explicit RunDirectory(const std::string& dir);
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;
  ~RunDirectory();
  const std::string& path() const { return dir_; }

 private:
  std::string dir_;
  int fd_ = -1;
};

// The --json object: {"scenario", "tau_b_Pa", "complete", "steps": [...]} (keys in docs/cli.md).
Json scenario_json(const ScenarioResult& r, const Parameters& p);
// Writes results.h5 + slow.csv (complete) or results-incomplete.h5 + slow-incomplete.csv, both whole under
// temporary names first, then renamed; the other pair is removed (a completed run's checkpoints). IoError
// naming the file on any I/O failure; no file is left under a final name then.
RunOutputPaths write_run_outputs(const std::string& dir, const ScenarioResult& r, const Parameters& p,
                                 const Network& net);

}  // namespace vasotone
