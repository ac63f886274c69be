// Real table points (offline/tables/point_solver.h).
#include "offline/tables/point_solver.h"

#include <map>
#include <string>

#include "offline/local/local_steady.h"
#include "offline/local/step_response.h"

namespace vasotone::offline {

namespace {
// Without tone regulation the lambda_a field, hence the sweep, is the same at every point of a variant:
// computed once per (parameters, variant) on a fresh model, so the result does not depend on which
// point came first (bitwise equal builds in any order or rank count).
const SweepResult* cached_unregulated_sweep(const Parameters& vp) {
  static std::map<std::string, SweepResult> cache;
  if (vp.tone.regulation) return nullptr;
  const std::string key = table::hashed_canonical(vp) + (vp.calcification.enabled ? "calcified" : "healthy");
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, unregulated_sweep(vp)).first;
  return &it->second;
}
}  // namespace

table::PointData solve_table_point(const Parameters& vp, const PointSpec& s, const PointSolverOptions& o) {
  table::PointData d;
  static_cast<LocalSteadyState&>(d) = solve_local_steady(vp, s.no_ratio, s.mean_pressure, cached_unregulated_sweep(vp));
  if (s.transient) {
    const StepResponse R = no_step_response(vp, s.no_ratio, s.mean_pressure, o.step_dN, o.step_duration);
    d.has_transient = true;
    std::copy(R.fit.weights.begin(), R.fit.weights.end(), d.transient_weights);
    d.transient_rms = R.fit.rms;
    d.transient_rows = std::min(static_cast<int>(R.row_fit.size()), table::kMaxTransientRows);
    for (int j = 0; j < d.transient_rows; ++j)
      std::copy(R.row_fit[j].weights.begin(), R.row_fit[j].weights.end(), d.transient_row_weights[j]);
  }
  return d;
}

}  // namespace vasotone::offline
