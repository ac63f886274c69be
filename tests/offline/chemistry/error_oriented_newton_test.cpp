// The chemistry's error-oriented Newton and its policies (offline/chemistry/error_oriented_newton.h): Deuflhard's
// natural monotonicity test, the admissibility floor, the contraction chord, the a-posteriori increment test and
// the failure convention, on scalar problems whose answers are known (arctan's divergent plain-Newton start).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "offline/chemistry/error_oriented_newton.h"

using namespace vasotone::nonlinear;

namespace {
Vector eon_vec(double a) { return Vector::Constant(1, a); }
}  // namespace

TEST_CASE("Newton: Deuflhard's natural monotonicity test damps arctan from x0 = 3", "[newton]") {
  // Plain Newton on arctan diverges from |x0| > 1.3917; the error-oriented test accepts alpha only when the
  // simplified correction is at most (1 - alpha/4) of the Newton correction.
  struct Atan {
    double J = 1;
    std::vector<double> alphas;
    bool residual(const Vector& x, Vector& F) {
      F = eon_vec(std::atan(x[0]));
      return true;
    }
    bool update_jacobian(const Vector& x) {
      J = 1.0 / (1.0 + x[0] * x[0]);
      return true;
    }
    void solve(const Vector& F, Vector& dx) { dx = eon_vec(-F[0] / J); }
    double norm(const Vector& v) const { return v.lpNorm<Eigen::Infinity>(); }
  } P;
  Vector x = eon_vec(3.0);
  NewtonSolver<FullStep, EveryIteration, ResidualTest> plain({40}, {}, {}, {1e-12});
  REQUIRE_FALSE(plain.solve(P, x).converged());

  x = eon_vec(3.0);
  NewtonSolver<DeuflhardMonotonicity, EveryIteration, ResidualTest> deuflhard({40}, {}, {}, {1e-12});
  const Result r = deuflhard.solve(P, x);
  REQUIRE(r.converged());
  REQUIRE(std::fabs(x[0]) < 1e-12);
  // The first step is damped (the full step from 3 overshoots to -9.5, where |dx_bar| > |dx|).
  x = eon_vec(3.0);
  NewtonSolver<DeuflhardMonotonicity, EveryIteration, ResidualTest> one({1}, {}, {}, {1e-12});
  const Result r1 = one.solve(P, x);
  REQUIRE(r1.step_length < 1.0);
  REQUIRE(one.line_search().theta <= 1.0 - 0.25 * r1.step_length);
  REQUIRE(std::fabs(x[0]) < 3.0);
}

TEST_CASE("Newton: the admissibility floor bounds the first step length", "[newton]") {
  const AdmissibilityFloor floor{-1.0, 0.9};
  Vector x(3), dx(3);
  x << 0.0, 1.0, -2.0;
  dx << -2.0, 0.5, -5.0;  // component 0 would cross -1 at alpha 1/2; component 2 is already below the floor
  REQUIRE(floor.max_step(x, dx) == Approx(0.45).epsilon(1e-15));
  dx << -0.5, 0.5, -5.0;
  REQUIRE(floor.max_step(x, dx) == 1.0);
}

namespace {
// arctan with a factorisation the test can plant (a stale J from elsewhere), recording where J is evaluated.
struct AtanChord {
  double J = 1;
  bool held = false;
  std::vector<double> jacobian_at;
  bool residual(const Vector& x, Vector& F) {
    F = eon_vec(std::atan(x[0]));
    return true;
  }
  bool update_jacobian(const Vector& x) {
    J = 1.0 / (1.0 + x[0] * x[0]);
    jacobian_at.push_back(x[0]);
    return true;
  }
  bool holds_factorization() const { return held; }
  void solve(const Vector& F, Vector& dx) { dx = eon_vec(-F[0] / J); }
  double norm(const Vector& v) const { return v.lpNorm<Eigen::Infinity>(); }
};
}  // namespace

TEST_CASE("Error-oriented Newton: damped from arctan's divergent start, stops on the a-posteriori estimate",
          "[newton]") {
  AtanChord P;
  Vector x = eon_vec(3.0);
  ErrorOrientedNewton<> newton({30}, DeuflhardMonotonicity(1.0 / 1024), {true, 0.25}, {1e-300, 1e-10});
  const Result r = newton.solve(P, x);
  REQUIRE(r.converged());
  REQUIRE(std::fabs(x[0]) < 1e-9);  // the estimated error after the last step is <= 1e-10 (chord: linear)
  REQUIRE(r.increment < 1e-7);      // ended by the a-posteriori test: the estimate theta/(1-theta) r.increment <= 1e-10
  REQUIRE(P.jacobian_at.front() == 3.0);
  // Without the damping the full step from 3 goes to -9.5 and diverges; with it no iterate leaves [-3, 3].
  for (double xj : P.jacobian_at) REQUIRE(std::fabs(xj) <= 3.0);
}

TEST_CASE("Error-oriented Newton: a stale factorisation that fails the test is refreshed at the iterate", "[newton]") {
  AtanChord P;
  P.J = 0.05;  // held from x ~ 4.4: the chord step from 0.5 overshoots to -8.8, where theta > 1
  P.held = true;
  Vector x = eon_vec(0.5);
  ErrorOrientedNewton<> newton({30}, DeuflhardMonotonicity(1.0 / 1024), {true, 0.25}, {1e-300, 1e-10});
  const Result r = newton.solve(P, x);
  REQUIRE(r.converged());
  REQUIRE(std::fabs(x[0]) < 1e-9);
  REQUIRE(P.jacobian_at.size() >= 1);
  REQUIRE(P.jacobian_at.front() == 0.5);  // refreshed where the stale search failed, before any step was taken

  // Chord: a held factorisation that contracts (J(0) for a start at 0.1: theta ~ x^2) is kept, not refreshed.
  AtanChord Q;
  Q.held = true;
  x = eon_vec(0.1);
  const Result rq = newton.solve(Q, x);
  REQUIRE(rq.converged());
  REQUIRE(Q.jacobian_at.empty());
  REQUIRE(rq.iterations >= 3);  // linear, not quadratic, convergence with the chord
  // Exact Newton (reuse disabled) from the same start: a factorisation at every iterate.
  AtanChord E;
  E.held = true;
  x = eon_vec(0.1);
  ErrorOrientedNewton<> exact({30}, DeuflhardMonotonicity(1.0 / 1024), {false, 0.25}, {1e-300, 1e-10});
  const Result re = exact.solve(E, x);
  REQUIRE(re.converged());
  REQUIRE(static_cast<int>(E.jacobian_at.size()) == re.iterations);
}

TEST_CASE("Error-oriented Newton: the a-posteriori increment test and the failure convention", "[newton]") {
  const AposterioriIncrement t{1e-14, 1e-10};
  REQUIRE(t.increment_met(1e-9, 0.01));       // estimate 0.01/0.99 1e-9 ~ 1e-11
  REQUIRE_FALSE(t.increment_met(1e-9, 0.6));  // theta >= 0.5: the estimate is |dx| itself
  REQUIRE_FALSE(t.increment_met(1e-9, 1.0));
  REQUIRE(t.increment_met(1e-10, 1.0));
  REQUIRE(t.residual_met(1e-14));
  REQUIRE_FALSE(t.residual_met(2e-14));

  AtanChord P;
  Vector x = eon_vec(3.0);
  ErrorOrientedNewton<> two({2}, DeuflhardMonotonicity(1.0 / 1024), {true, 0.25}, {1e-300, 1e-300});
  const Result r = two.solve(P, x);
  REQUIRE(r.status == Status::MaxIterations);
  REQUIRE(r.iterations == 2);
  // A search that cannot shorten the step enough (min_step 1: only the full step, which fails from 3) fails.
  x = eon_vec(3.0);
  ErrorOrientedNewton<> strict({30}, DeuflhardMonotonicity(1.0), {true, 0.25}, {1e-300, 1e-10});
  REQUIRE(strict.solve(P, x).status == Status::LineSearchFailed);
  REQUIRE(x[0] == 3.0);
}
