#pragma once
// The records of a study's result (paper Sect. 2.3, Fig. 6): per active segment and slow step (SegmentStep), per
// slow step (SlowStep), per active segment's local model (SegmentLocalModel) and per run (ScenarioResult). Filled by
// the slow step (runtime/coupling/slow_step.h) and the scenario runner (runtime/coupling/scenario_runner.h), read by
// the outputs (runtime/output/columns.h, runtime/output/run_output.h) and the analyses.
#include <string>
#include <vector>

#include "common/media_means.h"
#include "common/surrogate.h"
#include "runtime/global/periodic.h"
#include "runtime/local/local_model.h"

namespace vasotone {

// Per active segment and slow step; units SI.
struct SegmentStep {
  std::string segment;
  double p_mean = 0, pulse_pressure = 0, tawss = 0, r_mean = 0, r_unloaded = 0;
  double no_endothelial_ratio = 1;
  MediaMeans media{1, 1, 0};  // slow.csv no_media_mean_ratio, ros_media_mean_ratio, lambda_a_media_mean
  double R_mean = 0, C_mean = 0;
  Surrogate surrogate;
  LocalSource local_source = LocalSource::Table;  // which model answered the accepted iterate (the table
                                                  // model hands a step to the full model when it falls back)
  bool out_of_range =
      false;  // the segment's pressure over the beat left its law's range (surrogate.out_of_range = "note")
};

struct SlowStep {
  double t = 0;           // s
  double heart_rate = 0;  // Hz
  int iterations = 0;     // Aitken-Steffensen updates (0 in local mode)
  int evaluations =
      0;  // global solves of the fixed point (including the initial guess's, LocalModel::advance_estimate)
  bool converged = true;
  std::vector<SegmentStep> segments;  // active segments, network order
  PeriodicSolution global;            // the converged global solution (fast-time waveforms)
};

// Which local model answers an active segment (run --json "local_model", issue 26).
struct SegmentLocalModel {
  std::string segment;
  std::string artery;                       // segment_artery (common/config.h): "default", or the artery file's stem
  std::string parameter_hash;               // table::parameter_hash of the segment's own parameters
  std::string table;                        // the table file that answers, empty when the full FE model does
  LocalSource source = LocalSource::Table;  // Full when no table answers (LocalModel::uses_table)
};

struct ScenarioResult {
  std::string name;
  double tau_b = 0;                             // Pa, of the first active segment
  std::vector<std::string> active;              // active segment names
  std::vector<double> tau_b_segments;           // Pa, tau_b of every active segment (same order)
  std::vector<SegmentLocalModel> local_models;  // per active segment (same order)
  std::vector<SlowStep> steps;
  bool complete = false;  // false when a step failed: steps holds what was done
  std::string failure;
  std::vector<std::string> notes;  // what the user must know about the answers (a law extrapolated, ...)
  bool failure_is_input = false;   // the failure was bad input met mid-run (InputError, e.g. --fallback error)
  bool interrupted = false;        // after_step asked to stop
};

}  // namespace vasotone
