#pragma once
// The error-oriented Newton of the full chemistry (offline/chemistry/reaction_diffusion.cpp) and its policies, on
// the one nonlinear-solver layer (common/newton.h: Result, Control, the problem interface, SearchOutcome): split
// from it by user (issue 28 item 6), as no other loop uses them. Deuflhard's NLEQ-ERR scheme: the natural
// monotonicity test, the admissibility floor of the concentrations, the contraction-driven chord and the
// a-posteriori increment test. Tests: tests/offline/chemistry/error_oriented_newton_test.cpp.
#include <algorithm>
#include <cmath>
#include <limits>

#include "common/newton.h"

namespace vasotone::nonlinear {

// ---- Admissibility floor (chemistry): components above `floor` stay above it. ----
// The largest alpha <= 1 with x + alpha dx >= floor for every component now above the floor, times `fraction`
// (0.9) for those it binds: keeps iterates out of the spurious negative-concentration roots of the bilinear
// reaction without touching the quadratic convergence near the physical root.
struct AdmissibilityFloor {
  double floor = -1.0;
  double fraction = 0.9;
  double max_step(const Vector& x, const Vector& dx) const {
    double a = 1.0;
    for (Eigen::Index i = 0; i < x.size(); ++i)
      if (x[i] > floor && x[i] + dx[i] < floor) a = std::min(a, fraction * (x[i] - floor) / -dx[i]);
    return a;
  }
};


// Deuflhard's natural monotonicity test (error-oriented, scale-free; chemistry): alpha is accepted when the
// simplified correction dx_bar = -J^{-1} F(x + alpha dx), with the same factorisation, satisfies
// norm(dx_bar) <= (1 - alpha/4) norm(dx); else alpha is halved, down to min_step. The first alpha is the
// problem's max_admissible_step (AdmissibilityFloor). theta = norm(dx_bar)/norm(dx) of the accepted step is kept
// (the chord refresh rule and the a-posteriori error estimate theta/(1-theta) norm(dx) use it).
struct DeuflhardMonotonicity {
  DeuflhardMonotonicity(double min_step_ = 1.0 / (1 << 20)) : min_step(min_step_) {}
  double min_step;
  double theta = std::numeric_limits<double>::quiet_NaN();
  Vector trial, F_trial, dx_bar;
  static bool accepts(double theta, double alpha) { return std::isfinite(theta) && theta <= 1.0 - 0.25 * alpha; }
  template <class P>
  void start(P&, const Vector& x) {
    trial.resize(x.size());
    F_trial.resize(x.size());
    dx_bar.resize(x.size());
  }
  template <class P, class Test>
  SearchOutcome search(P& p, Vector& x, Vector&, const Vector& dx, Test&) {
    const double inc = p.norm(dx);
    double alpha = std::min(1.0, detail::max_step(p, x, dx));
    while (alpha >= min_step) {
      trial = x + alpha * dx;
      if (detail::admissible(p, trial) && p.residual(trial, F_trial) && F_trial.allFinite()) {
        p.solve(F_trial, dx_bar);
        theta = p.norm(dx_bar) / inc;
        if (accepts(theta, alpha)) {
          x.swap(trial);
          return {true, alpha, theta};
        }
      }
      alpha *= 0.5;
    }
    return {false, alpha};
  }
};


// ---- Error-oriented Newton (Deuflhard's NLEQ-ERR scheme; the full chemistry). ----
// A loop of its own, not a policy of NewtonSolver: its state between iterations is the factorisation, the
// residual of the accepted trial and its simplified correction dx_bar, which is the next chord step; its
// convergence test precedes the step; and a stale factorisation is refreshed inside the line search.
//
// Jacobian reuse of the error-oriented loop (chemistry: refactor_contraction 0.25): the factorisation is kept
// across iterations, and across solves when the problem says it holds a current one, while full steps contract
// by theta = |dx_bar| / |dx| <= max_contraction; it is refreshed at the iterate after a damped step or a slower
// contraction. A kept (stale) factorisation whose step is not finite, or whose trial fails the monotonicity test,
// is refreshed at the iterate and the search starts over. enabled = false: a fresh factorisation every iteration.
struct ContractionChord {
  bool enabled = true;
  double max_contraction = 0.25;
  bool refresh_at_start(bool held) const { return !enabled || !held; }
  bool refresh_after(double alpha, double theta) const { return !enabled || alpha < 1.0 || theta > max_contraction; }
};

// Convergence of the error-oriented loop: the residual norm <= residual_tolerance (at the start and after every
// step), or, before a step, the a-posteriori estimate of the error left after taking dx, theta/(1-theta) |dx|
// with theta of the last full step (1 when unknown, damped or >= 0.5), or |dx| itself, <= increment_tolerance:
// that step is then taken in full, without a search, and ends the iteration if its residual is finite.
struct AposterioriIncrement {
  double residual_tolerance = 1e-14, increment_tolerance = 1e-10;
  bool residual_met(double r) const { return r <= residual_tolerance; }
  bool increment_met(double inc, double theta_last) const {
    const double est = (theta_last < 0.5 ? theta_last / (1 - theta_last) : 1.0) * inc;
    return est <= increment_tolerance || inc <= increment_tolerance;
  }
};

namespace detail {
template <class P, class = void>
struct HasResidualNorm : std::false_type {};
template <class P>
struct HasResidualNorm<P, std::void_t<decltype(std::declval<const P&>().residual_norm(std::declval<const Vector&>()))>>
    : std::true_type {};
template <class P, class = void>
struct HasHeldFactorization : std::false_type {};
template <class P>
struct HasHeldFactorization<P, std::void_t<decltype(std::declval<const P&>().holds_factorization())>> : std::true_type {
};
template <class P>
double residual_norm(const P& p, const Vector& F) {
  if constexpr (HasResidualNorm<P>::value) return p.residual_norm(F);
  return p.norm(F);
}
template <class P>
bool holds_factorization(const P& p) {
  if constexpr (HasHeldFactorization<P>::value) return p.holds_factorization();
  return false;
}
}  // namespace detail

// The problem: the concept at the top, with optional residual_norm(F) (the residual test's norm; default norm),
// holds_factorization() (a factorisation of J at an earlier iterate or solve that may be reused; default false)
// and max_admissible_step (AdmissibilityFloor). The line search is DeuflhardMonotonicity's rule (its accepts()
// and min_step). Result: residual = residual_norm(F) at the last iterate, increment = alpha |dx| of the last step
// (0 before the first), iterations = passes of the loop (a pass that refreshes a stale factorisation counts),
// status Converged, NotAdmissible (non-finite residual norm), Singular, LineSearchFailed or MaxIterations.
template <class Reuse = ContractionChord, class Test = AposterioriIncrement>
class ErrorOrientedNewton {
 public:
  ErrorOrientedNewton() = default;
  ErrorOrientedNewton(Control control, DeuflhardMonotonicity search, Reuse reuse, Test test)
      : control_(control), search_(std::move(search)), reuse_(std::move(reuse)), test_(std::move(test)) {}

  template <class P>
  Result solve(P& p, Vector& x) {
    Result res;
    res.increment = 0.0;
    F_.resize(x.size());
    p.residual(x, F_);
    res.residual = detail::residual_norm(p, F_);
    if (!std::isfinite(res.residual)) return finish(res, Status::NotAdmissible);
    if (test_.residual_met(res.residual)) return finish(res, Status::Converged);
    bool fresh = false;
    if (reuse_.refresh_at_start(detail::holds_factorization(p))) {
      if (!refresh(p, x, res)) return finish(res, Status::Singular);
      fresh = true;
    }
    double inc = correction(p, F_, dx_);
    double theta_last = 1.0;  // contraction of the last accepted full step (1: unknown)
    for (int it = 0; it < control_.max_iterations; ++it) {
      throw_if_interrupted("Newton iteration");
      ++res.iterations;
      if (!std::isfinite(inc)) {
        if (fresh || !refresh(p, x, res)) return finish(res, Status::Singular);
        fresh = true;
        inc = correction(p, F_, dx_);
        continue;
      }
      if (test_.increment_met(inc, theta_last)) {
        x += dx_;
        p.residual(x, F_);
        res.residual = detail::residual_norm(p, F_);
        res.increment = inc;
        return finish(res, std::isfinite(res.residual) ? Status::Converged : Status::NotAdmissible);
      }
      double alpha = 1.0, theta = 0.0, inc_bar = 0.0;
      const Status s = search(p, x, fresh, inc, alpha, theta, inc_bar, res);
      if (s != Status::Converged) return finish(res, s);
      x.swap(trial_);
      F_.swap(F_trial_);
      res.residual = detail::residual_norm(p, F_);
      res.increment = alpha * inc;
      res.step_length = alpha;
      res.merit = theta;
      if (test_.residual_met(res.residual)) return finish(res, Status::Converged);
      theta_last = alpha == 1.0 ? theta : 1.0;
      if (reuse_.refresh_after(alpha, theta)) {
        if (!refresh(p, x, res)) return finish(res, Status::Singular);
        fresh = true;
        inc = correction(p, F_, dx_);
      } else {
        dx_.swap(dx_bar_);  // the simplified correction is the next chord step
        inc = inc_bar;
        fresh = false;
      }
    }
    return finish(res, Status::MaxIterations);
  }

  Control& control() { return control_; }
  DeuflhardMonotonicity& line_search() { return search_; }
  Reuse& reuse() { return reuse_; }
  Test& test() { return test_; }

 private:
  template <class P>
  bool refresh(P& p, const Vector& x, Result& res) {
    ++res.jacobian_updates;
    return p.update_jacobian(x);
  }
  template <class P>
  double correction(P& p, const Vector& F, Vector& dx) {
    p.solve(F, dx);
    return p.norm(dx);
  }
  // The monotonicity search from alpha = max_admissible_step: the accepted trial is left in trial_, its residual
  // in F_trial_, its simplified correction in dx_bar_ (Converged); a stale factorisation that fails is refreshed
  // at x once and the search restarts with the fresh dx_.
  template <class P>
  Status search(P& p, const Vector& x, bool& fresh, double& inc, double& alpha, double& theta, double& inc_bar,
                Result& res) {
    alpha = detail::max_step(p, x, dx_);
    while (true) {
      trial_ = x + alpha * dx_;
      const bool ok = p.residual(trial_, F_trial_);
      inc_bar = correction(p, F_trial_, dx_bar_);
      theta = ok ? inc_bar / inc : std::numeric_limits<double>::quiet_NaN();
      if (DeuflhardMonotonicity::accepts(theta, alpha)) return Status::Converged;
      if (!fresh) {
        if (!refresh(p, x, res)) return Status::Singular;
        fresh = true;
        inc = correction(p, F_, dx_);
        if (!std::isfinite(inc)) return Status::Singular;
        alpha = detail::max_step(p, x, dx_);
        continue;
      }
      alpha *= 0.5;
      if (alpha < search_.min_step) return Status::LineSearchFailed;
    }
  }
  static const Result& finish(Result& r, Status s) {
    r.status = s;
    return r;
  }
  Control control_;
  DeuflhardMonotonicity search_;
  Reuse reuse_;
  Test test_;
  Vector F_, F_trial_, dx_, dx_bar_, trial_;
};

}  // namespace vasotone::nonlinear
