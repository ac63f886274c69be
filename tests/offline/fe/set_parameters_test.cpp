// offline/fe: CrossSectionModel::set_parameters (calibration's warm starts across parameter sets): a model
// solved at one parameter set and moved to another gives the same equilibrium as a fresh model there,
// through solve() and through a warm-started sweep; a parameter set with another mesh is refused.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "common/config.h"
#include "common/errors.h"
#include "offline/fe/cross_section_model.h"
#include "offline/sweep/pressure_sweep.h"

using namespace vasotone;
using namespace vasotone::offline;

namespace {
const std::vector<std::string> coarse = {"geometry.mesh_circumferential=32", "geometry.mesh_radial_media=4",
                                         "geometry.mesh_radial_adventitia=2", "sweep.steps=6"};
Parameters with(std::vector<std::string> extra) {
  std::vector<std::string> s = coarse;
  s.insert(s.end(), extra.begin(), extra.end());
  return load_parameters("", s);
}
}  // namespace

TEST_CASE("set_parameters: the moved model reaches the fresh model's equilibrium", "[fe][set_parameters]") {
  const Parameters a = with({});
  const Parameters b = with({"media.elastin_shear_modulus_kPa=25", "adventitia.elastin_shear_modulus_kPa=25",
                             "media.collagen_k1_kPa=13", "media.smc_max_stress_kPa=45", "media.bulk_modulus_MPa=130"});
  const double p = 100 * units::mmHg;
  CrossSectionModel moved(a);
  const auto sa = uniform_active_state(a, moved.mesh(), 0.75);
  moved.solve(p, sa);
  const double area_a = moved.lumen_area();
  moved.set_parameters(b);
  CHECK(moved.parameters().media.elastin_shear_modulus == Approx(25e3));
  moved.solve(p, uniform_active_state(b, moved.mesh(), 0.75));  // same (p, state): must not return the old one
  CrossSectionModel fresh(b);
  fresh.solve(p, uniform_active_state(b, fresh.mesh(), 0.75));
  CHECK(std::abs(moved.lumen_area() - area_a) > 1e-3 * area_a);  // stiffer: a different equilibrium
  CHECK(moved.lumen_area() == Approx(fresh.lumen_area()).epsilon(1e-8));
  CHECK((moved.displacement() - fresh.displacement()).norm() < 1e-7 * fresh.displacement().norm());
}

TEST_CASE("set_parameters: a warm-started sweep after a parameter change equals a cold sweep", "[fe][set_parameters]") {
  const Parameters a = with({});
  const Parameters b = with({"media.elastin_shear_modulus_kPa=13", "adventitia.elastin_shear_modulus_kPa=13",
                             "media.collagen_k1_kPa=12", "adventitia.collagen_k1_kPa=12"});
  CrossSectionModel moved(a);
  SweepWarmStarts warm;
  pressure_sweep(moved, uniform_active_state(a, moved.mesh(), 1.0), a.sweep, warm);
  moved.set_parameters(b);
  const int warm_before = warm.warm_points;
  const SweepResult r = pressure_sweep(moved, uniform_active_state(b, moved.mesh(), 1.0), b.sweep, warm);
  CHECK(warm.warm_points > warm_before);  // the warm starts were used across the change
  CrossSectionModel fresh(b);
  const SweepResult c = pressure_sweep(fresh, uniform_active_state(b, fresh.mesh(), 1.0), b.sweep);
  REQUIRE(r.area.size() == c.area.size());
  for (std::size_t k = 0; k < c.area.size(); ++k) CHECK(r.area[k] == Approx(c.area[k]).epsilon(1e-8));
}

TEST_CASE("set_parameters: another mesh is refused", "[fe][set_parameters][errors]") {
  CrossSectionModel m(with({}));
  CHECK_THROWS_AS(m.set_parameters(with({"geometry.mesh_circumferential=40"})), InputError);
  CHECK_THROWS_AS(m.set_parameters(with({"geometry.inner_radius_mm=5"})), InputError);
  CHECK_NOTHROW(m.set_parameters(with({"geometry.axial_stretch=1.2"})));  // lambda_z is not the mesh
}
