// The full local model (offline/local): solve_local_steady's basal exactness and monotone response, the
// pathology and no-regulation variants, the lag fit of step responses, and the full-FE LocalModel.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "common/errors.h"
#include "offline/chemistry/wall_chemistry.h"
#include "offline/fe/cross_section_model.h"
#include "offline/local/full_local_model.h"
#include "offline/local/local_steady.h"
#include "offline/local/step_response.h"
#include "table_test_support.h"

using namespace vasotone;

TEST_CASE("solve_local_steady at N = 1 is the basal state exactly, and its sweep the uniform-lambda_b sweep") {
  const Parameters p = testing::coarse_parameters();
  const double pm = 100 * units::mmHg;
  const LocalSteadyState S = offline::solve_local_steady(p, 1.0, pm);
  const offline::Mesh mesh = offline::build_mesh(p.geometry, p.calcification);
  for (int e = 0; e < mesh.num_elements(); ++e) {
    const double expect = mesh.tissue[e] == offline::Tissue::Media ? p.tone.lambda_basal : 1.0;
    CHECK(S.lambda_a[e] == Approx(expect).margin(1e-12));
    CHECK(S.lambda_s[e] == Approx(offline::InelasticState{}.lambda_s + (mesh.tissue[e] == offline::Tissue::Media
                                                                             ? p.tone.xi_c * (p.tone.lambda_basal - 1)
                                                                             : 0.0))
                               .margin(1e-12));
  }
  const double c_no_b = p.chemistry.no_basal_concentration, c_ros_b = p.derived().ros_basal_concentration;
  CHECK(*std::max_element(S.c_no.begin(), S.c_no.end()) == Approx(c_no_b).epsilon(1e-9));
  CHECK(*std::min_element(S.c_no.begin(), S.c_no.end()) == Approx(c_no_b).epsilon(1e-9));
  CHECK(*std::max_element(S.c_ros.begin(), S.c_ros.end()) == Approx(c_ros_b).epsilon(1e-9));
  CHECK(S.media.no_ratio == Approx(1.0).epsilon(1e-10));
  CHECK(S.media.lambda_a == Approx(p.tone.lambda_basal).epsilon(1e-12));
  offline::CrossSectionModel model(p);
  const offline::SweepResult sw =
      offline::pressure_sweep(model, offline::uniform_active_state(p, model.mesh(), p.tone.lambda_basal), p.sweep);
  REQUIRE(sw.area.size() == S.sweep_area.size());
  for (std::size_t k = 0; k < sw.area.size(); ++k) CHECK(S.sweep_area[k] == Approx(sw.area[k]).epsilon(1e-7));
  CHECK(S.unloaded_radius() == Approx(std::sqrt(sw.area[0] / units::pi)).epsilon(1e-7));
  CHECK_THROWS_AS(offline::solve_local_steady(p, -0.1, pm), InputError);
}

TEST_CASE("more endothelial NO relaxes the wall: lambda_a, unloaded and loaded areas increase with N") {
  const Parameters p = testing::coarse_parameters();
  const double pm = 100 * units::mmHg;
  double la = 0, a0 = 0, a100 = 0;
  for (double N : {0.9, 0.97, 1.0, 1.03, 1.1}) {
    const auto S = offline::solve_local_steady(p, N, pm);
    CHECK(S.media.lambda_a > la);
    CHECK(S.unloaded_area > a0);
    CHECK(S.fit.area(100 * units::mmHg) > a100);
    CHECK((S.media.no_ratio - 1) * (N - 1) >= 0);  // the media follows the endothelium
    la = S.media.lambda_a;
    a0 = S.unloaded_area;
    a100 = S.fit.area(100 * units::mmHg);
  }
}

TEST_CASE("calcified and unregulated variants: no SMC in the calcified sector, lambda_b without regulation") {
  Parameters p = testing::coarse_parameters();
  p.calcification.enabled = true;
  const offline::Mesh mesh = offline::build_mesh(p.geometry, p.calcification);
  const auto S = offline::solve_local_steady(p, 1.2, 100 * units::mmHg);
  int calcified = 0;
  for (int e = 0; e < mesh.num_elements(); ++e)
    if (mesh.tissue[e] != offline::Tissue::Media) {
      CHECK(S.lambda_a[e] == 1.0);
      CHECK(S.lambda_s[e] == 1.0);
      calcified += mesh.tissue[e] == offline::Tissue::Calcified;
    }
  CHECK(calcified > 0);
  p.tone.regulation = false;
  const offline::SweepResult sw = offline::unregulated_sweep(p);
  const auto U = offline::solve_local_steady(p, 1.5, 150 * units::mmHg, &sw);
  for (int e = 0; e < mesh.num_elements(); ++e)
    CHECK(U.lambda_a[e] == (mesh.tissue[e] == offline::Tissue::Media ? p.tone.lambda_basal : 1.0));
  CHECK(U.media.no_ratio > 1.0);  // the chemistry still responds
  // The reused sweep is the one the point would have run (to the FE Newton tolerance).
  const auto V = offline::solve_local_steady(p, 1.5, 150 * units::mmHg);
  for (std::size_t k = 0; k < V.sweep_area.size(); ++k) CHECK(U.sweep_area[k] == Approx(V.sweep_area[k]).epsilon(1e-7));
  p.tone.regulation = true;
  CHECK_THROWS_AS(offline::unregulated_sweep(p), InputError);
}

TEST_CASE("fit_lags recovers lag weights from an exact response and fits a diffusive one") {
  const auto& r = table::transient_rates();
  std::vector<double> t, y, z;
  for (int i = 1; i <= 180; ++i) t.push_back(10.0 * i);
  const double w2 = 0.25, w4 = 0.6, w7 = 0.15;
  for (double s : t) {
    y.push_back(w2 * (1 - std::exp(-r[2] * s)) + w4 * (1 - std::exp(-r[4] * s)) + w7 * (1 - std::exp(-r[7] * s)));
    // an S-shaped response (gamma type, a double pole): what a point deep in a diffusing wall sees
    z.push_back(1.0 - std::exp(-0.02 * s) * (1 + 0.02 * s));
  }
  const offline::LagFit f = offline::fit_lags(t, y);
  double sum = 0;
  for (int k = 0; k < table::kTransientRates; ++k) {
    CHECK(f.weights[k] >= 0);
    sum += f.weights[k];
  }
  CHECK(sum == Approx(1.0).epsilon(1e-12));
  CHECK(f.weights[2] == Approx(w2).margin(1e-5));
  CHECK(f.weights[4] == Approx(w4).margin(1e-5));
  // rates >= r_7 = 1.3/s have decayed by the first sample (10 s): only their total weight is identifiable
  CHECK(f.weights[7] + f.weights[8] + f.weights[9] == Approx(w7).margin(1e-5));
  CHECK(f.rms < 1e-6);
  const offline::LagFit g = offline::fit_lags(t, z);  // not representable exactly with w >= 0 (0.035 measured)
  CHECK(g.rms < 0.05);
  CHECK(g.rms > 1e-4);
}

TEST_CASE("the wall's NO step response rises to the new steady state within minutes") {
  const Parameters p = testing::coarse_parameters();
  const offline::StepResponse R = offline::no_step_response(p, 1.0, 100 * units::mmHg, 0.05, 1800);
  CHECK(R.m_inf > R.m0);
  REQUIRE(!R.y.empty());
  CHECK(R.y.front() > 0);
  CHECK(R.y.front() < 0.9);  // not instantaneous: diffusion through the wall
  CHECK(R.y.back() == Approx(1.0).margin(0.01));
  CHECK(R.fit.rms < 0.02);
  REQUIRE(R.row_fit.size() == static_cast<std::size_t>(offline::build_mesh(p.geometry, p.calcification).n_radial_media));
  // deeper rows lag: the time to half response grows with depth
  auto half_time = [&](const std::vector<double>& y) {
    for (std::size_t i = 0; i < y.size(); ++i)
      if (y[i] >= 0.5) return R.t[i];
    return R.t.back();
  };
  CHECK(half_time(R.row_y.back()) > half_time(R.row_y.front()));
}

TEST_CASE("full-FE LocalModel: steady equals solve_local_steady, transients start from and relax to it") {
  const Parameters p = testing::coarse_parameters();
  auto m = offline::make_full_local_model(p);
  const double pm = 100 * units::mmHg;
  const LocalResponse r = m->steady({1.05, pm, Pathology::Healthy});
  const auto S = offline::solve_local_steady(p, 1.05, pm);
  CHECK(r.source == LocalSource::Full);
  for (std::size_t k = 0; k < S.sweep_pressure.size(); ++k) {
    const double pk = S.sweep_pressure[k];
    CHECK(r.surrogate.eq27_area(pk) == Approx(S.fit.area(pk)).epsilon(1e-5));
    CHECK(r.surrogate.area(pk) == Approx(S.sweep_area[k]).epsilon(1e-5));  // the PCHIP law passes through the points
  }
  CHECK(r.media.lambda_a == Approx(S.media.lambda_a).epsilon(1e-6));
  // From a steady state at N held constant, a transient stays there.
  ChemistryState s = m->steady_state({1.05, pm, Pathology::Healthy}), e;
  const LocalResponse a = m->advance(s, {1.05, pm, Pathology::Healthy}, 60.0, &e);
  for (double pk : S.sweep_pressure) CHECK(a.surrogate.area(pk) == Approx(r.surrogate.area(pk)).epsilon(1e-4));
  CHECK(m->owns(e));
  // A state carries its lambda_a field, one value per mechanics element: the steady one solve_local_steady's.
  const std::vector<double> field = m->active_stretch(s);
  REQUIRE(field.size() == S.lambda_a.size());
  for (std::size_t k = 0; k < field.size(); ++k) CHECK(field[k] == Approx(S.lambda_a[k]).margin(1e-6));
  // A long hold after a step relaxes to the new steady state.
  ChemistryState cur = s;
  LocalResponse last;
  for (int k = 0; k < 20; ++k) {
    last = m->advance(cur, {0.95, pm, Pathology::Healthy}, 60.0, &e);
    cur = e;
  }
  const LocalResponse target = m->steady({0.95, pm, Pathology::Healthy});
  CHECK(last.media.no_ratio == Approx(target.media.no_ratio).epsilon(1e-3));
  CHECK(last.media.lambda_a == Approx(target.media.lambda_a).epsilon(1e-3));
  ChemistryState foreign = s;
  foreign.data.assign(table::kTransientRates, 1.0);  // a state of the table's lag model
  CHECK_FALSE(m->owns(foreign));
  CHECK(m->active_stretch(foreign).empty());
  CHECK_THROWS_AS(m->advance(foreign, {1.0, pm, Pathology::Healthy}, 60.0, nullptr), InputError);
}
