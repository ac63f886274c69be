#include "offline/fe/element.h"

#include <cmath>
#include <string>

#include "common/errors.h"
#include "offline/fe/q1.h"

namespace vasotone::offline {

ElementGeometry element_geometry(const Mat24& X) {
  ElementGeometry g;
  g.volume = 0.0;
  for (int q = 0; q < q1::n_qp; ++q) {
    const Eigen::Vector2d s = q1::gauss_point(q);
    const Eigen::Matrix<double, 2, 4> dN = q1::shape_derivatives(s);
    // Jac(I, k) = dX_I / dxi_k.
    const Eigen::Matrix2d Jac = X * dN.transpose();
    const double det = Jac.determinant();
    if (!(det > 0.0)) throw SolverError("element_geometry: non-positive Jacobian " + std::to_string(det));
    g.dNdX[q] = Jac.inverse().transpose() * dN;
    g.JxW[q] = det * q1::gauss_weight;
    g.N[q] = q1::shape(s);
    g.volume += g.JxW[q];
    // Local cylindrical basis from the vessel centre O at the Gauss point's reference position.
    const Eigen::Vector2d Xq = X * g.N[q];
    const Eigen::Vector2d er = Xq.normalized();
    g.basis[q].e_r = Vec3(er.x(), er.y(), 0.0);
    g.basis[q].e_theta = Vec3(-er.y(), er.x(), 0.0);
    g.basis[q].e_z = Vec3::UnitZ();
  }
  return g;
}

namespace {
// B(2 i + J, 2 a + i) = dN_a/dX_J: maps element dofs to the row-major in-plane gradient (F_iJ).
inline Eigen::Matrix<double, 4, 8> gradient_operator(const Mat24& dNdX) {
  Eigen::Matrix<double, 4, 8> B = Eigen::Matrix<double, 4, 8>::Zero();
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 2; ++i)
      for (int J = 0; J < 2; ++J) B(2 * i + J, 2 * a + i) = dNdX(J, a);
  return B;
}
}  // namespace

bool q1p0_element(const ElementGeometry& g, const Material& law, const InelasticState& state, double kappa,
                  double lambda_z, const Vec8& ue, bool with_tangent, ElementOutput& out,
                  const double* element_pressure) {
  // Pass 1: kinematics at the Gauss points and the element mean Jbar (for the condensed pressure).
  std::array<Eigen::Matrix2d, 4> F2;
  std::array<double, 4> J{};
  double Jint = 0.0;
  for (int q = 0; q < 4; ++q) {
    F2[q] = element_F2D(g, q, ue);
    J[q] = lambda_z * F2[q].determinant();
    if (!(J[q] > 0.0)) return false;
    Jint += J[q] * g.JxW[q];
  }
  out.Jbar = Jint / g.volume;
  out.p = element_pressure ? *element_pressure : kappa * (out.Jbar - 1.0);  // Eq. 18, element-wise
  out.energy = g.volume * (out.p * (out.Jbar - 1.0) - out.p * out.p / (2.0 * kappa));
  out.residual.setZero();
  out.G.setZero();
  if (with_tangent) out.tangent.setZero();

  // Pass 2: the law once per Gauss point.
  for (int q = 0; q < 4; ++q) {
    const Mat3 F3 = embed_F(F2[q], lambda_z);
    const MaterialResponse m = with_tangent ? law.evaluate(F3, g.basis[q], state) : law.evaluate_stress(F3, g.basis[q], state);
    if (!std::isfinite(m.W)) return false;
    const Eigen::Matrix<double, 4, 8> B = gradient_operator(g.dNdX[q]);
    const Eigen::Matrix2d& F = F2[q];
    // dJ/dF2D = lambda_z cof(F2D), row-major (F00, F01, F10, F11).
    const Eigen::Vector4d dJ = lambda_z * Eigen::Vector4d(F(1, 1), -F(1, 0), -F(0, 1), F(0, 0));
    const Eigen::Vector4d P2(m.P(0, 0), m.P(0, 1), m.P(1, 0), m.P(1, 1));
    const double w = g.JxW[q];
    out.energy += m.W * w;
    out.residual.noalias() += B.transpose() * ((P2 + out.p * dJ) * w);
    out.G.noalias() += B.transpose() * (dJ * w);
    if (with_tangent) {
      Eigen::Matrix4d A2;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) A2(r, c) = m.A(3 * (r / 2) + r % 2, 3 * (c / 2) + c % 2);
      // p_e d2J/dF2: lambda_z eps_ik eps_JL with (00,11) = (11,00) = 1, (01,10) = (10,01) = -1.
      const double s = out.p * lambda_z;
      A2(0, 3) += s;
      A2(3, 0) += s;
      A2(1, 2) -= s;
      A2(2, 1) -= s;
      out.tangent.noalias() += B.transpose() * (A2 * w) * B;
    }
  }
  if (!out.residual.allFinite()) return false;
  if (with_tangent) out.tangent.noalias() += (kappa / g.volume) * out.G * out.G.transpose();
  return true;
}

void follower_edge(const Eigen::Vector2d& xa, const Eigen::Vector2d& xb, double pressure, double lambda_z,
                   Eigen::Vector4d& force, Eigen::Matrix4d& residual_tangent) {
  const double c = 0.5 * lambda_z * pressure;
  const Eigen::Vector2d d = xb - xa;
  const Eigen::Vector2d f(c * d.y(), -c * d.x());
  force << f, f;
  // d f / d x_b = c R, d f / d x_a = -c R with R = [[0, 1], [-1, 0]]; the residual gets -f.
  Eigen::Matrix2d R;
  R << 0.0, 1.0, -1.0, 0.0;
  residual_tangent.topLeftCorner<2, 2>() = c * R;
  residual_tangent.topRightCorner<2, 2>() = -c * R;
  residual_tangent.bottomLeftCorner<2, 2>() = c * R;
  residual_tangent.bottomRightCorner<2, 2>() = -c * R;
}

}  // namespace vasotone::offline
