#pragma once
// A small law written in the tests, independent of offline/materials: compressible neo-Hookean plus
// one fibre family along e_theta with reference stretch lambda_a (so the local basis and the state
// both matter):
//   W = mu/2 (I1 - 3) - mu ln J + k/2 (I4e - 1)^2,   I4e = e_theta . C e_theta / lambda_a^2,
//   P = mu (F - F^-T) + 2 k (I4e - 1) / lambda_a^2 (F a) (x) a,
//   A_iJkL = mu d_ik d_JL + mu H_iL H_kJ + 4 k / lambda_a^4 (Fa)_i a_J (Fa)_k a_L
//            + 2 k (I4e - 1) / lambda_a^2 d_ik a_J a_L,            H = F^-T.
#include <cmath>

#include "offline/materials/material.h"

namespace vasotone::offline::testing {

struct TestLaw final : Material {
  double mu = 10e3, k = 20e3;
  TestLaw(double mu_, double k_) : mu(mu_), k(k_) {}
  MaterialResponse evaluate(const Mat3& F, const LocalBasis& b, const InelasticState& s) const override {
    MaterialResponse r;
    const double J = F.determinant();
    const Mat3 H = F.inverse().transpose();
    const Vec3& a = b.e_theta;
    const Vec3 Fa = F * a;
    const double la2 = s.lambda_a * s.lambda_a;
    const double I4e = Fa.squaredNorm() / la2;
    r.W = 0.5 * mu * ((F.transpose() * F).trace() - 3.0) - mu * std::log(J) + 0.5 * k * (I4e - 1) * (I4e - 1);
    r.P = mu * (F - H) + (2.0 * k * (I4e - 1) / la2) * Fa * a.transpose();
    for (int i = 0; i < 3; ++i)
      for (int J_ = 0; J_ < 3; ++J_)
        for (int kk = 0; kk < 3; ++kk)
          for (int L = 0; L < 3; ++L) {
            double v = mu * H(i, L) * H(kk, J_) + 4.0 * k / (la2 * la2) * Fa(i) * a(J_) * Fa(kk) * a(L);
            if (i == kk) v += (J_ == L ? mu : 0.0) + 2.0 * k * (I4e - 1) / la2 * a(J_) * a(L);
            r.A(3 * i + J_, 3 * kk + L) = v;
          }
    return r;
  }
};

}  // namespace vasotone::offline::testing
