// Aitken-Steffensen on analytic transfer functions with known fixed points (Eq. 32-33).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "runtime/coupling/fixed_point.h"

using namespace vasotone;

namespace {
const auto identity_ratio = [](double tau) { return tau; };  // err measured directly on tau
}

TEST_CASE("fixed point: an affine transfer function is solved by one Steffensen update", "[coupling]") {
  const double tau_star = 2.2;
  auto g = [&](double t) { return tau_star + 0.6 * (t - tau_star); };
  FixedPointOptions o;
  o.tolerance = 1e-12;
  const auto r = solve_tawss_fixed_point(g, identity_ratio, 1.74, o);
  REQUIRE(r.converged);
  REQUIRE(r.tau == Approx(tau_star).epsilon(1e-14));
  REQUIRE(r.history.front().tau == 1.74);
  // First update lands on tau*, the second confirms it (g(tau*) = tau* to round-off).
  REQUIRE(r.iterations <= 2);
  REQUIRE(std::fabs(r.history[0].tau - r.history[0].g) > 0);
}

TEST_CASE("fixed point: quadratic convergence on a nonlinear g", "[coupling]") {
  const double tau_star = 1.9;
  // g'(tau*) = 0.7 (a contraction slow enough that plain iteration needs ~60 steps for 1e-10).
  auto g = [&](double t) { const double e = t - tau_star; return tau_star + 0.7 * e + 0.4 * e * e; };
  FixedPointOptions o;
  o.tolerance = 1e-13;
  const auto r = solve_tawss_fixed_point(g, identity_ratio, 1.2, o);
  REQUIRE(r.converged);
  REQUIRE(r.tau == Approx(tau_star).epsilon(1e-12));
  REQUIRE(r.iterations <= 6);
  // Observed order from successive errors e_{j+1} ~ C e_j^q.
  std::vector<double> e;
  for (const auto& it : r.history) e.push_back(std::fabs(it.tau - tau_star));
  REQUIRE(e.size() >= 4);
  const double q = std::log(e[3] / e[2]) / std::log(e[2] / e[1]);
  INFO("errors " << e[0] << " " << e[1] << " " << e[2] << " " << e[3] << " order " << q);
  REQUIRE(q > 1.8);
}

TEST_CASE("fixed point: the printed '+' sign of Eq. 32 would diverge on an affine g", "[coupling][paper]") {
  // tau + (g - tau)^2 / (gg - 2 g + tau) = tau + (tau - tau*) for affine g: the error doubles.
  const double tau_star = 2.0, tau = 1.5;
  auto g = [&](double t) { return tau_star + 0.5 * (t - tau_star); };
  const double d = g(g(tau)) - 2 * g(tau) + tau;
  const double plus = tau + (g(tau) - tau) * (g(tau) - tau) / d;
  const double minus = tau - (g(tau) - tau) * (g(tau) - tau) / d;
  REQUIRE(std::fabs(plus - tau_star) == Approx(2 * std::fabs(tau - tau_star)));
  REQUIRE(minus == Approx(tau_star));
}

TEST_CASE("fixed point: the halving restart rescues an overshooting iteration", "[coupling]") {
  // A cubic transfer function: plain Steffensen from tau = 3 makes an update larger than the one before
  // (err_{j+1} > err_j), which is when the paper halves back.
  const double tau_star = 1.0;
  auto g = [&](double t) { const double e = t - tau_star; return tau_star + 0.5 * e - 0.8 * e * e * e; };
  FixedPointOptions o;
  o.tolerance = 1e-10;
  o.max_iterations = 200;
  const auto r = solve_tawss_fixed_point(g, identity_ratio, 3.0, o);
  INFO("iterations " << r.iterations << " restarts " << r.restarts << " " << r.message);
  REQUIRE(r.converged);
  REQUIRE(r.restarts > 0);
  REQUIRE(r.tau == Approx(tau_star).margin(1e-9));
}

TEST_CASE("fixed point: a transfer function without fixed point fails cleanly", "[coupling]") {
  auto g = [](double t) { return t + 0.5 + 0.01 * std::sin(t); };  // g(t) > t everywhere
  FixedPointOptions o;
  o.max_iterations = 20;
  const auto r = solve_tawss_fixed_point(g, identity_ratio, 1.74, o);
  REQUIRE(!r.converged);
  REQUIRE(!r.message.empty());
  REQUIRE(r.history.size() > 0);  // partial history kept for the caller to write out
}

TEST_CASE("fixed point: two segments coupled through g converge componentwise", "[coupling]") {
  // tau_0* = 1.5, tau_1* = 2.5 for a weakly coupled affine-plus-quadratic map.
  auto g = [](const std::vector<double>& t) {
    const double e0 = t[0] - 1.5, e1 = t[1] - 2.5;
    return std::vector<double>{1.5 + 0.5 * e0 + 0.05 * e1 + 0.1 * e0 * e0, 2.5 + 0.03 * e0 + 0.6 * e1};
  };
  FixedPointOptions o;
  o.tolerance = 1e-12;
  const auto r = solve_tawss_fixed_point(g, [](int, double t) { return t; }, {1.74, 1.74}, o);
  INFO(r.message);
  REQUIRE(r.converged);
  REQUIRE(r.tau[0] == Approx(1.5).epsilon(1e-10));
  REQUIRE(r.tau[1] == Approx(2.5).epsilon(1e-10));
  // The scalar and the one-component vector method take the same path.
  auto gs = [](double t) { const double e = t - 1.9; return 1.9 + 0.7 * e + 0.4 * e * e; };
  const auto a = solve_tawss_fixed_point(gs, [](double t) { return t; }, 1.2, o);
  const auto b = solve_tawss_fixed_point([&](const std::vector<double>& t) { return std::vector<double>{gs(t[0])}; },
                                         [](int, double t) { return t; }, {1.2}, o);
  REQUIRE(a.iterations == b.iterations);
  REQUIRE(a.tau == b.tau[0]);
}

// ---- coupling.fixed_point = "secant" ----

namespace {
FixedPointOptions secant_options(double tolerance) {
  FixedPointOptions o;
  o.tolerance = tolerance;
  o.method = FixedPointMethod::Secant;
  return o;
}
}  // namespace

TEST_CASE("fixed point (secant): without a slope the first update is Aitken's, then one evaluation an update",
          "[coupling]") {
  const double tau_star = 1.9;
  int calls = 0;
  auto g = [&](const std::vector<double>& t) {
    ++calls;
    const double e = t[0] - tau_star;
    return std::vector<double>{tau_star - 3.0 * e + 0.4 * e * e};  // a slope like the heart-rate studies' (< 0)
  };
  const auto ratio = [](int, double t) { return t; };
  const auto r = solve_tawss_fixed_point(g, ratio, {1.7}, secant_options(1e-12));
  INFO(r.message);
  REQUIRE(r.converged);
  REQUIRE(r.tau[0] == Approx(tau_star).epsilon(1e-12));
  REQUIRE(!r.history[0].gg.empty());  // no slope known: Aitken's two evaluations
  for (std::size_t j = 1; j < r.history.size(); ++j) REQUIRE(r.history[j].gg.empty());
  REQUIRE(r.evaluations == static_cast<int>(r.history.size()) + 1);
  REQUIRE(calls == r.evaluations);
  // The slope it ends with is g'(tau*) = -3 (a secant through two points near tau*).
  REQUIRE(r.slope[0] == Approx(-3.0).epsilon(1e-3));
  // The same fixed point as Aitken-Steffensen, with fewer evaluations.
  FixedPointOptions a;
  a.tolerance = 1e-12;
  const auto ra = solve_tawss_fixed_point(g, ratio, {1.7}, a);
  REQUIRE(ra.converged);
  REQUIRE(r.tau[0] == Approx(ra.tau[0]).epsilon(1e-12));
  REQUIRE(r.evaluations < ra.evaluations);
}

TEST_CASE("fixed point (secant): a carried exact slope solves an affine g in one evaluation", "[coupling]") {
  const double tau_star = 2.2;
  auto g = [&](const std::vector<double>& t) { return std::vector<double>{tau_star - 5.0 * (t[0] - tau_star)}; };
  const auto r = solve_tawss_fixed_point(g, [](int, double t) { return t; }, {1.74}, secant_options(1e-12), {-5.0});
  REQUIRE(r.converged);
  REQUIRE(r.tau[0] == Approx(tau_star).epsilon(1e-14));
  REQUIRE(r.history[0].gg.empty());
  REQUIRE(r.iterations <= 2);  // the first update lands on tau*, the second confirms it
  REQUIRE(r.evaluations == r.iterations);
}

TEST_CASE("fixed point (secant): an unusable carried slope falls back to Aitken", "[coupling]") {
  const double tau_star = 2.2;
  auto g = [&](const std::vector<double>& t) { return std::vector<double>{tau_star + 0.5 * (t[0] - tau_star)}; };
  const auto ratio = [](int, double t) { return t; };
  for (double s : {std::numeric_limits<double>::quiet_NaN(), kMaxSlope, 3.0}) {
    const auto r = solve_tawss_fixed_point(g, ratio, {1.74}, secant_options(1e-12), {s});
    INFO("carried slope " << s);
    REQUIRE(r.converged);
    REQUIRE(!r.history[0].gg.empty());
    REQUIRE(r.tau[0] == Approx(tau_star).epsilon(1e-14));
    REQUIRE(r.slope[0] == Approx(0.5).epsilon(1e-9));
  }
}

TEST_CASE("fixed point (secant): converges to Aitken's fixed point as the tolerance is tightened", "[coupling]") {
  // A strongly curved g (its slope runs from -8 to -2 over the start interval, as in a heart-rate ramp's slow
  // step) and a wrong carried slope: the two methods stop at different points within the tolerance, and their
  // difference falls with it.
  const double tau_star = 1.70273;
  auto g = [&](const std::vector<double>& t) {
    const double e = t[0] - tau_star;
    return std::vector<double>{tau_star - 5.0 * e + 30.0 * e * e};
  };
  const auto ratio = [](int, double t) { return t / 1.66; };  // N-like: tau relative to a basal TAWSS
  double previous = std::numeric_limits<double>::infinity();
  for (double tol : {1e-3, 1e-5, 1e-7, 1e-9}) {
    FixedPointOptions a;
    a.tolerance = tol;
    const auto ra = solve_tawss_fixed_point(g, ratio, {1.6886}, a);
    const auto rs = solve_tawss_fixed_point(g, ratio, {1.6886}, secant_options(tol), {-7.0});
    REQUIRE(ra.converged);
    REQUIRE(rs.converged);
    const double d = std::fabs(rs.tau[0] - ra.tau[0]);
    INFO("tolerance " << tol << ": |secant - aitken| " << d << ", evaluations " << rs.evaluations << " / "
                      << ra.evaluations);
    REQUIRE(d <= 1.66 * tol);
    REQUIRE(std::fabs(rs.tau[0] - tau_star) <= 1.66 * tol);
    REQUIRE(d <= previous);
    previous = d;
  }
  REQUIRE(previous < 1e-10);
}

TEST_CASE("fixed point (secant): two segments, componentwise slopes", "[coupling]") {
  auto g = [](const std::vector<double>& t) {
    const double e0 = t[0] - 1.5, e1 = t[1] - 2.5;
    return std::vector<double>{1.5 - 2.0 * e0 + 0.05 * e1 + 0.1 * e0 * e0, 2.5 + 0.03 * e0 - 0.6 * e1};
  };
  const auto r = solve_tawss_fixed_point(g, [](int, double t) { return t; }, {1.74, 2.3}, secant_options(1e-12));
  INFO(r.message);
  REQUIRE(r.converged);
  REQUIRE(r.tau[0] == Approx(1.5).epsilon(1e-10));
  REQUIRE(r.tau[1] == Approx(2.5).epsilon(1e-10));
}

TEST_CASE("fixed point (secant): slopes from evaluations too close together are not taken", "[coupling]") {
  std::vector<double> s{-2.0};
  update_secant_slopes(s, {1.0}, {1.5}, {1.0 + 0.1 * kSlopeSeparation}, {1.0});
  REQUIRE(s[0] == -2.0);
  update_secant_slopes(s, {1.0}, {1.5}, {1.1}, {1.2});
  REQUIRE(s[0] == Approx(-3.0));
}
