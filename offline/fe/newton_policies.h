#pragma once
// The FE cross-section's policies of the one nonlinear-solver layer (common/newton.h: NewtonSolver, the problem
// interface, TwoBlockNorm, SearchOutcome), split from it by user (issue 28 item 6), as no other loop uses them
// (offline/fe/cross_section_solver.cpp: the Newton; offline/fe/warm_solve.cpp: the chord warm starts):
//   PlateauRule, PlateauResidualTest  the two-block residual test with the round-off plateau (FE Newton)
//   WeightedMerit                     strict decrease of the weighted two-block merit (FE Newton)
//   MeritRatioStep, ChordRefreshRule  chord steps on a stored factorisation and when to refresh it (warm starts)
// Moved unchanged (ResidualTest's plateau half is PlateauResidualTest here; common's ResidualTest is the test without
// it). Tests: tests/offline/fe/newton_policies_test.cpp.
#include <algorithm>
#include <cmath>

#include "common/newton.h"

namespace vasotone::nonlinear {

// Plateau rule (FE): at round-off a residual within `factor` of the tolerance that no step lowers, or reached by
// an increment below `increment_floor`, counts as converged (the floor grows with kappa and the number of dofs).
struct PlateauRule {
  double factor = 1e3;
  double increment_floor = 0.0;  // absolute; 0: only the stalled-search half of the rule
};

// ResidualTest (common/newton.h) with the plateau rule when plateau.factor > 0: norm(F) <= tol (or both blocks of a
// TwoBlockNorm) before a step (and once more after the last one), or a search that finds no decrease at a
// residual within factor * tol, or a step below plateau.increment_floor that lands within factor * tol (FE Newton).
struct PlateauResidualTest {
  double tolerance = 1e-10;
  PlateauRule plateau{0.0, 0.0};  // factor 0: off
  bool at_round_off = false;      // the last step was below the increment floor
  void start() { at_round_off = false; }
  bool residual_met(double r) {
    const bool met = r <= tolerance || (at_round_off && plateau.factor > 0 && r <= plateau.factor * tolerance);
    at_round_off = false;
    return met;
  }
  // Two blocks (FE): both within the tolerance, or the plateau rule on the strict norm.
  bool residual_met(const TwoBlockNorm& n) {
    const bool met =
        n.within(tolerance) || (at_round_off && plateau.factor > 0 && n.strict() <= plateau.factor * tolerance);
    at_round_off = false;
    return met;
  }
  template <class P>
  bool step_met(const P& p, double alpha, const Vector& dx, const Vector&) {
    at_round_off = plateau.factor > 0 && alpha * p.norm(dx) <= plateau.increment_floor;
    return false;  // decided by the next residual
  }
  bool stalled_met(double r) const { return plateau.factor > 0 && r <= plateau.factor * tolerance; }
};

// Strict decrease of the merit (FE): alpha = 1, 1/2, ... (max_halvings + 1 trials) until merit(F(x + alpha dx))
// < merit(F(x)), the merit being TwoBlockNorm::merit() of the problem's residual_blocks (or norm(F)). A trial whose
// residual cannot be evaluated (FE: an inverted element, det F <= 0) or that is not admissible is skipped (halved).
// No sufficient-decrease constant: the FE merit is at round-off near the solution, where the plateau rule of
// PlateauResidualTest decides. The accepted trial's residual is handed back (residual_known). `accepted` says whether
// the last search found a step (the FE restores its assembly scratch after one that did not).
struct WeightedMerit {
  WeightedMerit(int halvings = 8) : max_halvings(halvings) {}
  int max_halvings;
  bool accepted = true;
  Vector trial, F_trial;
  template <class P>
  void start(P&, const Vector& x) {
    trial.resize(x.size());
    accepted = true;
  }
  template <class P, class Test>
  SearchOutcome search(P& p, Vector& x, Vector& F, const Vector& dx, Test&) {
    const double m0 = detail::merit_of(detail::residual_measure(p, F));
    double alpha = 1.0;
    for (int ls = 0; ls <= max_halvings; ++ls, alpha *= 0.5) {
      trial = x + alpha * dx;
      if (!detail::admissible(p, trial) || !p.residual(trial, F_trial) || !F_trial.allFinite()) continue;
      const double m = detail::merit_of(detail::residual_measure(p, F_trial));
      if (m < m0) {
        x.swap(trial);
        F.swap(F_trial);
        accepted = true;
        return {true, alpha, m, true};
      }
    }
    accepted = false;
    return {false, alpha, m0};
  }
};

// Full steps of a chord iteration (FE warm starts, with a stored factorisation): a step is taken while it lowers
// the merit by the factor max_ratio (0.5) or more; a slower step, or a trial that cannot be evaluated, ends the
// iteration (LineSearchFailed: the stored matrix no longer fits; the caller falls back to Newton or to the
// continuation). `trials` counts the trial residuals, `worst` is the largest merit ratio accepted (for
// ChordRefreshRule).
struct MeritRatioStep {
  MeritRatioStep(double ratio = 0.5) : max_ratio(ratio) {}
  double max_ratio;
  int trials = 0;
  double worst = 0.0;
  Vector trial, F_trial;
  template <class P>
  void start(P&, const Vector& x) {
    trial.resize(x.size());
    trials = 0;
    worst = 0.0;
  }
  template <class P, class Test>
  SearchOutcome search(P& p, Vector& x, Vector& F, const Vector& dx, Test&) {
    const double m0 = detail::merit_of(detail::residual_measure(p, F));  // before the trial (FE: its scratch)
    trial = x + dx;
    ++trials;
    if (!detail::admissible(p, trial) || !p.residual(trial, F_trial) || !F_trial.allFinite()) return {false, 1.0};
    const double m = detail::merit_of(detail::residual_measure(p, F_trial));
    const double q = m / m0;
    if (!(q < max_ratio)) return {false, 1.0, m};
    worst = std::max(worst, q);
    x.swap(trial);
    F.swap(F_trial);
    return {true, 1.0, m, true};
  }
};

// When a chord solve's stored factorisation is refreshed at its solution (FE warm starts): after more than
// max_iterations chord iterations, or a worst merit ratio above max_ratio (0.2): the matrix has drifted from the
// solutions it now serves, and the next solve would stall at MeritRatioStep's 0.5.
struct ChordRefreshRule {
  int max_iterations = 4;
  double max_ratio = 0.2;
  bool refresh(int iterations, double worst_ratio) const {
    return iterations > max_iterations || worst_ratio > max_ratio;
  }
};

}  // namespace vasotone::nonlinear
