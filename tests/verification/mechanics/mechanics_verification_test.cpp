// Verification of the FE cross-section (issue 3, "Must show"):
//  * circular geometry: FE pressure-area curve within 1 % of the semi-analytical incompressible
//    two-layer thick-walled tube (tests/support/thick_tube.h, its own derivation) at every sweep
//    pressure, uniform lambda_a = 0.59, 0.75, 1.0, 1.3; hoop stretch and hoop-force equilibrium too;
//  * Holzapfel-Gasser-Ogden (2000) rabbit carotid (tests/verification/hgo_carotid.toml), SMC off,
//    lambda_z = 1.5, 1.7, 1.9: FE vs the same reference;
//  * mesh convergence on the paper's lobed geometry: default vs mesh_refinement = 2, areas within 1 %;
//  * the calcified case runs to 250 mmHg and is stiffer than the healthy one.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "common/config.h"
#include "common/units.h"
#include "offline/fe/cross_section_model.h"
#include "offline/sweep/pressure_sweep.h"
#include "tests/support/thick_tube.h"

using namespace vasotone;
using namespace vasotone::offline;

namespace {
std::string hgo_config() { return std::string(VASOTONE_SOURCE_DIR) + "/tests/verification/hgo_carotid.toml"; }

struct Run {
  SweepResult sweep;
  Mesh mesh;
};
Run run_sweep(const Parameters& p, double lambda_a) {
  CrossSectionModel model(p);
  const auto state = uniform_active_state(p, model.mesh(), lambda_a);
  return {pressure_sweep(model, state, p.sweep), model.mesh()};
}

// FE against the reference at every sweep pressure; returns the worst relative area difference.
double compare_with_tube(const Parameters& p, double lambda_a, std::string& table) {
  const testref::ThickTube tube = testref::ThickTube::from_parameters(p, lambda_a);
  const SweepResult r = run_sweep(p, lambda_a).sweep;
  double worst = 0.0;
  for (std::size_t k = 0; k < r.pressure.size(); ++k) {
    const double ref = tube.solve(r.pressure[k]).area;
    const double rel = r.area[k] / ref - 1.0;
    worst = std::max(worst, std::abs(rel));
    table += std::to_string(r.pressure[k] / units::mmHg) + " mmHg: FE " + std::to_string(r.area[k] / units::cm2) +
             " ref " + std::to_string(ref / units::cm2) + " cm2 (" + std::to_string(100 * rel) + " %)\n";
  }
  return worst;
}
}  // namespace

TEST_CASE("circular cross-section: FE pressure-area curve within 1 % of the thick-walled tube", "[verification][tube]") {
  const Parameters p = load_parameters("", {"geometry.shape=circular", "mechanics.elastin_energy=half", "mechanics.lumen_load=current_thickness"});
  for (double la : {0.59, 0.75, 1.0, 1.3}) {
    std::string table;
    const double worst = compare_with_tube(p, la, table);
    INFO("lambda_a = " << la << "\n" << table);
    CHECK(worst < 0.01);
  }
}

TEST_CASE("circular cross-section: hoop stretch profile and hoop-force equilibrium at 100 mmHg", "[verification][tube]") {
  const Parameters p = load_parameters("", {"geometry.shape=circular", "mechanics.elastin_energy=half", "mechanics.lumen_load=current_thickness"});
  const double la = 0.75, pressure = 100 * units::mmHg;
  CrossSectionModel model(p);
  model.solve(pressure, uniform_active_state(p, model.mesh(), la));
  const testref::ThickTube tube = testref::ThickTube::from_parameters(p, la);
  const auto sol = tube.solve(pressure);
  const Mesh& m = model.mesh();
  const ElementFields f = model.element_fields();
  const Eigen::Matrix2Xd x = model.current_nodes();
  // Column i = 0 of elements: reference radius of each element centre, its lambda_theta, and the hoop
  // force int sigma_theta dr over the current wall, which equilibrium of half the ring sets to p r_i.
  double hoop = 0.0, worst_lt = 0.0;
  std::vector<double> Rc;
  for (int j = 0; j < m.n_radial; ++j) {
    const int e = m.element_index(0, j);
    double R = 0;
    for (int a = 0; a < 4; ++a) R += 0.25 * m.nodes.col(m.elements(a, e)).norm();
    Rc.push_back(R);
  }
  const auto prof = tube.profile(sol.r_i, Rc);
  for (int j = 0; j < m.n_radial; ++j) {
    const int e = m.element_index(0, j);
    worst_lt = std::max(worst_lt, std::abs(f.lambda_theta[e] / prof[j].lambda_theta - 1.0));
    const double dr = 0.5 * ((x.col(m.elements(1, e)) - x.col(m.elements(0, e))).norm() +
                             (x.col(m.elements(2, e)) - x.col(m.elements(3, e))).norm());
    hoop += f.sigma_theta[e] * dr;
  }
  const double r_i = std::sqrt(model.lumen_area() / units::pi);
  INFO("worst lambda_theta deviation " << worst_lt << ", hoop force " << hoop << " N/m vs p r_i " << pressure * r_i);
  // lambda_theta is a nodal-displacement quantity (O(h^2)); the hoop stress is an element-constant
  // Q1P0 stress whose radial midpoint sum is a second-order quadrature of the smooth profile.
  CHECK(worst_lt < 2e-3);
  CHECK(hoop == Approx(pressure * r_i).epsilon(0.02));
  // The reactions at the three pinned dofs vanish (self-equilibrated load, minimal constraints).
  CHECK(model.reactions().norm() < 1e-6 * pressure * r_i);
  // Quadratic convergence with the paper's laws too: one 25 mmHg step, best observed order over the
  // iterations above round-off.
  model.solve(pressure + 25 * units::mmHg, uniform_active_state(p, model.mesh(), la));
  const auto& h = model.stats().last_residual_history;
  double q_best = 0;
  for (std::size_t k = 1; k + 1 < h.size(); ++k)
    if (h[k + 1] > 1e-10 * h.front() && h[k] < h[k - 1] && h[k + 1] < h[k])
      q_best = std::max(q_best, std::log(h[k + 1] / h[k]) / std::log(h[k] / h[k - 1]));
  CHECK(q_best > 1.7);
}

TEST_CASE("HGO 2000 rabbit carotid (SMC off): FE within 1 % of the thick-walled tube", "[verification][hgo]") {
  for (const char* lz : {"1.5", "1.7", "1.9"}) {
    const Parameters p = load_parameters(hgo_config(), {std::string("geometry.axial_stretch=") + lz,
                                                          "sweep.max_pressure_mmHg=150"});
    std::string table;
    const double worst = compare_with_tube(p, 1.0, table);
    INFO("lambda_z = " << lz << "\n" << table);
    CHECK(worst < 0.01);
  }
}

TEST_CASE("lobed cross-section: mesh convergence, default vs mesh_refinement = 2 within 1 %", "[verification][mesh]") {
  // Basal tone only: the refined mesh (4x elements) dominates this file's runtime. (docs/
  // verification-mechanics.md has all four lambda_a and a third mesh.)
  for (double la : {0.75}) {
    const SweepResult coarse = run_sweep(load_parameters("", {}), la).sweep;
    const SweepResult fine = run_sweep(load_parameters("", {"geometry.mesh_refinement=2"}), la).sweep;
    REQUIRE(coarse.area.size() == fine.area.size());
    double worst = 0.0;
    std::string table;
    for (std::size_t k = 0; k < coarse.area.size(); ++k) {
      const double rel = coarse.area[k] / fine.area[k] - 1.0;
      worst = std::max(worst, std::abs(rel));
      table += std::to_string(coarse.pressure[k] / units::mmHg) + " mmHg: " + std::to_string(100 * rel) + " %\n";
    }
    INFO("lambda_a = " << la << "\n" << table);
    CHECK(worst < 0.01);
  }
}

TEST_CASE("calcified cross-section runs to the sweep maximum and is stiffer than the healthy one", "[verification][calcified]") {
  const Parameters healthy = load_parameters("", {});
  const Parameters calcified = load_parameters("", {"calcification.enabled=true"});
  const Run h = run_sweep(healthy, healthy.tone.lambda_basal);
  const Run c = run_sweep(calcified, calcified.tone.lambda_basal);
  int n_calc = 0;
  for (Tissue t : c.mesh.tissue) n_calc += t == Tissue::Calcified;
  REQUIRE(n_calc > 0);
  REQUIRE(c.sweep.pressure.back() == Approx(calcified.sweep.max_pressure));
  // Stiffer: a smaller area change from the unloaded state at every pressure of the sweep, and a
  // smaller mean compliance over the whole range.
  for (std::size_t k = 1; k < c.sweep.area.size(); ++k)
    CHECK(c.sweep.area[k] - c.sweep.area[0] < h.sweep.area[k] - h.sweep.area[0]);
  INFO("healthy dA " << (h.sweep.area.back() - h.sweep.area[0]) / units::cm2 << " cm2, calcified dA "
                     << (c.sweep.area.back() - c.sweep.area[0]) / units::cm2 << " cm2");
  CHECK(c.sweep.area.back() - c.sweep.area[0] < 0.9 * (h.sweep.area.back() - h.sweep.area[0]));
}
