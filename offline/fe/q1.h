#pragma once
// Bilinear quadrilateral (Q1) shape functions and the 2x2 Gauss rule used by the mechanics (and
// available to the chemistry so both integrate on the same points). Reference square [-1, 1]^2,
// local nodes in the mesh's counter-clockwise order: (-1,-1), (1,-1), (1,1), (-1,1).
#include <array>
#include <cmath>

#include <Eigen/Dense>

namespace vasotone::offline::q1 {

inline constexpr int n_nodes = 4;
inline constexpr int n_qp = 4;
inline constexpr std::array<double, 4> node_xi = {-1.0, 1.0, 1.0, -1.0};
inline constexpr std::array<double, 4> node_eta = {-1.0, -1.0, 1.0, 1.0};

// Gauss point q = 0..3 (weights all 1): (xi, eta) = (+-1/sqrt3, +-1/sqrt3) in node order.
inline Eigen::Vector2d gauss_point(int q) {
  const double g = 1.0 / std::sqrt(3.0);
  return {g * node_xi[q], g * node_eta[q]};
}
inline constexpr double gauss_weight = 1.0;

// N_a(xi, eta) and dN_a/d(xi, eta) (row 0: d/dxi, row 1: d/deta).
inline Eigen::Vector4d shape(const Eigen::Vector2d& s) {
  Eigen::Vector4d N;
  for (int a = 0; a < 4; ++a) N[a] = 0.25 * (1 + node_xi[a] * s[0]) * (1 + node_eta[a] * s[1]);
  return N;
}
inline Eigen::Matrix<double, 2, 4> shape_derivatives(const Eigen::Vector2d& s) {
  Eigen::Matrix<double, 2, 4> dN;
  for (int a = 0; a < 4; ++a) {
    dN(0, a) = 0.25 * node_xi[a] * (1 + node_eta[a] * s[1]);
    dN(1, a) = 0.25 * node_eta[a] * (1 + node_xi[a] * s[0]);
  }
  return dN;
}

}  // namespace vasotone::offline::q1
