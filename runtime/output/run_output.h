#pragma once
// Outputs of `vasotone run`: one HDF5 file (slow-time series, the fast-time waveforms of every slow step,
// the effective parameters embedded) and a CSV of the slow-time series. Both are written under a
// temporary name and renamed when complete; a run that failed part-way is written as
// results-incomplete.h5 / slow-incomplete.csv with complete = 0, so it never looks like a finished run.
#include <vector>
#include <string>

#include "common/atomic_file.h"
#include "common/h5.h"
#include "common/json.h"
#include "common/parameters.h"
#include "runtime/coupling/scenario_result.h"
#include "runtime/global/network.h"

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
// (complete = 0, failure "run still going or killed after slow step K"), added to at every append with only the
// steps since the last one:
// - their waveforms go into a new part file, results-incomplete.parts/part_NNNN.h5 (a group step_KKKK per step),
//   written whole under a temporary name and renamed, never changed afterwards;
// - results-incomplete.h5 is rewritten whole (in memory, then renamed): the header, /slow of every step (about
//   200 bytes a step) and /fast/step_KKKK as external links into the parts (HDF5 readers such as h5py follow
//   them), so it has the layout of results.h5;
// - the CSV gets the new rows appended.
// Every file is whole at every moment (temporaries and renames; HDF5 is only ever written as an in-memory image,
// common/h5_image.h), so a run killed at any time leaves the steps up to its last append, readable.
// The names are checked at construction (before the run): a link, FIFO or device there is an IoError.
// write_run_outputs replaces the pair and removes the parts when the run ends; close the checkpoint first.
class RunCheckpoint {
 public:
  RunCheckpoint(std::string dir, const Parameters& p, const Network& net);
  RunCheckpoint(const RunCheckpoint&) = delete;
  RunCheckpoint& operator=(const RunCheckpoint&) = delete;
  void append(const ScenarioResult& so_far);
  void close();
  std::size_t steps_written() const { return written_; }

 private:
  std::string write_part(const ScenarioResult& so_far);
  void write_master(const ScenarioResult& head);
  std::string dir_;
  const Parameters& p_;
  const Network& net_;
  AppendFile csv_;
  std::vector<std::string> part_of_step_;  // the part file (relative to dir_) of each step; empty: no waveforms
  std::size_t written_ = 0;
  int parts_ = 0;
};

}  // namespace vasotone
