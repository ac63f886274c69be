#pragma once
// Kinematic building blocks shared by the constitutive laws (paper Eq. 5-16). Everything is fixed-size,
// closed-form and allocation-free: the laws are called ~4 x 1500 x 50 times per pressure sweep.
//
// Index convention (material.h): A(3*i + J, 3*k + L) = d P_iJ / d F_kL, i.e. a 3x3 matrix M is
// flattened row-major, v(3*i + J) = M(i, J).
#include <cassert>
#include <cmath>

#include "offline/materials/material.h"

namespace vasotone::offline {

using Vec9 = Eigen::Matrix<double, 9, 1>;

// Row-major flattening of a 3x3 matrix, matching the Tangent layout.
inline Vec9 flatten(const Mat3& M) {
  Vec9 v;
  for (int i = 0; i < 3; ++i)
    for (int J = 0; J < 3; ++J) v(3 * i + J) = M(i, J);
  return v;
}

// Quantities of F used by several laws at one point, computed once per evaluation.
struct Kinematics {
  Mat3 F;
  Mat3 C;        // right Cauchy-Green tensor F^T F
  double J;      // det F
  Mat3 F_invT;   // F^{-T}
  double I1;     // tr C
  double J_m23;  // J^{-2/3}

  explicit Kinematics(const Mat3& F_in) : F(F_in) {
    C = F.transpose() * F;
    J = F.determinant();
    assert(J > 0.0 && "Kinematics: det F must be > 0");
    F_invT = F.inverse().transpose();
    I1 = C.trace();
    const double cbrtJ = std::cbrt(J);
    J_m23 = 1.0 / (cbrtJ * cbrtJ);
  }
  // Isochoric first invariant Ibar1 = J^{-2/3} tr C (paper, text before Eq. 6).
  double Ibar1() const { return J_m23 * I1; }
};

// Adds the stress and tangent of an energy psi(Ibar1) with psi1 = dpsi/dIbar1, psi11 = d2psi/dIbar1^2:
//   dIbar1/dF = D = J^{-2/3} (2 F - 2/3 I1 F^{-T}),
//   d2Ibar1/dF_iJ dF_kL = J^{-2/3} [ 2 d_ik d_JL - 4/3 (F_iJ H_kL + H_iJ F_kL) + 4/9 I1 H_iJ H_kL
//                                    + 2/3 I1 H_iL H_kJ ],   H = F^{-T},
// using dJ/dF = J H and dH_iJ/dF_kL = -H_iL H_kJ.
inline Mat3 isochoric_I1_gradient(const Kinematics& k) { return k.J_m23 * (2.0 * k.F - (2.0 / 3.0) * k.I1 * k.F_invT); }
// The stress part of add_isochoric_I1 alone (the same arithmetic).
inline void add_isochoric_I1_stress(const Kinematics& k, double psi1, Mat3& P) { P += psi1 * isochoric_I1_gradient(k); }
inline void add_isochoric_I1(const Kinematics& k, double psi1, double psi11, Mat3& P, Tangent& A) {
  const Mat3& F = k.F;
  const Mat3& H = k.F_invT;
  const double s = k.J_m23;
  const Mat3 D = isochoric_I1_gradient(k);
  P += psi1 * D;
  const double c_FH = -psi1 * s * (4.0 / 3.0);
  const double c_HH = psi1 * s * (4.0 / 9.0) * k.I1;
  const double c_HHt = psi1 * s * (2.0 / 3.0) * k.I1;
  const double c_id = psi1 * s * 2.0;
  // Rank-one and block updates on the flattened tensors (vectorised by Eigen, no temporaries on the heap).
  Eigen::Matrix<double, 9, 3> U, V;
  U.col(0) = flatten(F);
  U.col(1) = flatten(H);
  U.col(2) = flatten(D);
  V.col(0) = c_FH * U.col(1);
  V.col(1) = c_FH * U.col(0) + c_HH * U.col(1);
  V.col(2) = psi11 * U.col(2);
  A.noalias() += U.lazyProduct(V.transpose());
  A.diagonal().array() += c_id;
  // H_iL H_kJ: block (i, k) of A, indexed (J, L), is the outer product H.row(k)^T H.row(i).
  for (int i = 0; i < 3; ++i)
    for (int kk = 0; kk < 3; ++kk)
      A.block<3, 3>(3 * i, 3 * kk).noalias() += (c_HHt * H.row(kk).transpose()) * H.row(i);
}

// Adds the stress and tangent of an energy psi(I) of the fibre invariant I = a . C a (full, not
// isochoric C), with psi1 = dpsi/dI, psi11 = d2psi/dI^2:
//   dI/dF = 2 (F a) (x) a,   d2I/dF_iJ dF_kL = 2 d_ik a_J a_L.
inline void add_fibre(const Kinematics& k, const Vec3& a, double psi1, double psi11, Mat3& P, Tangent& A) {
  const Vec3 Fa = k.F * a;
  const Mat3 dI = Fa * a.transpose();  // half of dI/dF
  P += (2.0 * psi1) * dI;
  const Vec9 v = flatten(dI);
  A.noalias() += v.lazyProduct((4.0 * psi11 * v).transpose());
  const Mat3 aa = (2.0 * psi1) * (a * a.transpose());
  for (int i = 0; i < 3; ++i) A.block<3, 3>(3 * i, 3 * i) += aa;
}

// Value and first two derivatives of a scalar energy with respect to one invariant.
struct InvariantTerms {
  double W = 0.0, d1 = 0.0, d2 = 0.0;
};

// Fibre terms of a composite law, summed before they touch the tangent: the block-diagonal parts
// 2 psi1 d_ik a_J a_L of all fibres become one 3x3 matrix, the rank-one parts one 9x3 product.
class FibreSum {
 public:
  static constexpr int kMax = 3;  // two collagen families + the SMC direction
  FibreSum() {
    U_.setZero();
    w_.setZero();
  }
  void add(const Kinematics& k, const Vec3& a, double psi1, double psi11, Mat3& P) {
    assert(n_ < kMax);
    const Mat3 dI = (k.F * a) * a.transpose();  // half of dI/dF
    P += (2.0 * psi1) * dI;
    U_.col(n_) = flatten(dI);
    w_(n_) = 4.0 * psi11;
    M_ += (2.0 * psi1) * (a * a.transpose());
    ++n_;
  }
  void add_tangent(Tangent& A) const {
    if (n_ == 0) return;
    // lazyProduct: coefficient-based product (Eigen would otherwise take its GEMM path here).
    const Eigen::Matrix<double, 9, kMax> Uw = U_ * w_.asDiagonal();
    A.noalias() += Uw.lazyProduct(U_.transpose());
    for (int i = 0; i < 3; ++i) A.block<3, 3>(3 * i, 3 * i) += M_;
  }

 private:
  Eigen::Matrix<double, 9, kMax> U_;
  Eigen::Matrix<double, kMax, 1> w_;
  Mat3 M_ = Mat3::Zero();
  int n_ = 0;
};

// Numerically safe softplus log(1 + exp(x)): never overflows, keeps full precision for x << 0.
inline double softplus(double x) {
  return x > 0.0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x));
}

// Volumetric helpers for the mixed (displacement / element pressure) formulation of Eq. 5, 18: the
// element adds p (J - 1) - p^2 / (2 kappa), hence p dJ/dF to the stress and p d2J/dF2 to the tangent.
struct Volumetric {
  double J;    // det F
  Mat3 dJ;     // dJ/dF = J F^{-T}
  Tangent d2J; // d(J F^{-T})_iJ / dF_kL = J (H_iJ H_kL - H_iL H_kJ)

  explicit Volumetric(const Mat3& F) {
    J = F.determinant();
    assert(J > 0.0 && "Volumetric: det F must be > 0");
    const Mat3 H = F.inverse().transpose();
    dJ = J * H;
    for (int i = 0; i < 3; ++i)
      for (int I = 0; I < 3; ++I)
        for (int kk = 0; kk < 3; ++kk)
          for (int L = 0; L < 3; ++L) d2J(3 * i + I, 3 * kk + L) = J * (H(i, I) * H(kk, L) - H(i, L) * H(kk, I));
  }
};

}  // namespace vasotone::offline
