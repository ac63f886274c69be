// Aitken-Steffensen on analytic transfer functions with known fixed points (Eq. 32-33).
#include <catch2/catch.hpp>

#include <cmath>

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
