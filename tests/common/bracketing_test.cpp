// The bracketing root finders (common/bracketing.h): roots known in closed form, the stop rules each caller
// relies on (halvings only, absolute and relative width; the two Illinois rules), the evaluation counts that
// tell bisection from regula falsi and Illinois from plain regula falsi.
#include <catch2/catch.hpp>

#include <cmath>

#include "common/bracketing.h"

using namespace vasotone::bracketing;

TEST_CASE("bisect: the width rules and the halvings-only rule", "[bracketing]") {
  const double root = std::sqrt(2.0);
  int evaluations = 0;
  auto below = [&](double x) {
    ++evaluations;
    return x * x < 2.0;
  };
  SECTION("relative width: hi - lo <= tol (1 + |hi|)") {
    const Bracket b = bisect(1.0, 2.0, below, {100, BisectionStop::Width::Relative, 1e-13});
    REQUIRE(b.lo <= root);
    REQUIRE(b.hi >= root);
    REQUIRE(b.hi - b.lo <= 1e-13 * (1 + b.hi));
    REQUIRE(2.0 * (b.hi - b.lo) > 1e-13 * (1 + b.hi));  // not one halving more than needed
    REQUIRE(std::abs(b.mid() - root) <= 0.5 * (b.hi - b.lo));
    REQUIRE(evaluations == 42);  // 2^-42 < 1e-13 (1 + sqrt 2) < 2^-41
  }
  SECTION("absolute width: hi - lo <= tol") {
    const Bracket b = bisect(1.0, 2.0, below, {100, BisectionStop::Width::Absolute, 1e-6});
    REQUIRE(b.hi - b.lo <= 1e-6);
    REQUIRE(b.hi - b.lo > 0.5e-6);
    REQUIRE(evaluations == 20);  // 2^-20 < 1e-6 < 2^-19
    REQUIRE(std::abs(b.mid() - root) <= 0.5e-6);
  }
  SECTION("halvings only: exactly max_iterations, the bracket 2^-n of the start") {
    const Bracket b = bisect(1.0, 2.0, below, {16});
    REQUIRE(evaluations == 16);
    REQUIRE(b.hi - b.lo == std::ldexp(1.0, -16));
    REQUIRE(b.lo <= root);
    REQUIRE(b.hi >= root);
  }
  SECTION("the iteration limit stops before the width") {
    const Bracket b = bisect(1.0, 2.0, below, {10, BisectionStop::Width::Absolute, 1e-12});
    REQUIRE(evaluations == 10);
    REQUIRE(b.hi - b.lo == std::ldexp(1.0, -10));
  }
}

namespace {
// Plain regula falsi (no halving) with the same stop as the ScaledWidthThenResidual rule, to count against.
template <class F>
int plain_regula_falsi_evaluations(F f, double a, double b, int max_iterations) {
  double fa = f(a), fb = f(b);
  for (int it = 0; it < max_iterations; ++it) {
    const double c = (a * fb - b * fa) / (fb - fa), fc = f(c);
    if (fc == 0 || std::abs(b - a) < 1e-12 * (1 + std::abs(c)) || std::abs(fc) < 1e-13) return it + 1;
    if (fc * fb > 0) {
      b = c;
      fb = fc;
    } else {
      a = c;
      fa = fc;
    }
  }
  return max_iterations;
}
}  // namespace

TEST_CASE("illinois: ScaledWidthThenResidual on either orientation of the sign change", "[bracketing]") {
  const double root = std::cbrt(2.0);
  int evaluations = 0;
  const IllinoisStop stop{IllinoisRule::ScaledWidthThenResidual, 100, 1e-12, 1e-13};
  auto up = [&](double x) {
    ++evaluations;
    return x * x * x - 2.0;
  };
  const double x_up = illinois(up, 0.0, 2.0, up(0.0), up(2.0), stop);
  REQUIRE(std::abs(up(x_up)) < 1e-12);
  REQUIRE(std::abs(x_up - root) < 1e-12);
  REQUIRE(evaluations < 20);  // superlinear: bisection to 1e-12 of [0, 2] takes 41
  auto down = [](double x) { return 2.0 - x * x * x; };
  const double x_down = illinois(down, 0.0, 2.0, down(0.0), down(2.0), stop);
  REQUIRE(std::abs(x_down - root) < 1e-12);
}

TEST_CASE("illinois: the halving of the retained end (Illinois) against plain regula falsi", "[bracketing]") {
  // x^10 - 1/2 on [0, 2]: plain regula falsi keeps the end 2 (f = 1023.5) and creeps from the left.
  auto f = [](double x) { return std::pow(x, 10) - 0.5; };
  int evaluations = 0;
  auto counted = [&](double x) {
    ++evaluations;
    return f(x);
  };
  const IllinoisStop stop{IllinoisRule::ScaledWidthThenResidual, 100, 1e-12, 1e-13};
  const double x = illinois(counted, 0.0, 2.0, f(0.0), f(2.0), stop);
  REQUIRE(std::abs(x - std::pow(0.5, 0.1)) < 1e-12);
  REQUIRE(evaluations < 30);
  REQUIRE(plain_regula_falsi_evaluations(f, 0.0, 2.0, 100) == 100);  // not converged in 100
}

TEST_CASE("illinois: WidthOrResidual stops at the residual or at the bracket width", "[bracketing]") {
  const double root = std::cbrt(2.0);
  auto f = [](double x) { return x * x * x - 2.0; };
  SECTION("the residual: the first secant point with |f| <= residual is returned") {
    int evaluations = 0;
    auto counted = [&](double x) {
      ++evaluations;
      return f(x);
    };
    const double x = illinois(counted, 0.0, 2.0, f(0.0), f(2.0), {IllinoisRule::WidthOrResidual, 100, 1e-12, 1e-6});
    REQUIRE(std::abs(f(x)) <= 1e-6);
    REQUIRE(std::abs(x - root) < 1e-6);
    REQUIRE(evaluations < 15);
  }
  SECTION("the width: residual 0, the bracket closes to the width") {
    const double x = illinois(f, 0.0, 2.0, f(0.0), f(2.0), {IllinoisRule::WidthOrResidual, 100, 1e-10, 0.0});
    REQUIRE(std::abs(x - root) <= 1e-10);
  }
  SECTION("the secant point is kept inside the bracket") {
    // Two adjacent doubles around the root of x - a - eps/4: the rounded secant point may land on an end; the
    // answer stays within [a, b].
    const double a = 1.0, b = std::nextafter(1.0, 2.0);
    auto g = [&](double x) { return (x - a) - 0.25 * (b - a); };
    const double x = illinois(g, a, b, g(a), g(b), {IllinoisRule::WidthOrResidual, 100, 0.0, 0.0});
    REQUIRE(x >= a);
    REQUIRE(x <= b);
  }
  SECTION("no iteration: the midpoint") {
    REQUIRE(illinois(f, 0.0, 2.0, f(0.0), f(2.0), {IllinoisRule::WidthOrResidual, 0, 0.0, 0.0}) == 1.0);
    REQUIRE(illinois(f, 0.0, 4.0, f(0.0), f(4.0), {IllinoisRule::WidthOrResidual, 100, 10.0, 0.0}) == 2.0);
  }
}
