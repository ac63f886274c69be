#pragma once
// One nonlinear-solver layer (issue 16, item 5): a problem interface, one Newton iteration with pluggable line
// search, Jacobian reuse and convergence test, one result/failure convention. Modelled on deal.II's SolverControl,
// SUNDIALS KINSOL and MFEM's NewtonSolver: the iteration is fixed, the policies are small named objects.
//
// Problem interface (a concept: the solver is a template on it, so the time steppers' hot path has no virtual call
// and no heap allocation per iteration):
//   bool residual(const Vector& x, Vector& F)   F(x); false where it cannot be evaluated (outside the laws' domain)
//   bool update_jacobian(const Vector& x)       evaluate and factorise J(x); false if singular
//   void solve(const Vector& F, Vector& dx)     the Newton step dx = -J^{-1} F with the last factorisation
//   double norm(const Vector& v) const          the norm of residuals and increments (convergence tests)
// optional:
//   bool admissible(const Vector& x) const      a trial that is not admissible is refused by the line searches
//   double max_admissible_step(x, dx) const     the first step length a line search tries (AdmissibilityFloor)
//   double merit(const Vector& x)               the line-search merit (ArmijoBacktracking); default: norm(F(x))
//   TwoBlockNorm residual_blocks(const Vector& F) const   the residual measured in two blocks (FE: displacement and
//                                               pressure equations); NewtonSolver's tests and the FE's WeightedMerit
//                                               then use it, and Result::residual is its strict() norm
//   void monitor(double residual)               called with the residual norm of every iterate tested (a history)
//
// The loops of vasotone this layer describes (status: ported = uses this layer; not yet = same policies, own loop):
//  - Network cold start (runtime/global/network.cpp, ported): plain Newton (Jacobian every iteration, FiniteBacktracking:
//    a step whose residual is not finite is halved, up to 30 times), StepIncrement test alpha |dx|_inf < 1e-10
//    max(1, |x|_inf), 25 iterations; if that fails, from the start again with ArmijoBacktracking on the flow
//    balance ||N||_2 (c = 1e-4, halving down to 1/1024, a full step that meets the increment test is taken),
//    100 iterations. Failure: std::nullopt (plain), SolverError naming iteration, residual, pressure (Armijo).
//  - Backward Euler (runtime/global/backward_euler.cpp, ported): FullStep, PeriodicRefresh (I - dt J refactorised at
//    iterations 0, 3, 7, ...), RelativeIncrement |dx|_inf <= 1e-12 (1 + |x|_inf), 30 iterations; SolverError
//    naming t.
//  - SDIRK3 stages (runtime/global/sdirk_stepper.cpp, ported): FullStep, CallerFactored (one LU of I - h gamma J per
//    step, at the step's start state, shared by the three stages), RelativeIncrement 1e-9, 25 iterations;
//    SolverError naming the stage time.
//  - Reduced chemistry (runtime/reduced/reduced_chemistry.cpp, ported): FullStep, Chord (refresh when the increment
//    falls by less than 0.3; a factorisation carried from an earlier substep that fails is retried fresh),
//    IncrementPlateau (1e-10 of max(1e-8, |x|), or after 2 iterations increments <= 1e-7 that stop halving),
//    40 iterations; SolverError naming the substep or N.
//  - Chemistry (offline/chemistry/reaction_diffusion.cpp, ported; ErrorOrientedNewton and its policies, the
//    chemistry's own, are in offline/chemistry/error_oriented_newton.h): DeuflhardMonotonicity
//    (theta = |dx_bar| / |dx| <= 1 - alpha/4 with the simplified correction), AdmissibilityFloor (C >= -undershoot
//    C^b, step fraction 0.9), ContractionChord (kept while full steps give theta <= refactor_contraction, across
//    solves too; a stale one that fails the search is refreshed there), AposterioriIncrement (scaled residual
//    <= 1e-14, or theta/(1-theta)|dx| <= 1e-10 before a step); bool + ChemSolveReport; the steady solve's
//    pseudo-transient continuation stays in solve_steady (a driver of these solves, as wall_chemistry.cpp).
//  - FE cross section (offline/fe/cross_section_solver.cpp, ported; its own policies are in
//    offline/fe/newton_policies.h): x = (u, p_e) stacked, F = (r_u, m_e); the residual measured by TwoBlockNorm
//    (displacement and pressure equations, both as forces); WeightedMerit (strict decrease of
//    sqrt(|r_u|^2 + w^2 |r_p|^2), w = min(1, mu/kappa), max_line_search halvings, an inverted trial skipped),
//    EveryIteration (CHOLMOD LDL^T, UMFPACK fallback), PlateauResidualTest on both blocks with the PlateauRule (a
//    search without decrease, or a round-off increment, within 1e3 of the tolerance, is converged); bool + `why`
//    string. Warm starts: MeritRatioStep (full chord steps while the merit falls by < 0.5), CallerFactored, the
//    two-block ResidualTest (no plateau), 8 iterations, and ChordRefreshRule (refactorize after more than 4
//    iterations or a merit ratio above 0.2). The homotopy in (p, lambda_z, state) runs on continuation() (step
//    doubling/halving, max_step_cuts; offline/sweep/pressure_sweep.cpp drives it).
//  - Not Newton loops: the bracketed scalar equations (bisection and Illinois regula falsi, common/bracketing.h),
//    offline/local/local_steady.cpp (a driver of the chemistry and FE solves).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

#include <Eigen/Core>

#include "common/interrupt.h"

namespace vasotone::nonlinear {

using Vector = Eigen::VectorXd;

// ---- Result: one failure convention for every loop. ----
enum class Status {
  Converged,
  MaxIterations,     // the convergence test was not met within Control::max_iterations
  NotAdmissible,     // the residual could not be evaluated at an iterate (non-finite, outside the domain)
  Singular,          // the Jacobian could not be factorised, or the Newton step is not finite
  LineSearchFailed,  // no step length down to the search's minimum was accepted
};
const char* to_string(Status s);

struct Result {
  Status status = Status::MaxIterations;
  int iterations = 0;                                           // Newton steps taken (accepted updates)
  double residual = std::numeric_limits<double>::quiet_NaN();   // norm(F) at the last iterate evaluated
  double increment = std::numeric_limits<double>::quiet_NaN();  // alpha norm(dx) of the last accepted step
  double step_length = 1.0;                                     // alpha of the last line search
  double merit = std::numeric_limits<double>::quiet_NaN();      // the line search's merit at the last iterate
  int jacobian_updates = 0;
  bool converged() const { return status == Status::Converged; }
  // "<status> after <iterations> iterations (residual r)" for error messages; callers add where (t, step, p).
  std::string message() const;
};

struct Control {
  int max_iterations = 30;
};

namespace detail {
template <class P, class = void>
struct HasAdmissible : std::false_type {};
template <class P>
struct HasAdmissible<P, std::void_t<decltype(std::declval<const P&>().admissible(std::declval<const Vector&>()))>>
    : std::true_type {};
template <class P, class = void>
struct HasMaxStep : std::false_type {};
template <class P>
struct HasMaxStep<P, std::void_t<decltype(std::declval<const P&>().max_admissible_step(
                         std::declval<const Vector&>(), std::declval<const Vector&>()))>> : std::true_type {};
template <class P, class = void>
struct HasMerit : std::false_type {};
template <class P>
struct HasMerit<P, std::void_t<decltype(std::declval<P&>().merit(std::declval<const Vector&>()))>> : std::true_type {};

template <class P>
bool admissible(const P& p, const Vector& x) {
  if constexpr (HasAdmissible<P>::value) return p.admissible(x);
  return true;
}
template <class P>
double max_step(const P& p, const Vector& x, const Vector& dx) {
  if constexpr (HasMaxStep<P>::value) return p.max_admissible_step(x, dx);
  return 1.0;
}
}  // namespace detail

// ---- Two-block residual norm (FE: the displacement equations and the element pressure equations). ----
// Both blocks in one unit (the FE gives the pressure equations as forces ||G_e|| m_e, N/m). merit() weighs the
// second block by `weight` (the FE's mu/kappa: a linearised step of strain eps leaves a volume error O(eps^2),
// which the next step removes; weighed by kappa every large but good step would look like a failure); strict() is
// the unweighted norm (the reported residual, the plateau rule); the residual test asks for both blocks.
struct TwoBlockNorm {
  double first = 0.0, second = 0.0, weight = 1.0;
  double merit() const { return std::sqrt(first * first + weight * weight * second * second); }
  double strict() const { return std::sqrt(first * first + second * second); }
  bool within(double tol) const { return first <= tol && second <= tol; }
};

namespace detail {
template <class P, class = void>
struct HasResidualBlocks : std::false_type {};
template <class P>
struct HasResidualBlocks<P,
                         std::void_t<decltype(std::declval<const P&>().residual_blocks(std::declval<const Vector&>()))>>
    : std::true_type {};
template <class P, class = void>
struct HasMonitor : std::false_type {};
template <class P>
struct HasMonitor<P, std::void_t<decltype(std::declval<P&>().monitor(0.0))>> : std::true_type {};

// The residual as the tests see it: the problem's block norms, or norm(F).
template <class P>
auto residual_measure(const P& p, const Vector& F) {
  if constexpr (HasResidualBlocks<P>::value) {
    return p.residual_blocks(F);
  } else {
    return p.norm(F);
  }
}
inline double scalar_norm(double n) { return n; }
inline double scalar_norm(const TwoBlockNorm& n) { return n.strict(); }
inline double merit_of(double n) { return n; }
inline double merit_of(const TwoBlockNorm& n) { return n.merit(); }
template <class P>
void monitor(P& p, double residual) {
  if constexpr (HasMonitor<P>::value) p.monitor(residual);
}
}  // namespace detail

// ---- Convergence tests: residual_met(norm F) before a step, step_met(...) after it. ----

// |dx| <= tol (1 + |x|) after the update (backward Euler 1e-12, SDIRK3 1e-9: far below the local error).
struct RelativeIncrement {
  double tolerance = 1e-12;
  void start() {}
  bool residual_met(double) const { return false; }
  template <class P>
  bool step_met(const P& p, double alpha, const Vector& dx, const Vector& x) const {
    (void)alpha;  // full steps only (FullStep)
    return p.norm(dx) <= tolerance * (1.0 + p.norm(x));
  }
  bool stalled_met(double) const { return false; }
};

// alpha |dx| < tol max(1, |x|) (the network's cold start, 1e-10; strict).
struct StepIncrement {
  double tolerance = 1e-10;
  void start() {}
  bool residual_met(double) const { return false; }
  template <class P>
  bool step_met(const P& p, double alpha, const Vector& dx, const Vector& x) const {
    return alpha * p.norm(dx) < tolerance * std::max(1.0, p.norm(x));
  }
  bool stalled_met(double) const { return false; }
};

// Reduced chemistry: |dx| <= tol max(floor, |x|), or a round-off plateau: after min_iterations steps, increments
// below plateau max(floor, |x|) that fell by less than stall_ratio (the reduced system mixes rates from 1e-4/s to
// 1e3/s; its condition number can keep the increments above tol).
struct IncrementPlateau {
  double tolerance = 1e-10, plateau = 1e-7, stall_ratio = 0.5, scale_floor = 1e-8;
  int min_iterations = 2;
  int it = 0;
  double last = std::numeric_limits<double>::infinity();
  void start() {
    it = 0;
    last = std::numeric_limits<double>::infinity();
  }
  bool residual_met(double) const { return false; }
  template <class P>
  bool step_met(const P& p, double alpha, const Vector& dx, const Vector& x) {
    const double inc = alpha * p.norm(dx), scale = std::max(scale_floor, p.norm(x));
    const bool met =
        inc <= tolerance * scale || (it >= min_iterations && inc <= plateau * scale && inc > stall_ratio * last);
    last = inc;
    ++it;
    return met;
  }
  bool stalled_met(double) const { return false; }
};

// norm(F) <= tol before a step (and once more after the last one); for a TwoBlockNorm, both blocks within tol
// (FE warm starts; the FE Newton's variant with the round-off plateau rule is offline/fe/newton_policies.h).
struct ResidualTest {
  double tolerance = 1e-10;
  void start() {}
  bool residual_met(double r) const { return r <= tolerance; }
  bool residual_met(const TwoBlockNorm& n) const { return n.within(tolerance); }
  template <class P>
  bool step_met(const P&, double, const Vector&, const Vector&) const {
    return false;  // decided by the next residual
  }
  bool stalled_met(double) const { return false; }
};

// ---- Jacobian reuse. ----

// Newton proper: J at every iterate (network cold start, FE).
struct EveryIteration {
  bool refresh(int) const { return true; }
  void observe(double) {}
  void start() {}
};

// Simplified Newton refreshed at iterations 0, period-1, 2 period-1, ... (backward Euler: period 4).
struct PeriodicRefresh {
  int period = 4;
  bool refresh(int it) const { return it == 0 || it % period == period - 1; }
  void observe(double) {}
  void start() {}
};

// The caller factorises before solve() (SDIRK3: one LU per step shared by the stages); never refreshed here.
struct CallerFactored {
  bool refresh(int) const { return false; }
  void observe(double) {}
  void start() {}
};

// Chord iteration: the factorisation is kept across iterations and solves while the increments contract by at
// least max_contraction per iteration (reduced chemistry: 0.3), refreshed at the iterate where they do not.
struct Chord {
  double max_contraction = 0.3;
  bool valid = false;  // a factorisation from an earlier iterate or solve is held
  bool slow = false;
  double last = std::numeric_limits<double>::infinity();
  void start() {
    slow = false;
    last = std::numeric_limits<double>::infinity();
  }
  bool refresh(int) {
    const bool r = !valid || slow;
    valid = true;
    slow = false;
    return r;
  }
  void observe(double inc) {
    slow = std::isfinite(last) && inc > max_contraction * last;
    last = inc;
  }
  void invalidate() { valid = false; }
};

// ---- Line searches: search(p, x, F, dx, test) sets x to the accepted x + alpha dx. ----
// F holds F(x) on entry. A search that leaves F(x + alpha dx) of the accepted trial in F says so (residual_known):
// the solver then does not evaluate it again (FE: an assembly per residual).
struct SearchOutcome {
  bool accepted = false;
  double alpha = 1.0;
  double merit = std::numeric_limits<double>::quiet_NaN();
  bool residual_known = false;
};

// Full Newton steps, x += dx in place (the implicit steppers).
struct FullStep {
  template <class P>
  void start(P&, const Vector&) {}
  template <class P, class Test>
  SearchOutcome search(P&, Vector& x, Vector&, const Vector& dx, Test&) {
    x += dx;
    return {true, 1.0};
  }
};

// Full steps, halved while the residual at the trial is not finite (or the trial not admissible), at most
// max_halvings times (network plain Newton: 30). No decrease is asked for: plain Newton on the default network
// raises the residual on its first step and converges in about 7 (network.cpp).
struct FiniteBacktracking {
  FiniteBacktracking(int halvings = 30) : max_halvings(halvings) {}
  int max_halvings;
  Vector trial, F_trial;
  template <class P>
  void start(P&, const Vector& x) {
    trial.resize(x.size());
    F_trial.resize(x.size());
  }
  template <class P, class Test>
  SearchOutcome search(P& p, Vector& x, Vector&, const Vector& dx, Test&) {
    double alpha = 1.0;
    trial = x + dx;
    for (int ls = 0; ls < max_halvings; ++ls) {
      if (detail::admissible(p, trial) && p.residual(trial, F_trial) && F_trial.allFinite()) {
        x.swap(trial);
        return {true, alpha};
      }
      alpha *= 0.5;
      trial = x + alpha * dx;
    }
    return {false, alpha};
  }
};

// Backtracking (Armijo) on a merit m: alpha is accepted when m(x + alpha dx) <= (1 - c alpha) m(x), else halved,
// down to min_step. A full step that already meets the convergence test is taken (the merit is at round-off
// there and need not decrease). A trial with a non-finite merit counts as not decreasing. The network's search
// uses the flow balance ||N||_2 as the merit, not ||f||: f = N / cap with capacitances over three decades.
struct ArmijoBacktracking {
  ArmijoBacktracking(double c_ = 1e-4, double min_step_ = 1.0 / 1024.0) : c(c_), min_step(min_step_) {}
  double c;
  double min_step;
  bool take_converged_full_step = true;
  double merit_x = std::numeric_limits<double>::quiet_NaN();
  Vector trial, F_trial;
  template <class P>
  double merit(P& p, const Vector& x) {
    if constexpr (detail::HasMerit<P>::value) {
      return p.merit(x);
    } else {
      if (!p.residual(x, F_trial) || !F_trial.allFinite()) return std::numeric_limits<double>::infinity();
      return p.norm(F_trial);
    }
  }
  template <class P>
  void start(P& p, const Vector& x) {
    trial.resize(x.size());
    F_trial.resize(x.size());
    merit_x = merit(p, x);
  }
  template <class P, class Test>
  SearchOutcome search(P& p, Vector& x, Vector&, const Vector& dx, Test& test) {
    double alpha = 1.0;
    for (;;) {
      trial = x + alpha * dx;
      const double m = detail::admissible(p, trial) ? merit(p, trial) : std::numeric_limits<double>::infinity();
      const bool converging = take_converged_full_step && alpha == 1.0 && test.step_met(p, 1.0, dx, trial);
      if (std::isfinite(m) && (converging || m <= (1.0 - c * alpha) * merit_x)) {
        x.swap(trial);
        merit_x = m;
        return {true, alpha, m};
      }
      alpha *= 0.5;
      if (alpha < min_step) return {false, alpha, merit_x};
    }
  }
};

// ---- The Newton iteration. ----
// Per iteration: F(x) (NotAdmissible if it cannot be evaluated; not evaluated again when the line search handed
// it back), the residual test (on the problem's residual_blocks if it has them; monitor() sees each residual), J(x)
// when the reuse policy asks (Singular if it cannot be factorised), dx = -J^{-1} F (Singular if not finite), the line
// search (LineSearchFailed, unless the test's plateau rule accepts the stalled residual), the increment test. After
// max_iterations steps the residual is evaluated once more (MaxIterations unless the residual test is met).
// The work vectors live in the solver: repeated solves of one size do not allocate.
template <class LineSearch = FullStep, class Reuse = EveryIteration, class Test = RelativeIncrement>
class NewtonSolver {
 public:
  NewtonSolver() = default;
  NewtonSolver(Control control, LineSearch search, Reuse reuse, Test test)
      : control_(control), search_(std::move(search)), reuse_(std::move(reuse)), test_(std::move(test)) {}

  template <class P>
  Result solve(P& p, Vector& x) {
    Result res;
    F_.resize(x.size());
    dx_.resize(x.size());
    search_.start(p, x);
    reuse_.start();
    test_.start();
    bool known = false;  // F_ holds F(x) already: the line search evaluated it at the accepted trial
    for (int it = 0; it < control_.max_iterations; ++it) {
      throw_if_interrupted("Newton iteration");
      if (!known && (!p.residual(x, F_) || !F_.allFinite())) return finish(res, Status::NotAdmissible);
      if (residual_met(p, res)) return finish(res, Status::Converged);
      if (reuse_.refresh(it)) {
        ++res.jacobian_updates;
        if (!p.update_jacobian(x)) return finish(res, Status::Singular);
      }
      p.solve(F_, dx_);
      if (!dx_.allFinite()) return finish(res, Status::Singular);
      const SearchOutcome s = search_.search(p, x, F_, dx_, test_);
      res.step_length = s.alpha;
      res.merit = s.merit;
      if (!s.accepted)
        return finish(res, test_.stalled_met(res.residual) ? Status::Converged : Status::LineSearchFailed);
      known = s.residual_known;
      ++res.iterations;
      if (!x.allFinite()) return finish(res, Status::NotAdmissible);
      res.increment = s.alpha * p.norm(dx_);
      reuse_.observe(res.increment);
      if (test_.step_met(p, s.alpha, dx_, x)) return finish(res, Status::Converged);
    }
    // The residual after the last step (a residual test may be met there; increment tests are not).
    if (!known && (!p.residual(x, F_) || !F_.allFinite())) return finish(res, Status::NotAdmissible);
    return finish(res, residual_met(p, res) ? Status::Converged : Status::MaxIterations);
  }

  Control& control() { return control_; }
  LineSearch& line_search() { return search_; }
  Reuse& reuse() { return reuse_; }
  Test& test() { return test_; }

 private:
  static const Result& finish(Result& r, Status s) {
    r.status = s;
    return r;
  }
  // The residual test at F_ = F(x): its norm (the strict one of a TwoBlockNorm) into res, the monitor, the test.
  template <class P>
  bool residual_met(P& p, Result& res) {
    const auto n = detail::residual_measure(p, F_);
    res.residual = detail::scalar_norm(n);
    detail::monitor(p, res.residual);
    return test_.residual_met(n);
  }
  Control control_;
  LineSearch search_;
  Reuse reuse_;
  Test test_;
  Vector F_, dx_;
};

// ---- Continuation (load stepping with step cutting, as the FE homotopy in p, lambda_z and the state). ----
// solve_step(t0, t1) tries to move the solution from the parameter t0 to t1 (it keeps the solution at t0 when it
// fails). From t = 0 to 1: a step that succeeds doubles the step (up to max_step), one that fails halves it;
// more than max_cuts failures in all end the continuation.
struct ContinuationControl {
  double first_step = 1.0;
  double max_step = 1.0;
  int max_cuts = 10;
};
struct ContinuationResult {
  bool converged = false;
  int steps = 0;          // accepted load steps
  int cuts = 0;           // step halvings
  double t = 0.0;         // the parameter reached
  double t_failed = 0.0;  // the target of the step that failed last (where it gave up)
};
template <class SolveStep>
ContinuationResult continuation(SolveStep&& solve_step, const ContinuationControl& c = {}) {
  ContinuationResult r;
  double dt = std::min(c.first_step, c.max_step);
  while (r.t < 1.0) {
    const double t_new = std::min(1.0, r.t + dt);
    if (solve_step(r.t, t_new)) {
      r.t = t_new;
      ++r.steps;
      dt = std::min(2.0 * dt, c.max_step);
      continue;
    }
    r.t_failed = t_new;
    if (++r.cuts > c.max_cuts) return r;
    dt *= 0.5;
  }
  r.converged = true;
  return r;
}

}  // namespace vasotone::nonlinear
