#include "runtime/network/dae_system.h"

#include <algorithm>

namespace vasotone::network {

void DaeSystem::resize(int n) {
  // Room for a few entries per column before the elements write the pattern (finalize): without it every insertion
  // into a full column moved the whole matrix, quadratic in the size (30 001 vessels: over a minute; probe
  // 2026-12-25). A column (an unknown) appears in a handful of equations; a fuller one only costs a reallocation.
  const Eigen::VectorXi room = Eigen::VectorXi::Constant(n, 8);
  for (Matrix* A : {&E, &F, &D_y, &D_yd}) {
    A->resize(n, n);
    A->reserve(room);
  }
  c = Eigen::VectorXd::Zero(n);
  c_y = Eigen::VectorXd::Zero(n);
}

void DaeSystem::zero() {
  E.coeffs().setZero();
  F.coeffs().setZero();
  D_y.coeffs().setZero();
  D_yd.coeffs().setZero();
  c.setZero();
  c_y.setZero();
}

void DaeSystem::residual(const Eigen::VectorXd& y, const Eigen::VectorXd& yd, Eigen::VectorXd& r) const {
  r = c + c_y;
  r.noalias() += E * yd;
  r.noalias() += F * y;
}

namespace {

// The positions of A's stored entries (column by column, as A's value array) in J's value array.
std::vector<int> positions(const DaeSystem::Matrix& A, const DaeSystem::Matrix& J) {
  std::vector<int> pos;
  pos.reserve(static_cast<std::size_t>(A.nonZeros()));
  for (int j = 0; j < A.outerSize(); ++j) {
    const int* begin = J.innerIndexPtr() + J.outerIndexPtr()[j];
    const int* end = J.innerIndexPtr() + J.outerIndexPtr()[j + 1];
    for (DaeSystem::Matrix::InnerIterator it(A, j); it; ++it)
      pos.push_back(static_cast<int>(std::lower_bound(begin, end, it.row()) - J.innerIndexPtr()));
  }
  return pos;
}

void scatter_add(const DaeSystem::Matrix& A, const std::vector<int>& pos, double a, double* J) {
  const double* v = A.valuePtr();
  for (std::size_t k = 0; k < pos.size(); ++k) J[pos[k]] += a * v[k];
}

}  // namespace

bool DaeSystem::compressed() const {
  return E.isCompressed() && F.isCompressed() && D_y.isCompressed() && D_yd.isCompressed();
}

bool DaeSystem::scatter_current(const Matrix& J) const {
  const Scatter& s = scatter_;
  return J.isCompressed() && J.rows() == E.rows() && s.nnz_E == E.nonZeros() && s.nnz_F == F.nonZeros() &&
         s.nnz_D_y == D_y.nonZeros() && s.nnz_D_yd == D_yd.nonZeros() && s.nnz_J == J.nonZeros();
}

void DaeSystem::build_scatter(Matrix& J) const {
  J = (E + D_yd) + (F + D_y);  // the union pattern (explicit zeros kept)
  J.makeCompressed();
  scatter_.E = positions(E, J);
  scatter_.F = positions(F, J);
  scatter_.D_y = positions(D_y, J);
  scatter_.D_yd = positions(D_yd, J);
  scatter_.nnz_E = E.nonZeros();
  scatter_.nnz_F = F.nonZeros();
  scatter_.nnz_D_y = D_y.nonZeros();
  scatter_.nnz_D_yd = D_yd.nonZeros();
  scatter_.nnz_J = J.nonZeros();
}

void DaeSystem::jacobian(double a_yd, double a_y, Matrix& J) const {
  if (!compressed()) {  // an element wrote outside the pattern of finalize(): assemble by expression
    J = a_yd * (E + D_yd) + a_y * (F + D_y);
    scatter_.nnz_J = -1;
    return;
  }
  if (!scatter_current(J)) build_scatter(J);
  double* v = J.valuePtr();
  std::fill(v, v + J.nonZeros(), 0.0);
  scatter_add(E, scatter_.E, a_yd, v);
  scatter_add(D_yd, scatter_.D_yd, a_yd, v);
  scatter_add(F, scatter_.F, a_y, v);
  scatter_add(D_y, scatter_.D_y, a_y, v);
}

void DaeSystem::compress() {
  E.makeCompressed();
  F.makeCompressed();
  D_y.makeCompressed();
  D_yd.makeCompressed();
}

}  // namespace vasotone::network
