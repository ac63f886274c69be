#include "offline/fe/mixed_problem.h"

#include <chrono>
#include <cmath>

#include "common/stopwatch.h"

namespace vasotone::offline {

bool MixedProblem::residual(const Eigen::VectorXd& x, Eigen::VectorXd& F) {
  const int n = sys.dofs().n_dofs;
  ++stats.residual_evaluations;
  const bool ok = sys.assemble({x.head(n), x.data() + n, p, lz, s}, scratch, with_tangent);
  stats.assembly_seconds += scratch.seconds;
  F.resize(x.size());
  F.head(n) = scratch.r;
  F.tail(x.size() - n) = scratch.mismatch;
  return ok;
}

bool MixedProblem::update_jacobian(const Eigen::VectorXd&) {
  ++stats.newton_iterations;
  const auto t0 = std::chrono::steady_clock::now();
  bool lu_fallback = false;
  if (damping > 0.0)  // the u block only; the diagonal is in K's pattern (every dof couples to itself)
    for (int i = 0; i < sys.dofs().n_dofs; ++i)
      if (!sys.dofs().is_fixed[i]) scratch.K.coeffRef(i, i) += damping;
  const bool factored = f.factorize(scratch.K, cholesky, lu_fallback);
  if (lu_fallback) ++stats.lu_fallbacks;
  ++stats.factorizations;
  stats.factor_seconds += seconds_since(t0);
  factor_failed = !factored;
  return factored;
}

// The Newton increment dx = (du, dp) for F = (r, m) with factorization f, from the G of the assembly at the
// current iterate: condensed right-hand side -(r_u + sum_e G_e m_e) (element.h), then the element pressures
// recovered from du.
void MixedProblem::solve(const Eigen::VectorXd& F, Eigen::VectorXd& dx) {
  const auto t0 = std::chrono::steady_clock::now();
  const Discretization& d = sys.dofs();
  const int n = d.n_dofs, ne = d.num_elements();
  const std::vector<Vec8>& G = scratch.G;
  rhs = -F.head(n);
  for (int e = 0; e < ne; ++e)
    for (int a = 0; a < 4; ++a) rhs.segment<2>(2 * d.mesh.elements(a, e)) -= G[e].segment<2>(2 * a) * F[n + e];
  for (int dof : d.fixed) rhs[dof] = 0.0;
  dx.resize(n + ne);
  dx.head(n) = f.solve(rhs);
  for (int e = 0; e < ne; ++e)
    dx[n + e] = F[n + e] + sys.kappa(e) / d.geo[e].volume * G[e].dot(d.gather(dx.head(n), e));
  stats.solve_seconds += seconds_since(t0);
}

nonlinear::TwoBlockNorm MixedProblem::residual_blocks(const Eigen::VectorXd& F) const {
  const Discretization& d = sys.dofs();
  const int n = d.n_dofs;
  nonlinear::TwoBlockNorm b;
  for (int dof = 0; dof < n; ++dof)
    if (!d.is_fixed[dof]) b.first += F[dof] * F[dof];
  for (int e = 0; e < d.num_elements(); ++e) b.second += scratch.G[e].squaredNorm() * F[n + e] * F[n + e];
  b.first = std::sqrt(b.first);
  b.second = std::sqrt(b.second);
  b.weight = sys.merit_weight();
  return b;
}

Eigen::VectorXd MixedProblem::stacked(const Eigen::VectorXd& uv, const Eigen::VectorXd& pv) {
  Eigen::VectorXd x(uv.size() + pv.size());
  x << uv, pv;
  return x;
}

void MixedProblem::unstack(const Eigen::VectorXd& x, Eigen::VectorXd& uv, Eigen::VectorXd& pv) const {
  uv = x.head(sys.dofs().n_dofs);
  pv = x.tail(sys.dofs().num_elements());
}

}  // namespace vasotone::offline
