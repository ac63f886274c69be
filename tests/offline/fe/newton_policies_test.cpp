// The FE cross-section's Newton policies (offline/fe/newton_policies.h): the weighted two-block merit, the
// plateau rule of the residual test, the chord steps and their refresh rule, on small problems with known answers.
// (The layer itself: tests/common/newton_test.cpp.)
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "support/scalar_newton_problem.h"
#include "offline/fe/newton_policies.h"

using namespace vasotone::nonlinear;

namespace {

using vasotone_test::scalar;
using vasotone_test::vec;
}  // namespace

namespace {
// Two blocks, F = (x0, x1 + c x0^2), root (0, 0), measured by TwoBlockNorm{|F0|, |F1|, weight}. From (1, -c) the
// full Newton step lands on (0, c): it lowers the merit sqrt(F0^2 + w^2 F1^2) from 1 to w c, so it is accepted
// when w c < 1, but raises the strict norm from 1 to c. Counts residual evaluations and records the monitored
// residuals.
struct TwoBlock {
  double c = 4.0, weight = 1.0;
  int evaluations = 0;
  std::vector<double> history;
  Eigen::Matrix2d J;
  bool residual(const Vector& x, Vector& F) {
    ++evaluations;
    F.resize(2);
    F << x[0], x[1] + c * x[0] * x[0];
    return true;
  }
  bool update_jacobian(const Vector& x) {
    J << 1.0, 0.0, 2.0 * c * x[0], 1.0;
    return true;
  }
  void solve(const Vector& F, Vector& dx) { dx = J.partialPivLu().solve(-F); }
  double norm(const Vector& v) const { return v.lpNorm<Eigen::Infinity>(); }
  TwoBlockNorm residual_blocks(const Vector& F) const { return {std::fabs(F[0]), std::fabs(F[1]), weight}; }
  void monitor(double r) { history.push_back(r); }
};
Vector start_point(double c) {
  Vector x(2);
  x << 1.0, -c;
  return x;
}
using WeightedNewton = NewtonSolver<WeightedMerit, EveryIteration, PlateauResidualTest>;
}  // namespace

TEST_CASE("WeightedMerit: the merit weight of the second block decides the step", "[newton]") {
  TwoBlock P;
  Vector x = start_point(P.c);
  WeightedNewton one({1}, {}, {}, {1e-30});
  P.weight = 0.1;  // merit 0.4 < 1 at the full step
  REQUIRE(one.solve(P, x).step_length == 1.0);
  REQUIRE(x[0] == 0.0);
  REQUIRE(x[1] == Approx(4.0).epsilon(1e-15));
  // Weight 1: the full step (merit 4) and alpha = 1/2 (merit sqrt(1.25)) raise it; alpha = 1/4 lowers it.
  P.weight = 1.0;
  x = start_point(P.c);
  const Result r = one.solve(P, x);
  REQUIRE(r.step_length == 0.25);
  REQUIRE(r.merit == Approx(std::sqrt(0.75 * 0.75 + 0.25 * 0.25)).epsilon(1e-14));
  REQUIRE(one.line_search().accepted);
}

TEST_CASE("WeightedMerit: the accepted trial's residual is not evaluated again, monitor sees every iterate",
          "[newton]") {
  TwoBlock P;
  P.weight = 0.1;
  Vector x = start_point(P.c);
  WeightedNewton newton({30}, {}, {}, {1e-12});
  const Result r = newton.solve(P, x);
  REQUIRE(r.converged());
  REQUIRE(x.lpNorm<Eigen::Infinity>() < 1e-12);
  // Every search accepts its first trial here (the merit falls at every full step): one evaluation at the
  // start and one per step. A solver that re-evaluated F at the accepted iterate would count 2 per step.
  REQUIRE(newton.line_search().accepted);
  REQUIRE(P.evaluations == r.iterations + 1);
  REQUIRE(static_cast<int>(P.history.size()) == r.iterations + 1);
  REQUIRE(P.history.front() == 1.0);  // the strict norm of F(1, -4) = (1, 0)
  REQUIRE(P.history.back() == r.residual);
}

TEST_CASE("WeightedMerit: a trial that cannot be evaluated (inverted) is skipped, not accepted", "[newton]") {
  // f = sqrt(x) - 2 (root 4) from x = 100: the full step goes to x = -60 where f cannot be evaluated (as an
  // inverted element, det F <= 0, in the FE); alpha = 1/2 lands on 20 and lowers |f| from 8 to 2.47.
  auto P = scalar([](double x) { return x >= 0 ? std::sqrt(x) - 2.0 : std::nan(""); },
                  [](double x) { return 0.5 / std::sqrt(x); });
  Vector x = vec(100.0);
  NewtonSolver<FullStep, EveryIteration, ResidualTest> plain({30}, {}, {}, {1e-12});
  REQUIRE(plain.solve(P, x).status == Status::NotAdmissible);
  x = vec(100.0);
  WeightedNewton one({1}, {}, {}, {1e-12});
  REQUIRE(one.solve(P, x).step_length == 0.5);
  REQUIRE(x[0] == 20.0);
  x = vec(100.0);
  WeightedNewton newton({30}, {}, {}, {1e-12});
  REQUIRE(newton.solve(P, x).converged());
  REQUIRE(x[0] == Approx(4.0).epsilon(1e-12));
  SECTION("no admissible trial within max_halvings: LineSearchFailed") {
    x = vec(100.0);
    WeightedNewton none({30}, WeightedMerit(0), {}, {1e-12});  // the full step only
    REQUIRE(none.solve(P, x).status == Status::LineSearchFailed);
    REQUIRE_FALSE(none.line_search().accepted);
    REQUIRE(x[0] == 100.0);
  }
}

TEST_CASE("WeightedMerit: strict decrease (plain Newton's cycle on sign(x) sqrt|x| is refused)", "[newton]") {
  // The full step x -> -x leaves |f| unchanged: not a strict decrease, so alpha = 1/2 (the root) is taken.
  auto P = scalar([](double x) { return std::copysign(std::sqrt(std::fabs(x)), x); },
                  [](double x) { return 0.5 / std::sqrt(std::fabs(x)); });
  Vector x = vec(0.7);
  WeightedNewton newton({51}, {}, {}, {1e-12});
  const Result r = newton.solve(P, x);
  REQUIRE(r.converged());
  REQUIRE(r.iterations == 2);  // 0.7 - 0.7 leaves 1.1e-16 (|f| 1e-8), the second halved step lands at 2e-32
  REQUIRE(r.step_length == 0.5);
  REQUIRE(std::fabs(x[0]) < 1e-30);
  // F = x with a slope of 1/2: the step -2x lands exactly on -x, |F| exactly unchanged. Equal is not lower.
  auto Q = scalar([](double x) { return x; }, [](double) { return 0.5; });
  x = vec(0.3);
  const Result q = newton.solve(Q, x);
  REQUIRE(q.converged());
  REQUIRE(q.iterations == 1);
  REQUIRE(q.step_length == 0.5);
  REQUIRE(x[0] == 0.0);
}

TEST_CASE("PlateauResidualTest on two blocks: each block within the tolerance, plateau on the strict norm",
          "[newton]") {
  PlateauResidualTest test{1e-8, {1e3, 0.0}};
  // Both blocks 0.9e-8: met, although the strict norm (1.27e-8) is above the tolerance.
  REQUIRE(test.residual_met(TwoBlockNorm{0.9e-8, 0.9e-8, 1.0}));
  REQUIRE_FALSE(test.residual_met(std::sqrt(2.0) * 0.9e-8));
  // One block above it: not met, however small the other (and the weight).
  REQUIRE_FALSE(test.residual_met(TwoBlockNorm{1.1e-8, 0.0, 1e-4}));
  // A stalled search within 1e3 tol of the strict norm is converged (the caller passes strict()).
  REQUIRE(test.stalled_met(TwoBlockNorm{5e-6, 5e-6, 1.0}.strict()));
  REQUIRE_FALSE(test.stalled_met(TwoBlockNorm{1e-5, 1e-5, 1.0}.strict()));
}

namespace {
// F = x - 1 with a step that halves the residual while it is above 1e-6 and is 1e-13 below it: a residual
// stuck above the tolerance with increments at round-off (the FE plateau on fine meshes).
struct RoundOff {
  bool residual(const Vector& x, Vector& F) {
    F = vec(x[0] - 1.0);
    return true;
  }
  bool update_jacobian(const Vector&) { return true; }
  void solve(const Vector& F, Vector& dx) { dx = vec(std::fabs(F[0]) > 1e-6 ? -0.5 * F[0] : -1e-13); }
  double norm(const Vector& v) const { return v.lpNorm<Eigen::Infinity>(); }
};
// A wrong-sign Jacobian: every step raises |F|, no line search finds a decrease.
struct Uphill {
  bool residual(const Vector& x, Vector& F) {
    F = vec(x[0]);
    return true;
  }
  bool update_jacobian(const Vector&) { return true; }
  void solve(const Vector& F, Vector& dx) { dx = vec(F[0]); }
  double norm(const Vector& v) const { return v.lpNorm<Eigen::Infinity>(); }
};
}  // namespace

TEST_CASE("Plateau rule: a stalled search and a round-off increment, each within 1e3 of the tolerance", "[newton]") {
  SECTION("stalled search") {
    Uphill P;
    Vector x = vec(1e-6);  // |F| = 1e-6 <= 1e3 * 1e-8
    WeightedNewton newton({30}, {}, {}, {1e-8, {1e3, 0.0}});
    const Result r = newton.solve(P, x);
    REQUIRE(r.status == Status::Converged);
    REQUIRE(r.iterations == 0);
    REQUIRE_FALSE(newton.line_search().accepted);
    x = vec(1e-4);  // 1e4 tol: beyond the plateau
    REQUIRE(newton.solve(P, x).status == Status::LineSearchFailed);
    x = vec(1e-6);
    WeightedNewton no_plateau({30}, {}, {}, {1e-8, {0.0, 0.0}});
    REQUIRE(no_plateau.solve(P, x).status == Status::LineSearchFailed);
  }
  SECTION("round-off increment") {
    RoundOff P;
    Vector x = vec(2.0);
    WeightedNewton newton({60}, {}, {}, {1e-8, {1e3, 1e-12}});
    const Result r = newton.solve(P, x);
    REQUIRE(r.status == Status::Converged);
    REQUIRE(r.iterations == 21);  // 20 halvings to 9.5e-7, then one step of 1e-13 <= the floor
    REQUIRE(r.residual > 1e-8);
    REQUIRE(r.residual <= 1e-5);
    x = vec(2.0);
    WeightedNewton no_floor({60}, {}, {}, {1e-8, {1e3, 0.0}});
    REQUIRE(no_floor.solve(P, x).status == Status::MaxIterations);
  }
}

TEST_CASE("MeritRatioStep: chord steps while the merit falls by the ratio, ChordRefreshRule", "[newton]") {
  // F = x - 1 with a stored slope c (the true one is 1): the chord step contracts the residual by |1 - 1/c|.
  struct StoredSlope {
    double c;
    bool residual(const Vector& x, Vector& F) {
      F = vec(x[0] - 1.0);
      return true;
    }
    bool update_jacobian(const Vector&) { return false; }  // never called (CallerFactored)
    void solve(const Vector& F, Vector& dx) { dx = vec(-F[0] / c); }
    double norm(const Vector& v) const { return v.lpNorm<Eigen::Infinity>(); }
  };
  using ChordNewton = NewtonSolver<MeritRatioStep, CallerFactored, ResidualTest>;
  StoredSlope fast{1.25};  // ratio 0.2
  Vector x = vec(2.0);
  ChordNewton chord({8}, MeritRatioStep(0.5), {}, {1e-4});
  const Result r = chord.solve(fast, x);
  REQUIRE(r.converged());
  REQUIRE(r.iterations == 6);  // 0.2^6 = 6.4e-5
  REQUIRE(chord.line_search().trials == 6);
  REQUIRE(chord.line_search().worst == Approx(0.2).epsilon(1e-12));
  REQUIRE(r.jacobian_updates == 0);
  StoredSlope slow{3.0};  // ratio 2/3 >= 0.5: the first trial ends the iteration, x stays
  x = vec(2.0);
  const Result s = chord.solve(slow, x);
  REQUIRE(s.status == Status::LineSearchFailed);
  REQUIRE(x[0] == 2.0);
  REQUIRE(chord.line_search().trials == 1);
  REQUIRE(chord.line_search().worst == 0.0);
  ChordNewton too_few({3}, MeritRatioStep(0.5), {}, {1e-4});
  x = vec(2.0);
  REQUIRE(too_few.solve(fast, x).status == Status::MaxIterations);

  const ChordRefreshRule rule{4, 0.2};
  REQUIRE_FALSE(rule.refresh(4, 0.2));
  REQUIRE(rule.refresh(5, 0.1));
  REQUIRE(rule.refresh(2, 0.21));
}

TEST_CASE("PlateauResidualTest: a stalled Armijo search near the tolerance is converged, far from it not", "[newton]") {
  // F = x^2 + 1 has no root: Armijo cannot lower |F| below 1 and stalls there.
  auto P = scalar([](double x) { return x * x + 1.0; }, [](double x) { return 2 * x; });
  Vector x = vec(0.5);
  NewtonSolver<ArmijoBacktracking, EveryIteration, PlateauResidualTest> newton({100}, {}, {}, {1e-8, {1e3, 0.0}});
  REQUIRE(newton.solve(P, x).status == Status::LineSearchFailed);
  x = vec(0.5);
  newton.test().tolerance = 1.01e-3;  // a residual of ~1 is within 1e3 of it: the plateau rule accepts
  REQUIRE(newton.solve(P, x).status == Status::Converged);
}
