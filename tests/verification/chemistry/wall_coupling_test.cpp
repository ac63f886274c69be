// The wall chemistry with the FE mechanics (diffusion in the current configuration at the cycle-mean
// pressure, docs/model.md §2): the basal state is an exact steady state of the coupled model, the chemistry <->
// mechanics fixed point is consistent, tone.regulation = false holds lambda_a, and a calcification makes
// lambda_a non-uniform around it.
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

#include "common/parameters.h"
#include "common/tone_maps.h"
#include "offline/chemistry/wall_chemistry.h"
#include "offline/mesh/mesh.h"

using namespace vasotone;
using namespace vasotone::offline;

namespace {
constexpr double kMeanPressure = 94.0 * units::mmHg;  // the paper's basal segment mean (docs/model.md §2)
constexpr double kTauB = 1.74;                        // Pa, paper Table 2

double max_abs(const ChemFields& f) { return std::max(f.u.cwiseAbs().maxCoeff(), f.v.cwiseAbs().maxCoeff()); }
}  // namespace

TEST_CASE("chemistry basal state is an exact steady state (default lobed mesh, current configuration, 60 min)",
          "[chemistry][basal]") {
  Parameters p;  // defaults: lobed Appendix A mesh, diffusion in the current configuration
  CrossSectionModel model(p);
  WallChemistry wc(p, model, kMeanPressure);
  wc.reset_to_basal();
  // Steady solve: the basal fields already solve Eq. 22 (Eq. 28), so no Newton iteration is needed, and
  // lambda_a(C_NO^b) = lambda_b exactly (Eq. 25c with docs/model.md's a_lambda) closes the fixed point at once.
  const ChemCouplingReport rs = wc.solve_steady();
  CHECK(rs.newton_iterations == 0);
  CHECK(rs.iterations == 1);
  CHECK(max_abs(wc.fields()) < 1e-14);
  const std::vector<double> la = wc.element_lambda_a();
  for (int e = 0; e < wc.mesh().num_elements(); ++e)
    CHECK(std::abs(la[e] - (wc.mesh().tissue[e] == Tissue::Media ? p.tone.lambda_basal : 1.0)) < 1e-14);
  // Transient from basal with endothelial ratio 1 for 60 min: nothing may move but round-off (the
  // deformation is re-taken from the mechanics every slow step).
  double worst = 0;
  const ChemCouplingReport rt = wc.advance(60 * units::minute, [&worst](const WallChemistry& w) {
    worst = std::max(worst, max_abs(w.fields()));
  });
  INFO("max |C/C^b - 1| over the 60 min transient = " << worst);
  std::cout << "basal transient, 60 min: max |C/C^b - 1| = " << worst << ", " << rt.newton_iterations
            << " Newton iterations, " << rt.mechanics_solves << " mechanics solves\n";
  CHECK(wc.time() == 60 * units::minute);
  CHECK(rt.iterations == 60);  // one deformation update per 1-min slow step
  CHECK(worst < 1e-13);
  const WallSummary s = wc.summary();
  CHECK(std::abs(s.media.no_ratio - 1) < 1e-13);
  CHECK(std::abs(s.media.ros_ratio - 1) < 1e-13);
  CHECK(std::abs(s.media.lambda_a - p.tone.lambda_basal) < 1e-13);
}

TEST_CASE("negative control: with Table 2's printed C_ROS^b, P_ROS^b the basal state is not steady", "[chemistry][basal]") {
  // docs/model.md §1: the printed pair (1.74 nM, 69.9 nM/s) violates Eq. 28 with eta_NO = 0.01/s; the same
  // basal test must then see the fields move (it would need eta_NO ~ 1.01/s).
  Parameters p;
  p.chemistry.ros_basal = RosBasal::Printed;
  p.chemistry.diffusion_configuration = DiffusionConfiguration::Reference;
  WallChemistry wc(p, build_mesh(p.geometry, p.calcification));
  wc.reset_to_basal();
  wc.advance(10 * units::minute);
  const WallSummary s = wc.summary();
  std::cout << "printed ROS pair, 10 min from 'basal': media mean NO ratio " << s.media.no_ratio << ", ROS "
            << s.media.ros_ratio << "\n";
  CHECK(std::abs(s.media.no_ratio - 1) > 0.05);
}

TEST_CASE("chemistry <-> mechanics fixed point at p_mean is consistent (+50 % TAWSS)", "[chemistry][coupling]") {
  Parameters p;
  CrossSectionModel model(p);
  WallChemistry wc(p, model, kMeanPressure);
  wc.set_endothelium(endothelium_for_tawss(p, 1.5 * kTauB, kTauB));
  const ChemCouplingReport r = wc.solve_steady();
  std::cout << "coupled steady +50 %: " << r.iterations << " chemistry<->mechanics iterations, last max |dlambda_a| "
            << r.lambda_change << ", " << r.newton_iterations << " chemistry Newton iterations, "
            << r.mechanics_solves << " mechanics solves, chemistry " << r.chemistry_seconds << " s, mechanics "
            << r.mechanics_seconds << " s\n";
  CHECK(r.converged);
  CHECK(r.lambda_change < p.chemistry.lambda_tolerance);
  // The mechanics was left in the state of the returned lambda_a field ...
  const std::vector<InelasticState> st = wc.element_state();
  for (int e = 0; e < wc.mesh().num_elements(); ++e) {
    CHECK(model.element_state()[e].lambda_a == st[e].lambda_a);
    CHECK(model.element_state()[e].lambda_s == st[e].lambda_s);
  }
  CHECK(model.pressure() == kMeanPressure);
  // ... and the chemistry in that configuration is (to the fixed-point tolerance) the returned fields.
  const ChemFields before = wc.fields();
  wc.solver().use_current_configuration(wc.chemistry_mesh().interpolate(model.current_nodes()));
  ChemFields again = before;
  wc.solver().solve_steady(again);
  const double d = std::max((again.u - before.u).cwiseAbs().maxCoeff(), (again.v - before.v).cwiseAbs().maxCoeff());
  INFO("change of the fields when re-solved in the final configuration: " << d);
  CHECK(d < 1e-6);
  // The reference-configuration answer differs: the deformation matters (thinner wall, J C^-1).
  Parameters pr = p;
  pr.chemistry.diffusion_configuration = DiffusionConfiguration::Reference;
  WallChemistry wr(pr, model.mesh());
  wr.set_endothelium(endothelium_for_tawss(p, 1.5 * kTauB, kTauB));
  wr.solve_steady();
  std::cout << "  media mean NO ratio: current configuration " << wc.summary().media.no_ratio
            << ", reference configuration " << wr.summary().media.no_ratio << "\n";
  CHECK(std::abs(wc.summary().media.no_ratio - wr.summary().media.no_ratio) > 1e-3);
}

TEST_CASE("tone.regulation = false holds lambda_a = lambda_b while NO changes", "[chemistry][coupling]") {
  Parameters p;
  p.tone.regulation = false;
  CrossSectionModel model(p);
  WallChemistry wc(p, model, kMeanPressure);
  wc.set_endothelium(endothelium_for_tawss(p, 1.5 * kTauB, kTauB));
  wc.solve_steady();
  const WallSummary s = wc.summary();
  CHECK(s.media.no_ratio > 1.1);
  CHECK(s.media_min_lambda_a == p.tone.lambda_basal);
  CHECK(s.media_max_lambda_a == p.tone.lambda_basal);
}

TEST_CASE("calcified wall: lambda_a non-uniform around the calcification, none inside it", "[chemistry][calcified]") {
  Parameters p;
  p.calcification.enabled = true;
  CrossSectionModel model(p);
  WallChemistry wc(p, model, kMeanPressure);
  wc.solve_steady();  // basal endothelium: only the calcification perturbs the wall
  const WallSummary s = wc.summary();
  std::cout << "calcified, basal TAWSS: healthy media NO ratio mean " << s.media.no_ratio << " ["
            << s.media_min_no_ratio << ", " << s.media_max_no_ratio << "], ROS [" << s.media_min_ros_ratio << ", "
            << s.media_max_ros_ratio << "], lambda_a [" << s.media_min_lambda_a << ", " << s.media_max_lambda_a
            << "]; calcified NO " << s.calcified_mean_no_ratio << ", ROS " << s.calcified_mean_ros_ratio << "\n";
  CHECK(s.calcified_elements > 0);
  CHECK(s.media_max_lambda_a - s.media_min_lambda_a > 0.1);  // non-uniform tone
  CHECK(s.media_min_no_ratio < 0.9);                         // NO depleted next to the calcification
  CHECK(s.calcified_mean_no_ratio < s.media.no_ratio);
  const std::vector<double> la = wc.element_lambda_a();
  for (int e = 0; e < wc.mesh().num_elements(); ++e)
    if (wc.mesh().tissue[e] != Tissue::Media) CHECK(la[e] == 1.0);
  // Far from the sector (opposite side, theta = pi), the media is at basal tone.
  const Mesh& m = wc.mesh();
  for (int j = 0; j < m.n_radial_media; ++j) {
    const int e = m.element_index(m.n_circumferential / 2, j);
    CHECK(std::abs(la[e] - p.tone.lambda_basal) < 1e-3);
  }
}
