#pragma once
// The lumen law A(p) of an active segment, and the segment laws that use it: Eq. 1 (R, C) and Eq. 3 (wall
// shear stress). All SI: a, d in m^2, c in Pa, p in Pa.
//
// Two laws (surrogate.law, docs/model.md "Pressure-area law"):
//   "eq27":  the paper's sigmoid A(p) = a / (1 + exp(-b (p/c - 1))) + d, least-squares fitted to the FE sweep;
//   "pchip": the monotone piecewise-cubic Hermite interpolant (Fritsch-Butland slopes, common/pchip.h) of the
//            FE sweep points themselves: exact at the points, monotone, C^1, so C = l dA/dp is continuous.
// The Eq. 27 coefficients are always present (a user-facing output); `pchip` is set when the runtime law is
// the interpolant. [p_lo, p_hi] is the pressure range the law was built on (the sweep); outside it both laws
// extrapolate (PCHIP linearly with its end slope), which the scenario runner refuses or reports
// (surrogate.out_of_range), never silently.
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "common/choices.h"

#include "common/units.h"

namespace vasotone {

// Monotone cubic Hermite A(p) through (p_k, A_k): p strictly increasing, A non-decreasing. Nodes, values and
// slopes live in one array (one allocation: the table path builds a law per query).
class PchipArea {
  struct Token {};

 public:
  // InputError (naming `what`) unless p is strictly increasing with >= 2 finite points and A finite and
  // non-decreasing.
  static std::shared_ptr<const PchipArea> make(const std::vector<double>& p, const std::vector<double>& A,
                                               const char* what);
  explicit PchipArea(Token) {}
  // A, dA/dp and d2A/dp2 at x (linear extrapolation with the end slope outside [p_0, p_n]).
  void evaluate(double x, double& A, double& dA, double& d2A) const;
  int size() const { return n_; }
  std::vector<double> pressures() const { return {v_.begin(), v_.begin() + n_}; }
  std::vector<double> areas() const { return {v_.begin() + n_, v_.begin() + 2 * n_}; }
  std::vector<double> slopes() const { return {v_.begin() + 2 * n_, v_.end()}; }

 private:
  int n_ = 0;
  std::vector<double> v_;  // p (n_), A (n_), dA/dp (n_)
  // The interval of the last evaluation: successive calls of a time integration fall in the same one. A hint
  // only (relaxed atomic: a law may be shared between threads); the interval found is the same either way.
  mutable std::atomic<int> hint_{0};
};

// The Eq. 27 coefficients, the one value type for them (SI: a, d in m^2, b dimensionless, c in Pa):
//   A(p) = a / (1 + exp(-b (p/c - 1))) + d.
// Two other layouts exist only at the boundaries, through the named conversions below:
//   the slope form (a, b, s = b/c, d) that the table's coefficient lines store (/surrogate/coefficients) and the
//     runtime interpolates componentwise (runtime/local/table_interpolator.h: near b -> 0, c -> 0 only s stays smooth);
//   the array (a, b, c, d) of a table point's /points/fit row (common/table/table_io.cpp, offline/tables/checkpoint.cpp).
struct Eq27 {
  double a = 0, b = 0, c = 1, d = 0;

  using SlopeForm = std::array<double, 4>;  // (a, b, s = b/c, d)
  using Array = std::array<double, 4>;      // (a, b, c, d)
  // Smallest b and s from_slope_form keeps (interpolated b, s can round to <= 0 near the c > 0 bound).
  static constexpr double kMinB = 1e-12, kMinS = 1e-300;

  static Eq27 from_array(const Array& v) { return {v[0], v[1], v[2], v[3]}; }
  Array to_array() const { return {a, b, c, d}; }
  SlopeForm to_slope_form() const { return {a, b, b / c, d}; }
  // The coefficients of an (interpolated) slope form: b and s clamped to kMinB, kMinS, then c = b / s > 0.
  static Eq27 from_slope_form(const SlopeForm& f) {
    const double b = std::max(f[1], kMinB), s = std::max(f[2], kMinS);
    return {f[0], b, b / s, f[3]};
  }
  // Table 4's row at lambda_a = 0.75 (a, d in cm^2, c in mmHg in the paper).
  static Eq27 table4_basal() { return from_paper_units(1.749, 1.669, 73.509, 0.273); }
  static Eq27 from_paper_units(double a_cm2, double b, double c_mmHg, double d_cm2) {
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

// The runtime lumen law of a segment: the Eq. 27 coefficients (always present: a user-facing output), the PCHIP
// interpolant of the sweep when surrogate.law = "pchip", and the pressure range the law was built on. It holds its
// Eq27 (coefficients) and answers with the runtime law; the Eq. 27 area alone is eq27_area.
struct Surrogate {
  Eq27 coefficients;                       // Eq. 27, SI (a, d in m^2, c in Pa)
  std::shared_ptr<const PchipArea> pchip;  // the runtime law when set ("pchip"), else Eq. 27
  double p_lo = 0.0, p_hi = std::numeric_limits<double>::infinity();  // range the law was built on, Pa
  const char* law_name() const { return to_string(pchip ? SurrogateLaw::Pchip : SurrogateLaw::Eq27); }

  Surrogate() = default;
  explicit Surrogate(const Eq27& e) : coefficients(e) {}

  static Surrogate table4_basal() { return Surrogate(Eq27::table4_basal()); }
  static Surrogate from_paper_units(double a_cm2, double b, double c_mmHg, double d_cm2) {
    return Surrogate(Eq27::from_paper_units(a_cm2, b, c_mmHg, d_cm2));
  }
  static Surrogate eq27(double a, double b, double c, double d) { return Surrogate(Eq27{a, b, c, d}); }  // SI
  double area(double p) const { return pchip ? pchip_eval(p, 0) : coefficients.area(p); }
  double darea_dp(double p) const { return pchip ? pchip_eval(p, 1) : coefficients.darea_dp(p); }
  // A(p) and dA/dp with one exponential (the network's inner loop).
  void area_and_slope(double p, double& A, double& dA) const {
    if (pchip) {
      double d2;
      pchip->evaluate(p, A, dA, d2);
      return;
    }
    coefficients.area_and_slope(p, A, dA);
  }
  double d2area_dp2(double p) const { return pchip ? pchip_eval(p, 2) : coefficients.d2area_dp2(p); }
  // The Eq. 27 area alone (whatever the runtime law).
  double eq27_area(double p) const { return coefficients.area(p); }

 private:
  double pchip_eval(double p, int order) const {
    double A, dA, d2A;
    pchip->evaluate(p, A, dA, d2A);
    return order == 0 ? A : order == 1 ? dA : d2A;
  }
};

// The runtime law of a sweep (p_k, A_k) whose Eq. 27 fit is `fit`: the fit, with the PCHIP interpolant of the
// points when law is SurrogateLaw::Pchip, and the range [p_0, p_n] either way. InputError naming `what` on bad
// points.
Surrogate make_area_law(const Surrogate& fit, const std::vector<double>& p, const std::vector<double>& A,
                        SurrogateLaw law, const char* what);

// Eq. 1 with rho_b K_R = 8 pi mu_b (docs/model.md §1): R = 8 pi mu l / A^2, C = l dA/dp.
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
