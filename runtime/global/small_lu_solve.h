#pragma once
// x = -A^{-1} F with the PartialPivLU of a small dense A (n <= EIGEN_TUNE_TRIANGULAR_PANEL_WIDTH,
// 8: one panel of Eigen's triangular solver): the
// same operations in the same order as Eigen 3.4's lu.solve(-F) (P F, the unit-lower and the upper solve by
// columns, a zero entry skipped), so bit for bit the same x, without the dispatch of Eigen's solve, ≈ 300
// instructions a stage solve of SDIRK3 on the paper's network (docs/benchmarks.md). Larger n: Eigen's solve.
// Tested against lu.solve bit for bit (tests/runtime/small_lu_solve_test.cpp).
#include <Eigen/Dense>

namespace vasotone {

inline void small_lu_solve_negated(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu, const Eigen::VectorXd& F,
                                   Eigen::VectorXd& x) {
  const Eigen::Index n = F.size();
  if (n > EIGEN_TUNE_TRIANGULAR_PANEL_WIDTH) {  // Eigen's blocked solve: a gemv beyond the first panel
    x = lu.solve(-F);
    return;
  }
  const Eigen::MatrixXd& A = lu.matrixLU();
  const auto& perm = lu.permutationP().indices();
  x.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) x[perm[i]] = -F[i];
  for (Eigen::Index k = 0; k < n; ++k) {  // L (unit diagonal): x[k+1..] -= x[k] L(k+1.., k)
    const double xk = x[k];
    if (xk == 0.0) continue;
    for (Eigen::Index s = k + 1; s < n; ++s) x[s] -= xk * A(s, k);
  }
  for (Eigen::Index k = n - 1; k >= 0; --k) {  // U: x[k] /= U(k, k), then x[..k-1] -= x[k] U(..k-1, k)
    if (x[k] == 0.0) continue;
    x[k] /= A(k, k);
    const double xk = x[k];
    for (Eigen::Index s = 0; s < k; ++s) x[s] -= xk * A(s, k);
  }
}

}  // namespace vasotone
