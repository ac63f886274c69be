#pragma once
// Eq. 27 surrogate A(p) and the segment laws that use it: Eq. 1 (R, C) and Eq. 3 (wall shear stress).
// All SI: a, d in m^2, c in Pa, p in Pa.
#include <cmath>

#include "common/units.h"

namespace vasotone {

struct Surrogate {
  double a = 0, b = 0, c = 1, d = 0;  // Eq. 27

  // Table 4's row at lambda_a = 0.75 (a, d in cm^2, c in mmHg in the paper).
  static Surrogate table4_basal() { return from_paper_units(1.749, 1.669, 73.509, 0.273); }
  static Surrogate from_paper_units(double a_cm2, double b, double c_mmHg, double d_cm2) {
    return {a_cm2 * units::cm2, b, c_mmHg * units::mmHg, d_cm2 * units::cm2};
  }
  double area(double p) const { return a / (1.0 + std::exp(-b * (p / c - 1.0))) + d; }
  double darea_dp(double p) const {
    const double e = std::exp(-b * (p / c - 1.0));
    return a * e * (b / c) / ((1.0 + e) * (1.0 + e));
  }
  // A(p) and dA/dp with one exponential (the network's inner loop).
  void area_and_slope(double p, double& A, double& dA) const {
    const double e = std::exp(-b * (p / c - 1.0));
    const double inv = 1.0 / (1.0 + e);
    A = a * inv + d;
    dA = a * e * (b / c) * inv * inv;
  }
  double d2area_dp2(double p) const {
    const double s = b / c, e = std::exp(-b * (p / c - 1.0));
    return a * s * s * e * (e - 1.0) / ((1.0 + e) * (1.0 + e) * (1.0 + e));
  }
};

// Eq. 1 with rho_b K_R = 8 pi mu_b (MODEL.md §1): R = 8 pi mu l / A^2, C = l dA/dp.
inline double segment_resistance(double mu, double length, double area) {
  return 8.0 * units::pi * mu * length / (area * area);
}
inline double segment_compliance(double length, double darea_dp) { return length * darea_dp; }
// Eq. 3: Poiseuille wall shear stress with r = sqrt(A/pi).
inline double wall_shear_stress(double mu, double q, double area) {
  const double r = std::sqrt(area / units::pi);
  return 4.0 * mu * q / (units::pi * r * r * r);
}

}  // namespace vasotone
