#pragma once
// Element kernels of the cross-section mechanics (deal.II step-44 style: geometry precomputed once per
// element, the law called once per Gauss point, loops q -> i -> j, scatter elsewhere).
//
// Q1P0 element, total Lagrangian, plane deformation F = [[F2D, 0], [0, lambda_z]] (Sect. 2.4.1).
// The element pressure of Eq. 5 is condensed: stationarity of p (J - 1) - p^2 / (2 kappa) integrated
// over the element with p constant gives p_e = kappa (Jbar - 1), Jbar = (1/V) int J dV (Eq. 18 per
// element), and the condensed element energy
//     Pi_e = int W(F) dV + kappa V / 2 (Jbar - 1)^2,
// whose gradient and Hessian are
//     r_e = int (P + p_e dJ/dF) : grad(dN) dV,
//     K_e = int grad(dN) : (A + p_e d2J/dF2) : grad(dN) dV + kappa / V (int dJ/dF : grad dN)(...)^T.
// Only in-plane components enter (F_33 = lambda_z is fixed): with J = lambda_z det F2D,
// dJ/dF2D = lambda_z cof F2D and d2J/dF_iJ dF_kL = lambda_z eps_ik eps_JL.
// Sign convention (once): residual = internal - external forces; Newton solves K du = -residual.
// Dof order in an element: (u_x, u_y) of local node 0, then node 1, ...
#include <array>

#include <Eigen/Dense>

#include "offline/materials/material.h"

namespace vasotone::offline {

using Vec8 = Eigen::Matrix<double, 8, 1>;
using Mat8 = Eigen::Matrix<double, 8, 8>;
using Mat24 = Eigen::Matrix<double, 2, 4>;

// Reference geometry of one element at its 2x2 Gauss points, computed once.
struct ElementGeometry {
  std::array<Mat24, 4> dNdX;        // dN_a / dX_J, row J, column a
  std::array<double, 4> JxW{};      // det(dX/dxi) * weight
  std::array<LocalBasis, 4> basis;  // reference cylindrical basis at the Gauss point (from O)
  std::array<Eigen::Vector4d, 4> N; // shape values
  double volume = 0.0;              // reference area (per unit length)
};
// X: reference node coordinates (column a = local node a). Throws SolverError if a Jacobian is <= 0.
ElementGeometry element_geometry(const Mat24& X);

struct ElementOutput {
  double energy = 0.0;  // int W dV + V [p (Jbar - 1) - p^2 / (2 kappa)]  (= Pi_e when p = kappa (Jbar - 1))
  Vec8 residual = Vec8::Zero();  // int (P + p dJ/dF) : grad(dN) dV at the element pressure p
  Vec8 G = Vec8::Zero();         // int dJ/dF : grad(dN) dV, the gradient of the current element volume
  Mat8 tangent = Mat8::Zero();   // K_uu(p) + kappa / V G G^T (K_uu: material + p d2J/dF2 part)
  double Jbar = 1.0;
  double p = 0.0;                // the element pressure used
};

// In-plane deformation gradient F2D = I + sum_a u_a (x) dN_a/dX at Gauss point q.
inline Eigen::Matrix2d element_F2D(const ElementGeometry& g, int q, const Vec8& ue) {
  Eigen::Matrix2d F = Eigen::Matrix2d::Identity();
  for (int a = 0; a < 4; ++a) F += ue.segment<2>(2 * a) * g.dNdX[q].col(a).transpose();
  return F;
}
inline Mat3 embed_F(const Eigen::Matrix2d& F2D, double lambda_z) {
  Mat3 F = Mat3::Zero();
  F.topLeftCorner<2, 2>() = F2D;
  F(2, 2) = lambda_z;
  return F;
}

// Evaluates the Q1P0 element. With element_pressure == nullptr the pressure is condensed,
// p = kappa (Jbar - 1), and (energy, residual, tangent) are Pi_e, its gradient and its Hessian. With a
// given p (the mixed Newton iteration, where p_e is an unknown updated from its linearised equation
// Delta p = kappa (Jbar - 1) - p + kappa / V G . Delta u), the residual is the u-equation at that p and
// the tangent the condensed Newton matrix. Condensing the mixed Newton step this way keeps the geometric
// stiffness p d2J/dF2 at the iterate's p instead of at kappa (Jbar - 1), whose O(kappa |du|^2) error
// after a large step would make the tangent indefinite; it is what keeps Newton fast at kappa/mu = 1e4.
// Returns false (output undefined) if det F <= 0 at a Gauss point or a non-finite value appears, so a
// line search can back off. `with_tangent` = false skips the tangent.
bool q1p0_element(const ElementGeometry& g, const Material& law, const InelasticState& state, double kappa,
                  double lambda_z, const Vec8& ue, bool with_tangent, ElementOutput& out,
                  const double* element_pressure = nullptr);

// Follower lumen pressure on one straight intima edge from node a to node b (current positions), the
// lumen on the left of a -> b (the intima loop runs counter-clockwise). The traction p n acts on the
// current surface of axial length lambda_z per unit reference length (Eq. 20), n pointing from the
// lumen into the wall; with R(v) = (v_y, -v_x):
//     f_a = f_b = lambda_z p / 2 R(x_b - x_a),
// and the (per edge non-symmetric) tangent of the residual contribution -f with respect to (x_a, x_b).
// Around a closed loop these forces are the gradient of lambda_z p * (enclosed area).
void follower_edge(const Eigen::Vector2d& xa, const Eigen::Vector2d& xb, double pressure, double lambda_z,
                   Eigen::Vector4d& force, Eigen::Matrix4d& residual_tangent);

}  // namespace vasotone::offline
