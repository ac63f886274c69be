// Real table points (offline/tables/point_solver.h).
#include "offline/tables/point_solver.h"

#include "offline/local/local_steady.h"
#include "offline/local/step_response.h"

namespace vasotone::offline {

table::PointData solve_table_point(const Parameters& vp, const PointSpec& s, const PointSolverOptions& o) {
  const LocalSteadySolution L = solve_local_steady(vp, s.no_ratio, s.mean_pressure);
  table::PointData d;
  d.c_no.assign(L.c_no.data(), L.c_no.data() + L.c_no.size());
  d.c_ros.assign(L.c_ros.data(), L.c_ros.data() + L.c_ros.size());
  d.lambda_a = L.lambda_a;
  d.lambda_s = L.lambda_s;
  d.sweep_pressure = L.sweep_pressure;
  d.sweep_area = L.sweep_area;
  d.fit[0] = L.fit.surrogate.a;
  d.fit[1] = L.fit.surrogate.b;
  d.fit[2] = L.fit.surrogate.c;
  d.fit[3] = L.fit.surrogate.d;
  d.fit_rms = L.fit.rms;
  d.no_media_mean = L.no_media_mean;
  d.ros_media_mean = L.ros_media_mean;
  d.lambda_a_media_mean = L.lambda_a_media_mean;
  d.unloaded_area = L.unloaded_area;
  d.stats = {L.tone_iterations, L.chem_newton_iterations, L.fe_newton_iterations, L.fit_evaluations};
  if (s.transient) {
    const StepResponse R = no_step_response(vp, s.no_ratio, s.mean_pressure, o.step_dN, o.step_duration);
    d.has_transient = true;
    std::copy(R.fit.weights.begin(), R.fit.weights.end(), d.transient_weights);
    d.transient_rms = R.fit.rms;
  }
  return d;
}

}  // namespace vasotone::offline
