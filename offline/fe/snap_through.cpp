// The snap-through of CrossSectionSolver::homotopy: when the load-step continuation stalls at a limit point of the
// pressure path (measured on the calcified femoral wall, pipelines/arteries/femoral.toml, at about 4.8 mmHg: the
// lumen pressure at which a folded lobe of the unloaded wall pops open; past it the branch the continuation follows
// ends, every step cut fails), the equilibrium past the limit point lies on another branch, not near the last
// solution. Pseudo-transient continuation (Kelley & Keyes 1998, SIAM J Numer Anal 35:508) walks there at the
// target: steps (K + c I) du = -r with the condensed right-hand side of the Newton step, c the pseudo-time's
// inverse, updated by switched evolution relaxation (c times the merit ratio of the step), every admissible step
// accepted (the merit may rise while the wall moves across); at large c it is a descent step on the potential,
// at c -> 0 Newton. It ends with an ordinary Newton (the same convergence test as every load step). Only
// homotopy() calls it, and only after continuation() failed: converged load steps are unchanged.
#include <algorithm>
#include <cmath>
#include <string>

#include "common/newton.h"
#include "offline/fe/cross_section_solver.h"

namespace vasotone::offline {

namespace {
constexpr int snap_max_steps = 400;         // pseudo-time steps before giving up
// The first c, as a fraction of the shear stiffness (below), of the walks tried in turn: 1e-2 first (the femoral
// case's), then a slower and a faster walk (a walk that did not converge in 400 steps in the femoral table's
// training, at 11.4 mmHg of a sweep step to 12.35 mmHg).
constexpr double snap_starts[] = {1e-2, 1e-1, 1e-3};
constexpr double snap_newton_ratio = 1e-3;  // try Newton once c has fallen below this fraction of its start
}  // namespace

// One walk from (uv, pv) with c starting at `start` of the shear stiffness on the diagonal.
bool CrossSectionSolver::snap_walk(double start, Eigen::VectorXd& uv, Eigen::VectorXd& pv, double p, double lz,
                                   const std::vector<InelasticState>& s, std::string& why, double& last_residual) {
  MixedProblem prob = problem(p, lz, s, factor_);
  Eigen::VectorXd x = MixedProblem::stacked(uv, pv), F, dx, trial, F_trial;
  if (!prob.residual(x, F) || !F.allFinite()) return false;
  const Discretization& d = sys_->dofs();
  // c starts at `start` of the shear stiffness on the diagonal: the mean diagonal (dominated by the bulk
  // modulus kappa) times mu/kappa (the merit weight). Measured on the femoral case: 1e-2 of it snaps through in 82
  // steps; 1e-1 and 1e-3 in 182 (1e-3 to another of the equilibria at that pressure, and a second snap-through
  // at the next sweep point); 1 (steps of 1e-8 m) and the whole mean diagonal (1e-12 m) do not within 200.
  double c0 = 0.0;
  int n_free = 0;
  for (int i = 0; i < d.n_dofs; ++i)
    if (!d.is_fixed[i]) c0 += std::abs(scratch_.K.coeff(i, i)), ++n_free;
  c0 *= start * sys_->merit_weight() / std::max(1, n_free);
  double c = c0, merit = prob.residual_blocks(F).merit();
  for (int k = 0; k < snap_max_steps; ++k) {
    prob.damping = c;
    bool ok = prob.update_jacobian(x);
    if (ok) {
      prob.solve(F, dx);
      trial = x + dx;
      ok = dx.allFinite() && prob.residual(trial, F_trial) && F_trial.allFinite();
    }
    if (!ok) {  // an inverted element or a singular matrix: a shorter pseudo-time step, from x again
      c *= 10.0;
      prob.residual(x, F);
      continue;
    }
    const double m = prob.residual_blocks(F_trial).merit();
    x.swap(trial);
    F.swap(F_trial);
    c = std::min(c * m / merit, 1e6 * c0);
    merit = m;
    if (c > snap_newton_ratio * c0) continue;
    Eigen::VectorXd u_try, p_try;
    prob.unstack(x, u_try, p_try);
    if (newton(u_try, p_try, p, lz, s, why, last_residual)) {
      uv = u_try;
      pv = p_try;
      return true;
    }
    c = 0.1 * c0;         // not yet in Newton's basin: more pseudo-time
    prob.residual(x, F);  // newton() assembled elsewhere: back to x (and its G) for the next step
  }
  last_residual = merit;
  why = "snap-through: no equilibrium after " + std::to_string(snap_max_steps) + " pseudo-time steps (c from " +
        std::to_string(start) + " of the shear stiffness)";
  return false;
}

bool CrossSectionSolver::snap_through(Eigen::VectorXd& uv, Eigen::VectorXd& pv, double p, double lz,
                                      const std::vector<InelasticState>& s, std::string& why, double& last_residual) {
  for (double start : snap_starts)
    if (snap_walk(start, uv, pv, p, lz, s, why, last_residual)) return true;
  return false;
}

}  // namespace vasotone::offline
