#pragma once
// Table-versus-full-model consistency (issue 7, docs/consistency.md): the pure comparison of two runs of one scenario
// (the table path and the full FE path, runtime/coupling/scenario_runner.h) and of two local-model answers at one point. No FE
// code here: `vasotone check consistency` (offline/commands/check_command.h) runs the two paths and hands the results to
// these functions.
//
// What is compared (every quantity has a threshold; the run passes when all do):
//   - slow-time quantities of the run summary, per active segment and slow step: the `vasotone run --json`
//     step keys (docs/cli.md) and tau_b;
//   - fast-time waveforms of every active segment at every slow step, over the physical beats: p_s, q_s,
//     r_s, tau_s (the /fast datasets of results.h5).
//
// How a relative difference is taken (a = table path, b = full path, the reference):
//   - slow-time series: max_k |a_k - b_k| / max(|b_k|, 0.1 max_j |b_j|): relative to the full run's value
//     at the same step, with the denominator floored at 10 % of the quantity's largest magnitude over the
//     run, so that a quantity passing near zero is measured against its scale instead of blowing up (the
//     summary quantities are positive and of the order of their values: the floor is inactive for them);
//   - waveforms, per slow step: max_t |a(t) - b(t)| / max_t |b(t)| over the physical beats of that step
//     (peak-normalised maximum norm; q_s and tau_s pass near zero in diastole, where a pointwise relative
//     difference means nothing), then the maximum over the steps. The two runs sample the beats at the
//     same times (solve_periodic: samples_per_beat per period of the same heart-rate schedule).
//
// Thresholds (relative): TAWSS and tau_s 1 % (steady equilibria, i.e. a run of one slow step: TAWSS and tau_b 0.2 %);
// radii (r_mean, r_unloaded, r_s) 0.5 %; pressures (p_mean, pulse pressure, p_s) 0.5 %; NO/ROS (endothelial N, media
// means) 1 %; the media-mean lambda_a 1 % (an output of the same chemistry through Eq. 25); q_s 1 % (tau_s = 4 mu q_s
// / (pi r_s^3): as tau_s); R 2 % (R ~ A^-2 = r^-4: four times the radius threshold); C 2 % (l dA/dp, a derivative of
// the surrogate: four times the pressure threshold). Point checks: A(p) at the sweep pressures 0.5 % (issue 5),
// unloaded radius 0.5 %, media means 1 %; the Eq. 27 coefficients are reported without a threshold (b and c are
// ill-conditioned where the fit meets its c > 0 bound, docs/tables.md section 6; A(p) is what the coupling uses).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/local/local_model.h"
#include "runtime/global/network.h"
#include "runtime/coupling/scenario_runner.h"

namespace vasotone::consistency {

// One compared quantity: its key (the run's JSON key, or a waveform name), its relative threshold, and for the TAWSS
// quantities the stricter threshold of steady equilibria.
struct QuantitySpec {
  std::string key;
  double threshold = 0;
  double steady_threshold = 0;  // applies when the run has one slow step
  std::string group;            // "pressure", "radius", "tawss", "chemistry", "tone", "hemodynamics"
};
// The slow-time quantities (per segment and step), in the order of `vasotone run --json`, then tau_b_Pa.
const std::vector<QuantitySpec>& slow_quantities();
// The waveforms: p_mmHg, q_mL_per_s, r_mm, tau_Pa (results.h5 /fast names).
const std::vector<QuantitySpec>& waveform_quantities();
inline constexpr double kSlowScaleFloor = 0.1;  // the near-zero floor of slow-time denominators

// A run reduced to what is compared, in output units (mmHg, mm, mL/s, Pa).
struct RunRecord {
  std::string scenario;
  bool complete = false;
  std::string failure;
  double tau_b = 0;                   // Pa
  std::vector<std::string> segments;  // active segments
  std::vector<double> t_min;          // slow steps
  // slow[s][q][k]: segment s, slow quantity q (slow_quantities() without tau_b), step k
  std::vector<std::vector<std::vector<double>>> slow;
  // fast[k][s][w][n]: step k, segment s, waveform w (waveform_quantities()), sample n; t_s[k][n]
  std::vector<std::vector<std::array<std::vector<double>, 4>>> fast;
  std::vector<std::vector<double>> t_s;
};
// net: the run's network (its copy gets each step's surrogates, SegmentStep::surrogate, for the waveforms).
RunRecord record_run(const ScenarioResult& r, Network net);

struct QuantityResult {
  std::string key, segment, kind;  // kind: "slow" | "waveform"
  double max_rel = 0;              // the maximum relative difference (definitions above)
  double threshold = 0;
  bool pass = true;
  double at_t_min = 0;                     // slow step where the maximum is
  double at_t_s = 0;                       // waveforms: time in the beats
  double table_value = 0, full_value = 0;  // the two values there
};
struct RunComparison {
  std::string scenario;
  bool steady = false;  // one slow step: steady equilibrium thresholds
  bool pass = false;
  std::string failure;  // why the runs could not be compared (incomplete, different steps), else ""
  std::vector<QuantityResult> quantities;
  const QuantityResult* worst() const;  // the largest max_rel / threshold (nullptr if none)
};
// a = table path, b = full path (the reference).
RunComparison compare_runs(const RunRecord& a, const RunRecord& b);

// The two relative differences (exposed for tests): slow series and one waveform. *at gets the index of the maximum.
double series_difference(const std::vector<double>& a, const std::vector<double>& b, std::size_t* at = nullptr);
double waveform_difference(const std::vector<double>& a, const std::vector<double>& b, std::size_t* at = nullptr);

// ---- point checks -----------------------------------------------------------------------------------
struct PointQuery {
  int variant = 0;                         // index into the table's variants
  double no_ratio = 1, mean_pressure = 0;  // Pa
};
// K queries off the grid, reproducible for a seed (SplitMix64, no library distribution): a variant uniformly, an N
// interval of the axis uniformly and N uniformly in its middle 80 %, and the same for p_mean (one p_mean node: that
// node). Drawing intervals rather than values weights the dense parts of the axis (where the tone switches) as the
// grid does.
std::vector<PointQuery> draw_points(const std::vector<double>& no_axis, const std::vector<double>& pressure_axis,
                                    int n_variants, int K, std::uint64_t seed);

struct PointThresholds {
  double area = 0.005, unloaded_radius = 0.005, media_mean = 0.01;
};
struct PointResult {
  double area_max_rel = 0;  // max over the sweep pressures of |A_table / A_full - 1|
  double area_at_p = 0;     // Pa
  double unloaded_radius_rel = 0, no_rel = 0, ros_rel = 0, lambda_rel = 0;
  double a_rel = 0, s_rel = 0, d_rel = 0, b_abs = 0, c_rel = 0;  // coefficients (no threshold)
  bool pass = true;
};
PointResult compare_point(const LocalResponse& table, const LocalResponse& full, const std::vector<double>& pressures,
                          const PointThresholds& t = {});


}  // namespace vasotone::consistency
