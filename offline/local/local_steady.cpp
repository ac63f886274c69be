// The full local model at a steady endothelial state (offline/local/local_steady.h).
#include "offline/local/local_steady.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "common/errors.h"
#include "common/units.h"
#include "offline/chemistry/wall_chemistry.h"
#include "offline/fe/cross_section_model.h"

namespace vasotone::offline {

SweepResult unregulated_sweep(const Parameters& p) {
  if (p.tone.regulation) throw InputError("unregulated_sweep: needs tone.regulation = false");
  CrossSectionModel model(p);
  const Mesh& mesh = model.mesh();
  std::vector<double> la(mesh.num_elements(), p.tone.lambda_basal);
  return pressure_sweep(model, element_state_from_active_stretch(p, mesh, la), p.sweep);
}

LocalSteadySolution solve_local_steady(const Parameters& p, double no_ratio, double mean_pressure,
                                       const SweepResult* given_sweep) {
  if (!(no_ratio >= 0)) throw InputError("local model: N = C_NO,e / C_NO^b must be >= 0");
  if (!(mean_pressure >= 0)) throw InputError("local model: the mean pressure must be >= 0");
  const auto t0 = std::chrono::steady_clock::now();
  char where[96];
  std::snprintf(where, sizeof where, " (N = %.6g, p_mean = %.6g mmHg)", no_ratio, mean_pressure / units::mmHg);

  LocalSteadySolution S;
  CrossSectionModel model(p);
  WallChemistry chem(p, model, mean_pressure);
  chem.set_endothelium(endothelium_for_no_ratio(no_ratio));
  chem.reset_to_basal(0.0);
  ChemCouplingReport rep;
  try {
    rep = chem.solve_steady();
  } catch (const SolverError& e) {
    throw SolverError(std::string("steady chemistry/tone") + where + ": " + e.what());
  }
  S.tone_iterations = rep.iterations;
  S.chem_newton_iterations = rep.newton_iterations;
  S.fe_newton_iterations = model.stats().newton_iterations;

  const auto& c = chem.solver().constants();
  S.c_no = chem.node_no_ratio() * c.c_no_b;
  S.c_ros = chem.node_ros_ratio() * c.c_ros_b;
  const std::vector<InelasticState> state = chem.element_state();
  S.lambda_a.resize(state.size());
  S.lambda_s.resize(state.size());
  for (std::size_t e = 0; e < state.size(); ++e) {
    S.lambda_a[e] = state[e].lambda_a;
    S.lambda_s[e] = state[e].lambda_s;
  }
  const WallSummary sum = chem.summary();
  S.no_media_mean = sum.media_mean_no_ratio;
  S.ros_media_mean = sum.media_mean_ros_ratio;
  S.lambda_a_media_mean = sum.media_mean_lambda_a;

  model.reset_stats();
  SweepResult sw;
  if (given_sweep) {
    sw = *given_sweep;
    sw.newton_iterations = 0;
  } else {
    try {
      sw = pressure_sweep(model, state, p.sweep);
    } catch (const SolverError& e) {
      throw SolverError(std::string("pressure sweep") + where + ": " + e.what());
    }
  }
  S.fe_newton_iterations += sw.newton_iterations;
  S.sweep_pressure = sw.pressure;
  S.sweep_area = sw.area;
  S.fit = sw.fit;
  S.fit_evaluations = sw.fit.evaluations;
  S.unloaded_area = sw.area.front();
  S.unloaded_radius = std::sqrt(S.unloaded_area / units::pi);
  S.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return S;
}

}  // namespace vasotone::offline
