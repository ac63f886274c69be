#pragma once
// The mixed Q1P0 equations of the cross-section at one target (lumen pressure, lambda_z, state) as a
// nonlinear:: problem (common/newton.h): x = (u, p_e) and F = (r_u, m_e) stacked, n_dofs + elements long, with
// r_u the u-residual at the element pressures p_e and m_e = kappa (Jbar_e - 1) - p_e (Eq. 5, 18). The Newton step
// is condensed element by element (element.h): K du = -(r_u + sum_e G_e m_e), then
// dp_e = m_e + kappa / V_e G_e . du_e.
//
// The order the solver relies on: residual() assembles at x into the problem's scratch (with the tangent unless
// with_tangent = false, the chord iterations on a stored factorization), so update_jacobian() factorizes the K of
// the last residual (NewtonSolver evaluates F(x), or takes it from the line search, right before), and solve() and
// residual_blocks() read the volume gradients G of the last assembly (they are called at the iterate just
// evaluated).
#include <vector>

#include <Eigen/Dense>

#include "common/newton.h"
#include "offline/fe/cross_section_system.h"
#include "offline/fe/cross_section_types.h"
#include "offline/fe/tangent_factor.h"

namespace vasotone::offline {

struct MixedProblem {
  const CrossSectionSystem& sys;
  double p, lz;
  const std::vector<InelasticState>& s;
  TangentFactor& f;
  AssemblyScratch& scratch;  // the solver's (its K has the system's pattern)
  CrossSectionStats& stats;
  bool cholesky = true;        // NewtonOptions::cholesky
  bool with_tangent = true;    // false: chord iterations on a stored factorization
  bool record_history = true;  // the residual of every iterate into stats.last_residual_history
  bool factor_failed = false;  // the last factorization failed (as opposed to a non-finite step)
  double damping = 0.0;        // > 0: update_jacobian factorizes K + damping I (the snap-through's pseudo-time)
  Eigen::VectorXd rhs;

  bool residual(const Eigen::VectorXd& x, Eigen::VectorXd& F);
  bool update_jacobian(const Eigen::VectorXd&);
  void solve(const Eigen::VectorXd& F, Eigen::VectorXd& dx);
  // Increments: the largest displacement component (the round-off test is on the geometry).
  double norm(const Eigen::VectorXd& dx) const { return dx.head(sys.dofs().n_dofs).lpNorm<Eigen::Infinity>(); }
  // The u-equation over the free dofs and the pressure equations as forces (||G_e|| m_e), both N/m; the merit
  // weight mu/kappa (see TwoBlockNorm, WeightedMerit).
  nonlinear::TwoBlockNorm residual_blocks(const Eigen::VectorXd& F) const;
  void monitor(double residual) {
    if (record_history) stats.last_residual_history.push_back(residual);
  }

  static Eigen::VectorXd stacked(const Eigen::VectorXd& uv, const Eigen::VectorXd& pv);
  void unstack(const Eigen::VectorXd& x, Eigen::VectorXd& uv, Eigen::VectorXd& pv) const;
};

}  // namespace vasotone::offline
