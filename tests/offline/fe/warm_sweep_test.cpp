// offline/sweep + offline/fe: the warm-started sweep of the full local model (pressure_sweep with
// SweepWarmStarts, CrossSectionModel::solve_warm) against the plain continuation sweep, on the default
// mesh and laws: same areas within the Newton tolerance, the warm path actually taken (and cheaper), and
// the load-step continuation taken as fallback when the warm start cannot converge.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/errors.h"
#include "common/units.h"
#include "offline/sweep/pressure_sweep.h"

using namespace vasotone;
using namespace vasotone::offline;

namespace {

// A lambda_a field in the healthy media: `mean` plus a smooth non-uniform part (angle and depth), as the
// chemistry produces it; element_state_from_active_stretch keeps the adventitia at (1, 1).
std::vector<InelasticState> field(const Parameters& p, const Mesh& mesh, double mean, double wave) {
  std::vector<double> la(mesh.num_elements());
  for (int e = 0; e < mesh.num_elements(); ++e) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (int a = 0; a < 4; ++a) c += 0.25 * mesh.nodes.col(mesh.elements(a, e));
    const double theta = std::atan2(c.y(), c.x());
    const double depth = (c.norm() - p.geometry.inner_radius) / p.geometry.intima_media_thickness;
    la[e] = mean + wave * (std::cos(2.0 * theta) + 0.5 * depth);
  }
  return element_state_from_active_stretch(p, mesh, la);
}

// Largest relative difference of two area lists.
double max_relative(const std::vector<double>& a, const std::vector<double>& b) {
  REQUIRE(a.size() == b.size());
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k] - b[k]) / std::abs(b[k]));
  return d;
}

// Both paths stop at the same residual test (1e-9 of the load scale), which leaves the lumen area
// within this of the exact equilibrium (measured: warm and cold agree to 1e-13); the field changes
// below move the area by > 1e-3 (checked), so a warm start that returned its guess would fail.
constexpr double area_tolerance = 1e-9;

}  // namespace

TEST_CASE("warm-started sweep equals a cold sweep within the Newton tolerance, with fewer Newton iterations",
          "[sweep][warm]") {
  const Parameters p;  // default mesh and laws: the full path's model
  const SweepParams& sp = p.sweep;
  CrossSectionModel warm_model(p);
  const auto s1 = field(p, warm_model.mesh(), 0.80, 0.0);
  // One evaluation later: the field moved as in a slow step of a heart-rate ramp (lambda_a mean
  // 0.80 -> 0.82, non-uniform), once more, and by 1e-5 (as between two evaluations near a fixed point).
  const std::vector<std::vector<InelasticState>> later = {field(p, warm_model.mesh(), 0.82, 0.004),
                                                          field(p, warm_model.mesh(), 0.825, 0.006),
                                                          field(p, warm_model.mesh(), 0.82501, 0.006)};

  SweepWarmStarts warm;
  const SweepResult first = pressure_sweep(warm_model, s1, sp, warm);
  CHECK(warm.cold_points == sp.steps + 1);  // nothing to start from yet: the plain continuation
  CHECK(warm.warm_points == 0);
  REQUIRE(warm.points.size() == static_cast<std::size_t>(sp.steps) + 1);
  {
    CrossSectionModel cold_model(p);
    CHECK(max_relative(first.area, pressure_sweep(cold_model, s1, sp).area) < area_tolerance);
  }

  for (std::size_t j = 0; j < later.size(); ++j) {
    const auto& s = later[j];
    const int warm_before = warm.warm_points, fallbacks_before = warm.fallbacks;
    const SweepResult w = pressure_sweep(warm_model, s, sp, warm);
    CrossSectionModel cold_model(p);
    cold_model.solve(0.0, s1);  // the cold path starts from the previous evaluation's unloaded state, too
    const SweepResult c = pressure_sweep(cold_model, s, sp);
    // p > 0: warm (chord or Newton). p = 0: warm only if the chord iterations converge (the p = 0
    // equilibrium need not be unique, pressure_sweep.h), which they do for the small change; from a
    // 0.02 change of lambda_a they do not (the unloaded wall is soft; measured), so the continuation.
    if (j + 1 < later.size()) {
      CHECK(warm.warm_points - warm_before == sp.steps);
      CHECK(warm.fallbacks - fallbacks_before == 1);
      CHECK(max_relative(w.area, first.area) > 1e-3);  // the field change is not negligible
    } else {
      CHECK(warm.warm_points - warm_before == sp.steps + 1);
      CHECK(warm.fallbacks == fallbacks_before);
    }
    CHECK(max_relative(w.area, c.area) < area_tolerance);
    CHECK(w.fit.surrogate.area(100 * units::mmHg) ==
          Approx(c.fit.surrogate.area(100 * units::mmHg)).epsilon(1e-6));
    CHECK(w.newton_iterations < c.newton_iterations);  // the point of it: full Newton steps saved
    // Left as the plain sweep leaves it: unloaded at this field.
    CHECK(warm_model.pressure() == 0.0);
    CHECK(warm_model.lumen_area() == Approx(w.area.front()).epsilon(1e-12));
  }
  const CrossSectionModel::WarmStats& st = warm_model.warm_stats();
  CHECK(st.chord_solves + st.newton_solves == warm.warm_points);
  CHECK(st.failures == warm.fallbacks);
}

TEST_CASE("warm-started sweep falls back to the load-step continuation when the warm start is far off",
          "[sweep][warm]") {
  const Parameters p;
  const SweepParams& sp = p.sweep;
  CrossSectionModel warm_model(p);
  const auto s1 = field(p, warm_model.mesh(), 0.80, 0.0);
  SweepWarmStarts warm;
  pressure_sweep(warm_model, s1, sp, warm);
  // Far off: every point's warm start is the solution at another pressure (the list reversed: p = 0
  // starts from the 250 mmHg solution, ...), and Newton gets 3 iterations per solve. Those cannot
  // converge from 100+ mmHg away; the continuation, which may cut its load steps, still does.
  std::reverse(warm.points.begin(), warm.points.end());
  warm_model.newton_options().max_iterations = 3;
  const auto s2 = field(p, warm_model.mesh(), 0.82, 0.004);
  const SweepResult w = pressure_sweep(warm_model, s2, sp, warm);
  CHECK(warm.fallbacks >= 2);  // measured: 10 of 11 (the middle point's guess is its own solution)
  CHECK(warm_model.warm_stats().failures == warm.fallbacks);
  CHECK(warm.warm_points + warm.fallbacks == sp.steps + 1);

  CrossSectionModel cold_model(p);
  const SweepResult c = pressure_sweep(cold_model, s2, sp);
  CHECK(max_relative(w.area, c.area) < area_tolerance);

  // The fallback refilled the warm starts: the next sweep (default Newton options) is warm everywhere.
  warm_model.newton_options().max_iterations = NewtonOptions{}.max_iterations;
  const int fallbacks = warm.fallbacks, warm_before = warm.warm_points;
  const SweepResult w3 = pressure_sweep(warm_model, s2, sp, warm);
  CHECK(warm.fallbacks == fallbacks);
  CHECK(warm.warm_points - warm_before == sp.steps + 1);
  CHECK(max_relative(w3.area, c.area) < area_tolerance);
}

TEST_CASE("solve_warm refuses a warm start it cannot use and leaves the model unchanged", "[sweep][warm]") {
  Parameters p;
  p.geometry.mesh_circumferential = 48;
  p.geometry.mesh_radial_media = 5;
  p.geometry.mesh_radial_adventitia = 3;
  CrossSectionModel a(p), b(p);
  const auto s = uniform_active_state(p, a.mesh(), 0.8);
  CrossSectionModel::WarmStart empty;
  CHECK_FALSE(empty.valid());
  CHECK_FALSE(a.solve_warm(0.0, s, empty));  // never solved, empty guess
  a.solve(100 * units::mmHg, s);
  CrossSectionModel::WarmStart w;
  a.store_warm_start(w);
  CHECK(w.valid());
  b.solve(0.0, s);
  const double area_b = b.lumen_area();
  CHECK_FALSE(b.solve_warm(100 * units::mmHg, s, w));  // another model's warm start
  CHECK(b.lumen_area() == area_b);
  CHECK(b.pressure() == 0.0);
  CHECK(a.solve_warm(100 * units::mmHg, s, w));        // its own: already converged, no iteration
  CHECK(a.warm_stats().chord_iterations == 0);
}

// CrossSectionModel::solve_from_warm: the homotopy from a warm start's equilibrium (its own pressure and field) to a
// new field at the same pressure. Where the equilibrium is unique it must be the one solve() reaches from the
// unloaded state (an independent path: pressure continuation from p = 0 on a fresh model); a warm start it cannot
// use leaves the model as it was.
TEST_CASE("solve_from_warm carries a warm start's equilibrium along the field to the equilibrium of solve()",
          "[sweep][warm]") {
  Parameters p;
  p.geometry.mesh_circumferential = 48;
  p.geometry.mesh_radial_media = 5;
  p.geometry.mesh_radial_adventitia = 3;
  CrossSectionModel a(p), fresh(p), other(p);
  const double P = 100 * units::mmHg;
  const auto s1 = field(p, a.mesh(), 0.80, 0.0), s2 = field(p, a.mesh(), 0.86, 0.006);
  a.solve(P, s1);
  CrossSectionModel::WarmStart w;
  a.store_warm_start(w);
  a.solve(0.0, s1);  // the model elsewhere: the homotopy must start from w, not from here
  std::string why;
  CrossSectionModel::WarmStart empty;
  CHECK_FALSE(a.solve_from_warm(P, s2, empty, why));
  CHECK(a.pressure() == 0.0);
  other.solve(0.0, s1);
  const double area_other = other.lumen_area();
  CHECK_FALSE(other.solve_from_warm(P, s2, w, why));  // another model's warm start
  CHECK(other.lumen_area() == area_other);
  CHECK(other.pressure() == 0.0);

  REQUIRE(a.solve_from_warm(P, s2, w, why));
  CHECK(a.warm_stats().field_paths == 1);
  CHECK(a.pressure() == P);
  fresh.solve(P, s2);
  CHECK(std::abs(a.lumen_area() - fresh.lumen_area()) < area_tolerance * fresh.lumen_area());
  // The field change moves the area well beyond that tolerance: a homotopy that returned its start would fail.
  a.solve(P, s1);
  CHECK(std::abs(a.lumen_area() - fresh.lumen_area()) > 1e-3 * fresh.lumen_area());
}

TEST_CASE("the warm-started sweep on two models in two threads equals the one-model sweep", "[sweep][warm][threads]") {
  const Parameters p;
  CrossSectionModel one(p), first(p), second(p);
  const std::vector<std::vector<InelasticState>> fields = {field(p, one.mesh(), 0.80, 0.0),
                                                           field(p, one.mesh(), 0.82, 0.004),
                                                           field(p, one.mesh(), 0.825, 0.006)};
  SweepWarmStarts serial_warm;
  std::vector<SweepWarmStarts> parallel_warm(2);
  const std::vector<CrossSectionModel*> models{&first, &second};
  for (const auto& s : fields) {
    const SweepResult a = pressure_sweep(one, s, p.sweep, serial_warm);
    const SweepResult b = pressure_sweep(models, s, p.sweep, parallel_warm);
    CHECK(b.pressure == a.pressure);
    CHECK(max_relative(b.area, a.area) < area_tolerance);
    CHECK(std::abs(b.fit.surrogate.coefficients.a / a.fit.surrogate.coefficients.a - 1) < 1e-6);
    // The first model is left unloaded, as by the one-model sweep.
    CHECK(std::abs(first.lumen_area() / b.area.front() - 1) < 1e-14);
  }
  // Both models solved points, from their own warm starts after the first evaluation.
  CHECK(parallel_warm[0].warm_points > 0);
  CHECK(parallel_warm[1].warm_points > 0);
  // p = 0 and the odd points k = 1, 3, ... on the first model, the even points k >= 2 on the second.
  const int n = p.sweep.steps, on_second = n / 2, on_first = n + 1 - on_second;
  CHECK(parallel_warm[0].warm_points + parallel_warm[0].cold_points + parallel_warm[0].fallbacks == 3 * on_first);
  CHECK(parallel_warm[1].warm_points + parallel_warm[1].cold_points + parallel_warm[1].fallbacks == 3 * on_second);
  // A wrong number of warm-start sets is an input error, not a crash.
  std::vector<SweepWarmStarts> wrong(1);
  CHECK_THROWS_AS(pressure_sweep(models, fields[0], p.sweep, wrong), InputError);
}
