#pragma once
// The area of a closed polygon in the plane by the shoelace sum, the one copy (issue 28 item 6): exact for the
// straight-sided bilinear quadrilaterals of the meshes (offline/mesh/mesh.h element_area and the table's element
// areas in runtime/local/table_lambda_fields.cpp), the lumen polygon of the FE cross-section
// (offline/fe/cross_section_model.cpp, offline/fe/cross_section_system.cpp) and the orientation of the wall's outer
// boundary (offline/chemistry/reaction_diffusion.cpp).
//   2 A = sum_k (x_k y_{k+1} - x_{k+1} y_k),   k = 0..n-1, index n = 0;
// A > 0 for counter-clockwise vertices. The sum runs in vertex order, so every caller's area is the same number.
#include <cstddef>
#include <vector>

#include <Eigen/Dense>

namespace vasotone {

// The shoelace term of the edge p -> q: twice the signed area of the triangle (origin, p, q).
inline double shoelace_term(const Eigen::Vector2d& p, const Eigen::Vector2d& q) { return p.x() * q.y() - q.x() * p.y(); }

// Twice the signed area of the polygon whose k-th vertex is at(k) (anything with .x() and .y()), k = 0..n-1.
template <class VertexAt>
double twice_signed_area(std::size_t n, VertexAt&& at) {
  double a2 = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    a2 += shoelace_term(at(k), at((k + 1) % n));
  }
  return a2;
}

// Signed area of the polygon of the columns ring[0..] of x (ring: node indices in order).
inline double signed_area(const Eigen::Matrix2Xd& x, const std::vector<int>& ring) {
  return 0.5 * twice_signed_area(ring.size(), [&](std::size_t k) { return x.col(ring[k]); });
}

}  // namespace vasotone
