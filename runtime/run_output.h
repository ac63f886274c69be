#pragma once
// Outputs of `vasotone run`: one HDF5 file (slow-time series, the fast-time waveforms of every slow step,
// the effective parameters embedded) and a CSV of the slow-time series. Both are written under a
// temporary name and renamed when complete; a run that failed part-way is written as
// results-incomplete.h5 / slow-incomplete.csv with complete = 0, so it never looks like a finished run.
#include <optional>
#include <string>

#include "common/atomic_file.h"
#include "common/h5.h"
#include "common/json.h"
#include "common/parameters.h"
#include "runtime/network.h"
#include "runtime/scenario_runner.h"

namespace vasotone {

struct RunOutputPaths {
  std::string h5, csv;
};

// The --out directory of one run, taken before anything is computed: created if missing and checked writable
// (IoError naming it otherwise) and locked against a second vasotone of any command into it (OutputDirectory,
// common/atomic_file.h: DIR/.vasotone.lock; InputError naming the holder). Nothing is removed here: an
// earlier run's results go only when write_run_outputs has written this run's pair (complete or not), so a
// run refused before it computes (a bad --table) leaves them. The lock is held while the object lives.
class RunDirectory {
 public:
  explicit RunDirectory(const std::string& dir);
  const std::string& path() const { return dir_.path(); }

 private:
  OutputDirectory dir_;
};

// The --json object: {"scenario", "tau_b_Pa", "complete", "steps": [...]} (keys in docs/cli.md).
Json scenario_json(const ScenarioResult& r, const Parameters& p);
// Writes results.h5 + slow.csv (complete) or results-incomplete.h5 + slow-incomplete.csv, both whole under
// temporary names first, then renamed; the other pair is removed (a completed run's checkpoints). IoError
// naming the file on any I/O failure; no file is left under a final name then.
RunOutputPaths write_run_outputs(const std::string& dir, const ScenarioResult& r, const Parameters& p,
                                 const Network& net);

// The checkpoint of a running `vasotone run` (issue 27 item 6): results-incomplete.h5 and slow-incomplete.csv
// (complete = 0, failure "run still going or killed after slow step K"), written at the first append and then
// appended to: each append adds only the steps since the last one (the /slow datasets are extendible, a
// /fast/step_KKKK group per new step, a CSV row per new step), flushes and fsyncs, so a checkpoint costs what
// its new steps cost whatever the length of the run. A killed run leaves the pair as of its last append (the
// CSV always; the HDF5 file as of its last flush). write_run_outputs replaces the pair when the run ends; close
// the checkpoint first. IoError naming the file on any failure.
class RunCheckpoint {
 public:
  RunCheckpoint(std::string dir, const Parameters& p, const Network& net);
  ~RunCheckpoint();
  RunCheckpoint(const RunCheckpoint&) = delete;
  RunCheckpoint& operator=(const RunCheckpoint&) = delete;
  void append(const ScenarioResult& so_far);
  void close();
  std::size_t steps_written() const { return written_; }

 private:
  void create(const ScenarioResult& so_far);
  std::string dir_;
  const Parameters& p_;
  const Network& net_;
  std::optional<h5::File> h5_;
  AppendFile csv_;
  std::size_t written_ = 0;
};

}  // namespace vasotone
