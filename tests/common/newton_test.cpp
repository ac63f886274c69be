// The nonlinear-solver layer (common/newton.h): convergence orders on manufactured problems, the line searches,
// the failure convention, the continuation driver. (The chemistry's error-oriented Newton and its policies:
// tests/offline/chemistry/error_oriented_newton_test.cpp; the FE's: tests/offline/fe/newton_policies_test.cpp.)
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "support/scalar_newton_problem.h"
#include "common/newton.h"

using namespace vasotone::nonlinear;

namespace {
// F(x) = (x0^2 - 2, x0 x1 - 3 sqrt 2): root (sqrt 2, 3). Records every iterate the solver evaluates F at.
struct Manufactured {
  std::vector<Vector> iterates;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  int factorizations = 0;
  bool residual(const Vector& x, Vector& F) {
    iterates.push_back(x);
    F.resize(2);
    F << x[0] * x[0] - 2.0, x[0] * x[1] - 3.0 * std::sqrt(2.0);
    return true;
  }
  bool update_jacobian(const Vector& x) {
    Eigen::Matrix2d J;
    J << 2 * x[0], 0, x[1], x[0];
    lu.compute(J);
    ++factorizations;
    return true;
  }
  void solve(const Vector& F, Vector& dx) { dx = lu.solve(-F); }
  double norm(const Vector& v) const { return v.lpNorm<Eigen::Infinity>(); }
  std::vector<double> errors() const {
    Vector root(2);
    root << std::sqrt(2.0), 3.0;
    std::vector<double> e;
    for (const Vector& x : iterates) e.push_back((x - root).lpNorm<Eigen::Infinity>());
    return e;
  }
};

using vasotone_test::scalar;
using vasotone_test::vec;
}  // namespace

TEST_CASE("Newton: quadratic convergence on a manufactured problem (observed order)", "[newton]") {
  Manufactured P;
  Vector x(2);
  x << 2.0, 1.0;
  NewtonSolver<FullStep, EveryIteration, RelativeIncrement> newton({30}, {}, {}, {1e-14});
  const Result r = newton.solve(P, x);
  REQUIRE(r.converged());
  REQUIRE(x[0] == Approx(std::sqrt(2.0)).epsilon(1e-14));
  REQUIRE(x[1] == Approx(3.0).epsilon(1e-14));
  const std::vector<double> e = P.errors();
  // Observed order p_k = log(e_{k+1}/e_k) / log(e_k/e_{k-1}) on the iterates before round-off: 2.38, 2.28, 2.13
  // (pre-asymptotic above 2), the last within 0.2 of 2. A chord or a wrong Jacobian gives 1.
  std::vector<double> order;
  for (std::size_t k = 1; k + 1 < e.size(); ++k)
    if (e[k + 1] > 1e-13) order.push_back(std::log(e[k + 1] / e[k]) / std::log(e[k] / e[k - 1]));
  REQUIRE(order.size() >= 3);
  for (double p : order) REQUIRE(p == Approx(2.2).margin(0.3));
  REQUIRE(order.back() == Approx(2.0).margin(0.2));
  REQUIRE(P.factorizations == r.jacobian_updates);
  REQUIRE(r.jacobian_updates == r.iterations);
}

TEST_CASE("Newton: chord reuse (one factorisation) converges linearly", "[newton]") {
  Manufactured P;
  Vector x(2);
  x << 1.6, 2.5;
  // max_contraction 1: never refreshed after the first factorisation while the increments fall.
  NewtonSolver<FullStep, Chord, RelativeIncrement> chord({200}, {}, {1.0}, {1e-13});
  const Result r = chord.solve(P, x);
  REQUIRE(r.converged());
  REQUIRE(P.factorizations == 1);
  REQUIRE(x[0] == Approx(std::sqrt(2.0)).epsilon(1e-12));
  const std::vector<double> e = P.errors();
  // Linear: e_{k+1}/e_k settles at a constant rate in (0, 1), and the observed order is 1.
  int checked = 0;
  for (std::size_t k = 3; k + 1 < e.size(); ++k) {
    if (e[k + 1] < 1e-11) break;
    const double rate = e[k + 1] / e[k];
    REQUIRE(rate > 0.01);
    REQUIRE(rate < 0.9);
    const double p = std::log(e[k + 1] / e[k]) / std::log(e[k] / e[k - 1]);
    REQUIRE(p == Approx(1.0).margin(0.1));
    ++checked;
  }
  REQUIRE(checked >= 3);
  // A second solve keeps the factorisation (Chord::valid) ...
  x << 1.5, 2.8;
  REQUIRE(chord.solve(P, x).converged());
  REQUIRE(P.factorizations == 1);
  // ... until it is invalidated.
  chord.reuse().invalidate();
  x << 1.5, 2.8;
  REQUIRE(chord.solve(P, x).converged());
  REQUIRE(P.factorizations == 2);
}

TEST_CASE("Newton: periodic refresh factorises at iterations 0, 3, 7, ...", "[newton]") {
  Manufactured P;
  Vector x(2);
  x << 3.0, -1.0;
  NewtonSolver<FullStep, PeriodicRefresh, RelativeIncrement> newton({30}, {}, {4}, {1e-14});
  const Result r = newton.solve(P, x);
  REQUIRE(r.converged());
  int expected = 0;
  for (int it = 0; it < r.iterations; ++it) expected += (it == 0 || it % 4 == 3) ? 1 : 0;
  REQUIRE(P.factorizations == expected);
  REQUIRE(expected < r.iterations);
}

TEST_CASE("Newton: plain Newton cycles on sign(x) sqrt|x|, the Armijo search converges", "[newton]") {
  // Newton's step on f = sign(x) sqrt|x| is -2x: x -> -x -> x ... for any x0. Armijo on |f| refuses the full
  // step (|f| unchanged), accepts alpha = 1/2 and lands on the root.
  auto P = scalar([](double x) { return std::copysign(std::sqrt(std::fabs(x)), x); },
                  [](double x) { return 0.5 / std::sqrt(std::fabs(x)); });
  Vector x = vec(0.7);
  NewtonSolver<FullStep, EveryIteration, ResidualTest> plain({51}, {}, {}, {1e-12});
  const Result r0 = plain.solve(P, x);
  REQUIRE(r0.status == Status::MaxIterations);
  REQUIRE(r0.iterations == 51);
  REQUIRE(x[0] == Approx(-0.7).epsilon(1e-12));  // an odd number of steps: at -x0
  REQUIRE(r0.residual == Approx(std::sqrt(0.7)).epsilon(1e-12));

  x = vec(0.7);
  NewtonSolver<ArmijoBacktracking, EveryIteration, ResidualTest> damped({51}, {}, {}, {1e-12});
  const Result r1 = damped.solve(P, x);
  REQUIRE(r1.converged());
  REQUIRE(std::fabs(x[0]) < 1e-20);
  REQUIRE(r1.iterations <= 3);
}

TEST_CASE("Newton: FiniteBacktracking halves steps that leave the domain", "[newton]") {
  // f = log(x) - 1 from x = 10: the full Newton step goes to x = 10 (1 - log 10 + 1) < 0, where f is not finite.
  auto P = scalar([](double x) { return x > 0 ? std::log(x) - 1.0 : std::nan(""); }, [](double x) { return 1 / x; });
  Vector x = vec(10.0);
  NewtonSolver<FullStep, EveryIteration, StepIncrement> plain({30}, {}, {}, {1e-12});
  REQUIRE(plain.solve(P, x).status == Status::NotAdmissible);
  x = vec(10.0);
  NewtonSolver<FiniteBacktracking, EveryIteration, StepIncrement> halving({30}, {}, {}, {1e-12});
  const Result r = halving.solve(P, x);
  REQUIRE(r.converged());
  REQUIRE(x[0] == Approx(std::exp(1.0)).epsilon(1e-12));
}

TEST_CASE("Newton: failure convention (max iterations, non-admissible, singular, stalled search)", "[newton]") {
  SECTION("max iterations") {
    Manufactured P;
    Vector x(2);
    x << 2.0, 1.0;
    NewtonSolver<FullStep, EveryIteration, RelativeIncrement> newton({3}, {}, {}, {1e-14});
    const Result r = newton.solve(P, x);
    REQUIRE(r.status == Status::MaxIterations);
    REQUIRE(r.iterations == 3);
    REQUIRE(std::isfinite(r.residual));
    REQUIRE(r.residual > 0);
    REQUIRE(r.message().find("no convergence after 3 iterations") != std::string::npos);
  }
  SECTION("not admissible at the start") {
    auto P = scalar([](double x) { return std::sqrt(x) - 1.0; }, [](double x) { return 0.5 / std::sqrt(x); });
    Vector x = vec(-1.0);
    NewtonSolver<> newton;
    const Result r = newton.solve(P, x);
    REQUIRE(r.status == Status::NotAdmissible);
    REQUIRE(r.iterations == 0);
    REQUIRE(x[0] == -1.0);
  }
  SECTION("singular Jacobian") {
    auto P = scalar([](double x) { return x * x + 1.0; }, [](double x) { return 2 * x; });
    Vector x = vec(0.0);
    NewtonSolver<> newton;
    REQUIRE(newton.solve(P, x).status == Status::Singular);
  }
  SECTION("line search stalls; a test's stalled_met can accept the stall") {
    // F = x^2 + 1 has no root: Armijo cannot lower |F| below 1 and stalls there.
    auto P = scalar([](double x) { return x * x + 1.0; }, [](double x) { return 2 * x; });
    Vector x = vec(0.5);
    NewtonSolver<ArmijoBacktracking, EveryIteration, ResidualTest> newton({100}, {}, {}, {1e-8});
    REQUIRE(newton.solve(P, x).status == Status::LineSearchFailed);
    // A test that accepts a stalled residual below 1.01 (the FE's plateau rule is one:
    // tests/offline/fe/newton_policies_test.cpp) turns the stall into convergence.
    struct AcceptStall : ResidualTest {
      bool stalled_met(double r) const { return r <= 1.01; }
    };
    NewtonSolver<ArmijoBacktracking, EveryIteration, AcceptStall> accepting({100}, {}, {}, {});
    x = vec(0.5);
    const Result r = accepting.solve(P, x);
    REQUIRE(r.status == Status::Converged);
    REQUIRE(r.residual >= 1.0);  // |x^2 + 1| >= 1
    REQUIRE(r.residual <= 1.01);
  }
}

TEST_CASE("Continuation: step cutting and doubling, and the cut limit", "[newton]") {
  // A load step succeeds only when it is at most 0.3 long: 1 -> 0.5 -> 0.25 (cut twice), then doubling is
  // capped by failures again.
  std::vector<double> accepted;
  auto step = [&](double t0, double t1) {
    if (t1 - t0 > 0.3 + 1e-15) return false;
    accepted.push_back(t1);
    return true;
  };
  const ContinuationResult r = continuation(step, {1.0, 1.0, 20});
  REQUIRE(r.converged);
  REQUIRE(r.t == 1.0);
  REQUIRE(accepted.back() == 1.0);
  REQUIRE(r.cuts >= 2);
  for (std::size_t k = 1; k < accepted.size(); ++k) REQUIRE(accepted[k] - accepted[k - 1] <= 0.3 + 1e-15);
  accepted.clear();
  const ContinuationResult f = continuation(step, {1.0, 1.0, 1});
  REQUIRE_FALSE(f.converged);
  REQUIRE(f.cuts == 2);
  REQUIRE(f.t == 0.0);
}

TEST_CASE("Newton: the increment plateau test accepts increments that stop falling at round-off", "[newton]") {
  struct Norm {
    double norm(const Vector& v) const { return v.lpNorm<Eigen::Infinity>(); }
  } p;
  const Vector x = vec(1.0);
  IncrementPlateau test;
  test.start();
  // Falling increments above the tolerance are not converged, however small ...
  REQUIRE_FALSE(test.step_met(p, 1.0, vec(1e-3), x));
  REQUIRE_FALSE(test.step_met(p, 1.0, vec(4e-8), x));
  REQUIRE_FALSE(test.step_met(p, 1.0, vec(1e-8), x));  // fell by 4: still contracting
  // ... one that falls by less than half below 1e-7 is the round-off plateau,
  REQUIRE(test.step_met(p, 1.0, vec(0.8e-8), x));
  // but not before min_iterations steps, and not above 1e-7 of the state.
  test.start();
  REQUIRE_FALSE(test.step_met(p, 1.0, vec(5e-8), x));
  REQUIRE_FALSE(test.step_met(p, 1.0, vec(4e-8), x));
  test.start();
  REQUIRE_FALSE(test.step_met(p, 1.0, vec(1e-3), x));
  REQUIRE_FALSE(test.step_met(p, 1.0, vec(4e-6), x));
  REQUIRE_FALSE(test.step_met(p, 1.0, vec(3e-6), x));
  REQUIRE(test.step_met(p, 1.0, vec(1e-10), x));  // the plain test
}

TEST_CASE("ResidualTest on two blocks: each block within the tolerance", "[newton]") {
  ResidualTest test{1e-8};
  // Both blocks 0.9e-8: met, although the strict norm (1.27e-8) is above the tolerance.
  REQUIRE(test.residual_met(TwoBlockNorm{0.9e-8, 0.9e-8, 1.0}));
  REQUIRE_FALSE(test.residual_met(std::sqrt(2.0) * 0.9e-8));
  // One block above it: not met, however small the other (and the weight).
  REQUIRE_FALSE(test.residual_met(TwoBlockNorm{1.1e-8, 0.0, 1e-4}));
  // No plateau: a stalled search is never converged.
  REQUIRE_FALSE(test.stalled_met(1e-12));
}
