#pragma once
// Shared helpers of the material-law tests: random deformation gradients and bases, finite-difference
// stress and tangent, relative errors.
#include <functional>
#include <random>
#include <vector>

#include "offline/materials/kinematics.h"
#include "offline/materials/material.h"

namespace vasotone::offline::testing {

inline Mat3 random_matrix(std::mt19937& rng, double amplitude) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Mat3 G;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) G(i, j) = amplitude * u(rng);
  return G;
}

// Rotation from a random unit quaternion.
inline Mat3 random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q.toRotationMatrix();
}

inline Mat3 rotation_z(double t) {
  Mat3 Q;
  Q << std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t), 0, 0, 0, 1;
  return Q;
}

// Reference cylindrical basis at the polar angle t (e_z = unit z).
inline LocalBasis basis_at(double t) {
  LocalBasis b;
  b.e_r = Vec3(std::cos(t), std::sin(t), 0.0);
  b.e_theta = Vec3(-std::sin(t), std::cos(t), 0.0);
  b.e_z = Vec3::UnitZ();
  return b;
}

// Deformation gradients near I, far from I (general 3D, det F > 0.2) and of the 2D model's plane form
// [[F2D, 0], [0, lambda_z]].
inline std::vector<Mat3> sample_deformations(std::mt19937& rng, int n_each) {
  std::vector<Mat3> out;
  std::uniform_real_distribution<double> stretch(0.6, 1.6);
  for (int n = 0; n < n_each; ++n) out.push_back(Mat3::Identity() + random_matrix(rng, 0.05));
  while (static_cast<int>(out.size()) < 2 * n_each) {
    const Mat3 U = Vec3(stretch(rng), stretch(rng), stretch(rng)).asDiagonal();
    const Mat3 F = random_rotation(rng) * U * random_rotation(rng).transpose() + random_matrix(rng, 0.3);
    if (F.determinant() > 0.2) out.push_back(F);
  }
  while (static_cast<int>(out.size()) < 3 * n_each) {
    Mat3 F = Mat3::Zero();
    F.topLeftCorner<2, 2>() = Eigen::Matrix2d::Identity() + random_matrix(rng, 0.4).topLeftCorner<2, 2>();
    F(2, 2) = stretch(rng);
    if (F.determinant() > 0.2) out.push_back(F);
  }
  return out;
}

// 4th-order central differences: dW/dF (3x3) and dP/dF (9x9, the Tangent layout of material.h).
inline Mat3 fd_stress(const std::function<double(const Mat3&)>& W, const Mat3& F, double h) {
  Mat3 P;
  for (int i = 0; i < 3; ++i)
    for (int J = 0; J < 3; ++J) {
      auto at = [&](double s) {
        Mat3 G = F;
        G(i, J) += s * h;
        return W(G);
      };
      P(i, J) = (-at(2) + 8 * at(1) - 8 * at(-1) + at(-2)) / (12 * h);
    }
  return P;
}
inline Tangent fd_tangent(const std::function<Mat3(const Mat3&)>& P, const Mat3& F, double h) {
  Tangent A;
  for (int k = 0; k < 3; ++k)
    for (int L = 0; L < 3; ++L) {
      auto at = [&](double s) {
        Mat3 G = F;
        G(k, L) += s * h;
        return P(G);
      };
      const Mat3 d = (-at(2) + 8 * at(1) - 8 * at(-1) + at(-2)) / (12 * h);
      for (int i = 0; i < 3; ++i)
        for (int J = 0; J < 3; ++J) A(3 * i + J, 3 * k + L) = d(i, J);
    }
  return A;
}

template <class M>
double rel_err(const M& a, const M& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

// A(QF) expected from A(F) for a rotation Q applied on the left: A'_iJkL = Q_ia Q_kb A_aJbL.
inline Tangent rotate_tangent(const Mat3& Q, const Tangent& A) {
  Tangent out = Tangent::Zero();
  for (int i = 0; i < 3; ++i)
    for (int J = 0; J < 3; ++J)
      for (int k = 0; k < 3; ++k)
        for (int L = 0; L < 3; ++L) {
          double s = 0;
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) s += Q(i, a) * Q(k, b) * A(3 * a + J, 3 * b + L);
          out(3 * i + J, 3 * k + L) = s;
        }
  return out;
}

}  // namespace vasotone::offline::testing
