#pragma once
// One sparse-direct wrapper for the Newton matrices (issue 16, item 5): the symbolic analysis once per sparsity
// pattern, a numeric factorization per refresh with its info() checked, solves on the last factorization, and
// counts. A template on the Eigen solver: Eigen::SparseLU (the default, header-only, what common/ can link) and,
// in offline/ where SuiteSparse is linked, Eigen::UmfPackLU or Eigen::CholmodSimplicialLDLT (the FE cross-section's
// TangentFactor holds one of each: LDL^T, and the LU when the LDL^T finds the tangent indefinite). A
// nonlinear::NewtonSolver problem calls factorize() in update_jacobian() and solve() in its solve().
#include <Eigen/Sparse>
#include <Eigen/SparseLU>

namespace vasotone::nonlinear {

template <class Solver = Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>>>
class SparseDirect {
 public:
  using Matrix = Eigen::SparseMatrix<double>;

  // Factorize A; the pattern is analysed on the first call and whenever the size or the number of stored entries
  // changes (a matrix assembled into a fixed pattern keeps its analysis). False if the factorization failed
  // (singular, or numerically so): the previous factorization is then gone too.
  bool factorize(const Matrix& A) {
    if (!analysed_ || A.rows() != rows_ || A.nonZeros() != nonzeros_) {
      solver_.analyzePattern(A);
      analysed_ = true;
      rows_ = A.rows();
      nonzeros_ = A.nonZeros();
      ++analyses_;
    }
    solver_.factorize(A);
    ++factorizations_;
    valid_ = solver_.info() == Eigen::Success;
    return valid_;
  }
  // x = A^-1 b with the last successful factorization (false if there is none or the solve failed).
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
    if (!valid_) return false;
    x = solver_.solve(b);
    return solver_.info() == Eigen::Success;
  }
  bool valid() const { return valid_; }
  void invalidate() { valid_ = false; }
  int analyses() const { return analyses_; }
  int factorizations() const { return factorizations_; }
  Solver& solver() { return solver_; }  // solver-specific controls (UMFPACK strategy, CHOLMOD mode)

 private:
  Solver solver_;
  bool analysed_ = false, valid_ = false;
  Eigen::Index rows_ = 0, nonzeros_ = 0;
  int analyses_ = 0, factorizations_ = 0;
};

}  // namespace vasotone::nonlinear
