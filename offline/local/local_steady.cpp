// The full local model at a steady endothelial state (offline/local/local_steady.h).
#include "offline/local/local_steady.h"

#include <cmath>
#include <cstdio>

#include <fmt/format.h>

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

LocalSteadyState local_state_summary(const WallSummary& sum, const SweepResult& sw) {
  LocalSteadyState S;
  S.media = sum.media;
  S.sweep_pressure = sw.pressure;
  S.sweep_area = sw.area;
  S.fit = sw.fit.surrogate.coefficients;
  S.fit_rms = sw.fit.rms;
  S.unloaded_area = sw.area.front();
  return S;
}

LocalResponse steady_response(const LocalSteadyState& s, SurrogateLaw law, const char* what) {
  LocalResponse r;
  r.surrogate = make_area_law(Surrogate(s.fit), s.sweep_pressure, s.sweep_area, law, what);
  r.media = s.media;
  r.unloaded_radius = s.unloaded_radius();
  r.max_pressure = s.sweep_pressure.back();
  r.fit_rms = s.fit_rms;
  r.source = LocalSource::Full;
  return r;
}

LocalSteadyState solve_local_steady(const Parameters& p, double no_ratio, double mean_pressure,
                                    const SweepResult* given_sweep) {
  if (!(no_ratio >= 0)) throw InputError("local model: N = C_NO,e / C_NO^b must be >= 0");
  if (!(mean_pressure >= 0)) throw InputError("local model: the mean pressure must be >= 0");
  const std::string where = fmt::format(" (N = {:.6g}, p_mean = {:.6g} mmHg)", no_ratio, mean_pressure / units::mmHg);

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
  const int fe_iterations_at_p_mean = model.stats().newton_iterations;
  const std::vector<InelasticState> state = chem.element_state();
  const WallSummary sum = chem.summary();  // before the sweep moves the model (as the table has always had it)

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
  LocalSteadyState S = local_state_summary(sum, sw);
  const auto& c = chem.solver().constants();
  const Eigen::VectorXd c_no = chem.node_no_ratio() * c.c_no_b, c_ros = chem.node_ros_ratio() * c.c_ros_b;
  S.c_no.assign(c_no.data(), c_no.data() + c_no.size());
  S.c_ros.assign(c_ros.data(), c_ros.data() + c_ros.size());
  S.lambda_a.resize(state.size());
  S.lambda_s.resize(state.size());
  for (std::size_t e = 0; e < state.size(); ++e) {
    S.lambda_a[e] = state[e].lambda_a;
    S.lambda_s[e] = state[e].lambda_s;
  }
  S.stats = {rep.iterations, rep.newton_iterations, fe_iterations_at_p_mean + sw.newton_iterations, sw.fit.evaluations};
  return S;
}

}  // namespace vasotone::offline
