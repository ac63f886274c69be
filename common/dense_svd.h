#pragma once
// Eigen's BDCSVD, instantiated once (common/dense_svd.cpp). Its template instantiation costs about 50 s of CPU at
// -O3 in every source that uses it (measured 2026-12-20: runtime/reduced/reduced_mechanics.cpp 104 s, of which ~50 s are
// the SVD; offline/local/chemistry_rom.cpp 123 s), so the two callers share this one object instead
// (docs/development.md, "CI time"). Same call, same compile flags: the same bits as an inline BDCSVD.

#include <Eigen/Core>

namespace vasotone {

// The thin SVD A = U diag(s) V^T of a dense matrix (V not computed).
struct ThinLeftSvd {
  Eigen::VectorXd singular_values;  // min(rows, cols), descending
  Eigen::MatrixXd u;                // rows x min(rows, cols), orthonormal columns
};

// Eigen::BDCSVD<Eigen::MatrixXd>(a, Eigen::ComputeThinU): singular values and left singular vectors.
ThinLeftSvd thin_left_svd(const Eigen::MatrixXd& a);

}  // namespace vasotone
