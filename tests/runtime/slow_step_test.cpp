// One slow step as an object (runtime/coupling/slow_step.h): solve() iterates and commits nothing, commit() carries the
// accepted evaluation, the estimates' fixed point is the initial guess, local mode evaluates the prescribed
// TAWSS. With a stand-in local model whose chemistry relaxes with a known time constant.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "common/tone_maps.h"
#include "common/units.h"
#include "runtime/global/inflow.h"
#include "runtime/global/network.h"
#include "runtime/global/periodic.h"
#include "runtime/coupling/slow_step.h"
#include "tests/support/stand_in_local_model.h"

using namespace vasotone;

namespace {
constexpr double kTauC = 300.0;  // s, the stand-in's chemistry time constant

std::unique_ptr<vasotone_test::StandInLocal> stand_in(const Parameters& p) {
  auto response = [p](double media_no) {
    LocalResponse r;
    const double la = active_stretch(p, media_no * p.chemistry.no_basal_concentration);
    r.surrogate = Surrogate::table4_basal();
    r.surrogate.coefficients.a *= std::pow(la / p.tone.lambda_basal, 2.0);
    r.media.no_ratio = media_no;
    r.media.lambda_a = la;
    return r;
  };
  return std::make_unique<vasotone_test::StandInLocal>(response, kTauC);
}

// The stand-in answered as if expensive (source full), its plan offering its own answer as the estimate (counted).
struct Estimating final : LocalModel {
  std::unique_ptr<LocalModel> inner;
  bool offer = true;
  int estimates = 0, plans = 0;
  explicit Estimating(const Parameters& p) : inner(stand_in(p)) {}
  LocalResponse steady(const LocalQuery& q) override { return inner->steady(q); }
  ChemistryState steady_state(const LocalQuery& q) override { return inner->steady_state(q); }
  LocalResponse advance(const ChemistryState& s, const LocalQuery& q, double dt, ChemistryState* end) override {
    LocalResponse r = inner->advance(s, q, dt, end);
    r.source = LocalSource::Full;
    return r;
  }
  StepPlan plan_step(const ChemistryState&, const LocalQuery&, double) override {
    ++plans;
    StepPlan plan;
    plan.estimate = offer;
    return plan;
  }
  std::optional<LocalResponse> advance_estimate(const ChemistryState& s, const LocalQuery& q, double dt) override {
    if (!offer) return std::nullopt;
    ++estimates;
    return inner->advance(s, q, dt, nullptr);
  }
  std::string describe() const override { return "estimating stand-in"; }
};

Parameters study() {
  Parameters p;
  p.integration.method = IntegrationMethod::Sdirk3;
  p.coupling.slow_time_step = 120.0;
  p.coupling.tolerance = 1e-6;
  return p;
}

// The basal equilibrium of the stand-in (N = 1 at 100 mmHg: its law does not depend on p_mean).
PeriodicSolution basal_of(const Parameters& p, Network& net, LocalModel& m, int segment) {
  net.set_surrogate(segment, m.steady({1.0, 100 * units::mmHg, Pathology::Healthy}).surrogate);
  return solve_periodic(net, CosinePulse(p.heart.rate, p.heart.stroke_volume), p.integration);
}

struct Setup {
  Parameters p;
  Network net{p};
  int segment = net.active_segments().front();
  std::unique_ptr<LocalModel> model;
  PeriodicSolution basal;
  explicit Setup(std::unique_ptr<LocalModel> m, const Parameters& params = study()) : p(params), model(std::move(m)) {
    basal = basal_of(p, net, *model, segment);
  }
  SlowStepSolver solver() {
    return SlowStepSolver(p, net, {{segment, model.get(), Pathology::Healthy, basal.segments[segment].tawss}}, basal);
  }
};
}  // namespace

TEST_CASE("slow step: solve() commits nothing, commit() carries the accepted evaluation", "[scenario]") {
  Setup S(stand_in(study()));
  SlowStepSolver slow = S.solver();
  const double tau_b = S.basal.segments[S.segment].tawss;
  CHECK(slow.carried().tawss.front() == tau_b);
  CHECK(slow.carried().p_mean.front() == S.basal.segments[S.segment].p_mean);
  const CosinePulse basal_rate(S.p.heart.rate, S.p.heart.stroke_volume), doubled(2 * S.p.heart.rate, S.p.heart.stroke_volume);
  SlowStep r0;
  SlowStepSolver::Evaluation e0 = slow.solve(0, 0.0, basal_rate, r0);
  CHECK(e0.tawss.front() == Approx(tau_b).epsilon(1e-8));  // the basal state is the step-0 fixed point
  CHECK(r0.converged);
  slow.commit(std::move(e0), {false}, r0);
  REQUIRE(r0.segments.size() == 1);
  const double m0 = slow.carried().chemistry.front().media.no_ratio;
  CHECK(m0 == Approx(1.0).epsilon(1e-8));
  // Step 1 at twice the heart rate, solved twice: the same answer, the carried state untouched in between.
  SlowStep r1, r1_again;
  const SlowStepSolver::Evaluation a = slow.solve(1, 120.0, doubled, r1);
  const std::vector<double> carried_tawss = slow.carried().tawss;
  const SlowStepSolver::Evaluation b = slow.solve(1, 120.0, doubled, r1_again);
  CHECK(slow.carried().tawss == carried_tawss);
  CHECK(slow.carried().chemistry.front().media.no_ratio == m0);
  CHECK(a.tawss == b.tawss);
  CHECK(r1.iterations == r1_again.iterations);
  CHECK(r1.iterations >= 1);
  // The accepted evaluation is a fixed point (Eq. 33 on N) and its chemistry relaxed over dt from the carried state.
  const double tau = a.tawss.front(), N = slow.no_ratio(0, tau);
  CHECK(tau > 1.005 * tau_b);  // more flow, partly compensated by the dilation
  CHECK(slow.no_ratio(0, a.global.segments[S.segment].tawss) == Approx(N).margin(1e-5));
  const double m1 = m0 + (1.0 - std::exp(-120.0 / kTauC)) * (N - m0);
  CHECK(a.end_state.front().media.no_ratio == Approx(m1).epsilon(1e-12));
  const Eigen::VectorXd y_accepted = a.global.y_start;
  slow.commit(b, {true}, r1);
  CHECK(slow.carried().tawss == a.tawss);
  CHECK(slow.carried().chemistry.front().media.no_ratio == Approx(m1).epsilon(1e-12));
  CHECK(slow.carried().y_warm == y_accepted);
  CHECK(slow.carried().p_mean.front() == a.global.segments[S.segment].p_mean);
  REQUIRE(r1.segments.size() == 1);
  CHECK(r1.segments.front().out_of_range);
  CHECK(r1.segments.front().no_endothelial_ratio == N);
  CHECK(r1.segments.front().local_source == LocalSource::Table);
}

TEST_CASE("slow step: a local model's estimates give the initial guess, the answer is the model's own", "[scenario]") {
  const CosinePulse basal_rate(study().heart.rate, study().heart.stroke_volume);
  const CosinePulse doubled(2 * study().heart.rate, study().heart.stroke_volume);
  auto run = [&](bool offer, int* estimates) {
    auto m = std::make_unique<Estimating>(study());
    Estimating* e = m.get();
    e->offer = offer;
    Setup S(std::move(m));
    SlowStepSolver slow = S.solver();
    SlowStep r0, r1;
    slow.commit(slow.solve(0, 0.0, basal_rate, r0), {false}, r0);
    const int before = e->estimates;
    CHECK(e->plans == 0);  // step 0 is steady: nothing to plan
    SlowStepSolver::Evaluation a = slow.solve(1, 120.0, doubled, r1);
    *estimates = e->estimates - before;
    CHECK(e->plans == 1);  // once per step, before its fixed point
    CHECK(a.local.front().source == LocalSource::Full);
    return std::make_pair(a.tawss.front(), r1);
  };
  int with_estimates = 0, without = 0;
  const auto [tau_guessed, r_guessed] = run(true, &with_estimates);
  const auto [tau_plain, r_plain] = run(false, &without);
  CHECK(without == 0);
  CHECK(with_estimates > 0);
  // The estimate is the model's own answer: the fixed point proper starts at its solution.
  CHECK(r_guessed.iterations <= 1);
  CHECK(r_plain.iterations >= 2);
  CHECK(r_guessed.evaluations > 2 * r_guessed.iterations);  // the guess's global solves are counted
  CHECK(tau_guessed == Approx(tau_plain).epsilon(1e-5));
}

TEST_CASE("slow step: local mode plans and evaluates the prescribed TAWSS once, asks for no estimate", "[scenario]") {
  Parameters p = study();
  p.scenario.mode = ScenarioMode::Local;
  p.scenario.tawss_ratio_times = {0, 600};
  p.scenario.tawss_ratio_values = {1.0, 1.5};
  auto m = std::make_unique<Estimating>(p);
  Estimating* e = m.get();
  Network net(p);
  const int segment = net.active_segments().front();
  const PeriodicSolution basal = basal_of(p, net, *m, segment);
  const double tau_b = basal.segments[segment].tawss;
  SlowStepSolver slow(p, net, {{segment, m.get(), Pathology::Healthy, tau_b}}, basal);
  const CosinePulse inflow(p.heart.rate, p.heart.stroke_volume);
  SlowStep r0, r1;
  slow.commit(slow.solve(0, 0.0, inflow, r0), {false}, r0);
  SlowStepSolver::Evaluation a = slow.solve(1, 300.0, inflow, r1);
  CHECK(a.tawss.front() == Approx(1.25 * tau_b).epsilon(1e-12));
  CHECK(r1.iterations == 0);
  CHECK(e->estimates == 0);
  CHECK(e->plans == 1);
  slow.commit(std::move(a), {false}, r1);
  CHECK(r1.segments.front().tawss == Approx(1.25 * tau_b).epsilon(1e-12));  // the prescribed TAWSS is reported
  CHECK(slow.carried().p_mean.front() == basal.segments[segment].p_mean);  // local mode: the basal configuration
}

TEST_CASE("slow step: the fast fixed point (secant, warm starts, 1-beat iterates) converges to Aitken's", "[scenario]") {
  // Six slow steps of a heart-rate ramp, once with the paper's fixed point (Aitken, every periodic solve from the
  // last step's orbit, n_h beats throughout) and once with coupling.fixed_point = "secant",
  // periodic_warm_start = "evaluation", iterate_physical_beats = 1; both tolerances (coupling.tolerance and
  // integration.periodic_tolerance) tightened together: the accepted TAWSS and N of the two agree to within the
  // tolerance and closer with it, and the fast one needs fewer global solves.
  auto run = [](bool fast, double tol, double periodic_tol, int* solves) {
    Parameters p = study();
    p.coupling.tolerance = tol;
    p.integration.periodic_tolerance = periodic_tol;
    p.coupling.fixed_point = fast ? FixedPointMethod::Secant : FixedPointMethod::Aitken;
    p.coupling.periodic_warm_start = fast ? PeriodicWarmStart::Evaluation : PeriodicWarmStart::Step;
    p.coupling.iterate_physical_beats = fast ? 1 : 0;
    Setup S(stand_in(p), p);
    SlowStepSolver slow = S.solver();
    std::vector<double> out;
    *solves = 0;
    for (int k = 0; k <= 6; ++k) {
      const double rate = p.heart.rate * (1.0 + 0.25 * std::min(k, 4));
      const CosinePulse inflow(rate, p.heart.stroke_volume);
      SlowStep r;
      SlowStepSolver::Evaluation e = slow.solve(k, 120.0 * k, inflow, r);
      *solves += r.evaluations + 1;  // + the accepted evaluation at the fixed point
      out.push_back(e.global.segments[S.segment].tawss);
      out.push_back(slow.no_ratio(0, e.tawss.front()));
      slow.commit(std::move(e), {false}, r);
    }
    return out;
  };
  double previous = std::numeric_limits<double>::infinity();
  for (const auto& [tol, periodic_tol] : {std::pair{1e-3, 1e-5}, std::pair{1e-6, 1e-8}, std::pair{1e-9, 1e-11}}) {
    int solves_old = 0, solves_new = 0;
    const std::vector<double> a = run(false, tol, periodic_tol, &solves_old);
    const std::vector<double> b = run(true, tol, periodic_tol, &solves_new);
    double d = 0;
    for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::fabs(b[i] - a[i]) / std::fabs(a[i]));
    INFO("tolerance " << tol << " / " << periodic_tol << ": largest relative difference " << d << ", global solves "
                      << solves_new << " / " << solves_old);
    CHECK(d <= 10 * tol);
    CHECK(d < previous);
    CHECK(solves_new < solves_old);
    previous = d;
  }
  CHECK(previous < 1e-8);
}
