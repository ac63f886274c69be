// The slow-time driver with a stand-in local model whose response is known in closed form: the driver's
// plumbing (tau_b, exact basal equilibrium, fixed point per step, schedules, state carrying, failure
// handling) is tested here; the physics of the real local model is tested in tests/offline and
// tests/verification.
#include <catch2/catch.hpp>

#include <cmath>

#include "common/tone_maps.h"
#include "runtime/scenario_runner.h"

using namespace vasotone;

namespace {
// Lumen area law: Table 4's basal surrogate with `a` scaled by (lambda_a(N)/lambda_b)^gain; chemistry that
// relaxes the media NO towards the endothelial value with a first-order time constant tau_c.
class StandInLocal : public LocalModel {
 public:
  StandInLocal(const Parameters& p, double gain, double tau_c) : p_(p), gain_(gain), tau_c_(tau_c) {}
  LocalResponse at(double media_no) const {
    LocalResponse r;
    const double la = active_stretch(p_, media_no * p_.chemistry.no_basal_concentration);
    r.surrogate = Surrogate::table4_basal();
    r.surrogate.a *= std::pow(la / p_.tone.lambda_basal, gain_);
    r.no_media_mean = media_no;
    r.lambda_a_media_mean = la;
    r.unloaded_radius = std::sqrt(r.surrogate.area(0) / units::pi);
    return r;
  }
  LocalResponse steady(const LocalQuery& q) override { return at(q.no_ratio); }
  ChemistryState steady_state(const LocalQuery& q) override {
    ChemistryState s;
    s.no_ratio = q.no_ratio;
    s.no_media_mean = q.no_ratio;
    return s;
  }
  LocalResponse advance(const ChemistryState& start, const LocalQuery& q, double dt, ChemistryState* end) override {
    const double w = 1.0 - std::exp(-dt / tau_c_);
    const double m = start.no_media_mean + w * (q.no_ratio - start.no_media_mean);
    if (end) {
      *end = start;
      end->no_ratio = q.no_ratio;
      end->no_media_mean = m;
    }
    return at(m);
  }
  std::string describe() const override { return "stand-in"; }

 private:
  Parameters p_;
  double gain_, tau_c_;
};

Parameters heart_rate_study(double alpha) {
  Parameters p;
  p.integration.method = "sdirk3";
  p.scenario.duration = 20 * 60.0;
  p.scenario.heart_rate_times = {0, 300, 600};
  p.scenario.heart_rate_values = {1.0, 1.0, 2.0};
  p.coupling.slow_time_step = 120.0;
  p.endothelium.alpha_dys = alpha;
  return p;
}
}  // namespace

TEST_CASE("scenario: schedules are piecewise linear and held outside", "[scenario]") {
  const std::vector<double> t{0, 300, 600}, v{1, 1, 2};
  REQUIRE(schedule_value(t, v, -5, 0) == 1);
  REQUIRE(schedule_value(t, v, 450, 0) == Approx(1.5));
  REQUIRE(schedule_value(t, v, 900, 0) == 2);
  REQUIRE(schedule_value({}, {}, 10, 7) == 7);
}

TEST_CASE("scenario: the basal state is an exact equilibrium of the coupled model", "[scenario]") {
  Parameters p;
  p.integration.method = "sdirk3";
  p.scenario.duration = 3 * 60.0;
  const ScenarioResult r = run_scenario(p, [&] { return std::make_unique<StandInLocal>(p, 2.0, 300.0); }, nullptr);
  REQUIRE(r.complete);
  REQUIRE(r.steps.size() == 4);
  for (const auto& s : r.steps) {
    const auto& a = s.segments.front();
    // Exact up to the periodic solve's own tolerance (each step re-solves the beats from a warm start).
    REQUIRE(a.tawss == Approx(r.tau_b).epsilon(1e-8));
    REQUIRE(a.no_endothelial_ratio == Approx(1.0).epsilon(1e-8));
    REQUIRE(a.lambda_a_media_mean == Approx(p.tone.lambda_basal).epsilon(1e-8));
    REQUIRE(s.iterations <= 1);
  }
}

TEST_CASE("scenario: a heart-rate rise raises TAWSS, more with endothelial dysfunction", "[scenario]") {
  double rise[2];
  int idx = 0;
  for (double alpha : {0.0, 0.9}) {
    const Parameters p = heart_rate_study(alpha);
    const ScenarioResult r = run_scenario(p, [&] { return std::make_unique<StandInLocal>(p, 2.0, 300.0); }, nullptr);
    REQUIRE(r.complete);
    for (const auto& s : r.steps) REQUIRE(s.converged);
    const auto& last = r.steps.back().segments.front();
    // Every converged step is a fixed point: the TAWSS it reports is what its N was computed from.
    REQUIRE(last.no_endothelial_ratio == Approx(endothelial_no_ratio(p, last.tawss, r.tau_b, alpha)).epsilon(1e-9));
    rise[idx++] = last.tawss / r.tau_b - 1;
    REQUIRE(r.steps.back().heart_rate == Approx(2.0));
  }
  INFO("TAWSS rise: responsive " << rise[0] << ", dysfunctional " << rise[1]);
  REQUIRE(rise[0] > 0);
  REQUIRE(rise[1] > rise[0]);
}

TEST_CASE("scenario: a fixed point that cannot converge leaves a partial, incomplete result", "[scenario]") {
  Parameters p = heart_rate_study(0.0);
  p.coupling.max_iterations = 2;
  p.coupling.tolerance = 1e-14;
  const ScenarioResult r = run_scenario(p, [&] { return std::make_unique<StandInLocal>(p, 2.0, 300.0); }, nullptr);
  REQUIRE(!r.complete);
  REQUIRE(!r.failure.empty());
  REQUIRE(!r.steps.empty());
  REQUIRE(!r.steps.back().converged);
}
