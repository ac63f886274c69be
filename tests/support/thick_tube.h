#pragma once
// Semi-analytical reference for the arterial cross-section: an incompressible, circular, multi-layer
// thick-walled tube under plane strain with a fixed axial stretch lambda_z (paper Sect. 2.4.1: null
// axial-circumferential and axial-radial shear, constant axial pre-stretch). Header-only, used by the
// verification tests of the FE model; its own tests are in tests/verification/tube_reference/.
//
// Derivation (cylindrical coordinates; R reference, r current radius):
//  * Incompressibility, lambda_r lambda_theta lambda_z = 1 with lambda_r = dr/dR, lambda_theta = r/R,
//    gives r dr = R dR / lambda_z, hence r(R)^2 = r_i^2 + (R^2 - R_i^2) / lambda_z.
//  * F = diag(lambda_r, lambda_theta, lambda_z) in (e_r, e_theta, e_z), lambda_r = 1/(lambda_theta lambda_z).
//  * Cauchy stress of an incompressible solid: sigma_aa = lambda_a dW/dlambda_a - q (no sum). With the
//    reduced energy W^(lambda_theta) = W(1/(lambda_theta lambda_z), lambda_theta, lambda_z):
//      dW^/dlambda_theta = W_theta - W_r lambda_r / lambda_theta, so
//      sigma_thth - sigma_rr = lambda_theta W_theta - lambda_r W_r = lambda_theta dW^/dlambda_theta.
//  * Radial equilibrium d sigma_rr/dr + (sigma_rr - sigma_thth)/r = 0 with sigma_rr(r_i) = -p,
//    sigma_rr(r_o) = 0 (Eq. 20: lumen pressure, traction-free outer wall, continuous traction between
//    layers), integrated over r and changed to R with dr = R dR/(lambda_z r) and lambda_theta R = r:
//      p = int_{r_i}^{r_o} (sigma_thth - sigma_rr) dr / r = int_{R_i}^{R_o} W^'(lambda_theta(R)) / (lambda_z r(R)) dR.
//  * sigma_rr(R) = -p + int_{R_i}^{R} (same integrand); sigma_thth = sigma_rr + lambda_theta W^';
//    sigma_zz = sigma_rr + lambda_z W_z - lambda_r W_r.
// Numerics: W^' and the partials W_a by complex-step differentiation (exact to round-off, no step-size
// trade-off) of the reference's own energies below; Gauss-Legendre quadrature per layer in R, with the
// layer split where a collagen family crosses I4e = 1 (there the integrand has a kink, the Macaulay
// bracket of Eq. 11), so each piece is analytic and the quadrature converges exponentially.
// Given p, the inner radius r_i is found by scanning for a sign change and Brent's method.
//
// The energies are written here from the paper's equations, independently of offline/materials (the
// tests compare the two): on J = 1, Ibar1 = I1, so elastin is mu/2 (I1 - 3); collagen I4 = a.C a with
// a = cos(phi) e_theta +- sin(phi) e_z is cos^2 lambda_theta^2 + sin^2 lambda_z^2 for both families.
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "common/errors.h"
#include "common/parameters.h"
#include "common/tone_maps.h"

namespace vasotone::testref {

using cplx = std::complex<double>;

// One homogeneous layer R_in <= R <= R_out of the tube and its (uniform) inelastic state.
struct TubeLayer {
  double R_in = 0.0, R_out = 0.0;  // reference radii, m
  double mu = 0.0;                 // elastin shear modulus (Eq. 11), Pa
  double k1 = 0.0, k2 = 1.0;       // collagen, corrected Eq. 11 (docs/model.md §1)
  double angle = 0.0;              // collagen helix angle from e_theta, rad (Eq. 6)
  double lambda_s = 1.0;           // collagen inelastic straightening (Eq. 8, 26)
  bool smc = false;                // SMC active strain along e_theta (Eq. 12-16)
  double C_smc = 0.0, P_max = 0.0, lambda_a = 1.0;
  double yeoh_c1 = 0.0, yeoh_c2 = 0.0, yeoh_c3 = 0.0;  // calcified tissue

  // Strain energy per reference volume for F = diag(lr, lt, lz); T = double or complex (complex step).
  template <class T>
  T energy(const T& lr, const T& lt, const T& lz) const {
    const T I1 = lr * lr + lt * lt + lz * lz;
    T W = 0.5 * mu * (I1 - 3.0);
    if (k1 > 0.0) {
      const double c = std::cos(angle), s = std::sin(angle);
      const T E = (c * c * lt * lt + s * s * lz * lz) / (lambda_s * lambda_s) - 1.0;
      if (std::real(E) > 0.0) W += 2.0 * (k1 / (2.0 * k2)) * (std::exp(k2 * E * E) - 1.0);  // two families
    }
    if (smc) {
      const T le = lt / lambda_a;  // e_theta . C e_theta = lt^2 (Eq. 15)
      const T x = (2.0 * C_smc / P_max) * (le - 1.0);
      const T sp = std::real(x) > 0.0 ? x + std::log(1.0 + std::exp(-x)) : std::log(1.0 + std::exp(x));
      W += P_max / C_smc * (P_max * sp - C_smc * le);  // Eq. 16
    }
    if (yeoh_c1 != 0.0 || yeoh_c2 != 0.0 || yeoh_c3 != 0.0) {
      const T x = I1 - 3.0;
      W += x * (yeoh_c1 + x * (yeoh_c2 + x * yeoh_c3));
    }
    return W;
  }

  // lambda_theta at which the collagen families cross I4e = 1 for this lambda_z (none: empty).
  std::vector<double> kinks(double lambda_z) const {
    std::vector<double> out;
    const double c = std::cos(angle), s = std::sin(angle);
    if (k1 > 0.0 && c > 1e-12) {
      const double l2 = (lambda_s * lambda_s - s * s * lambda_z * lambda_z) / (c * c);
      if (l2 > 0.0) out.push_back(std::sqrt(l2));
    }
    return out;
  }
};

// Layers from the config structs. A layer with smc = true takes lambda_a and the collagen lambda_s of
// Eq. 26 (lambda_s = 1 + xi_c (lambda_a - 1)); without SMC the layer is passive, lambda_s = 1
// (paper, after Eq. 18), exactly as offline::TissueMaterial::layer does.
inline TubeLayer tube_layer(const LayerParams& p, double R_in, double R_out, double lambda_a, double xi_c) {
  TubeLayer l;
  l.R_in = R_in;
  l.R_out = R_out;
  l.mu = p.elastin_shear_modulus;
  l.k1 = p.collagen_k1;
  l.k2 = p.collagen_k2;
  l.angle = p.collagen_angle;
  l.smc = p.smc;
  if (p.smc) {
    l.C_smc = p.smc_stiffness;
    l.P_max = p.smc_max_stress;
    l.lambda_a = lambda_a;
    l.lambda_s = collagen_inelastic_stretch(xi_c, lambda_a);
  }
  return l;
}
inline TubeLayer tube_layer(const CalcificationParams& p, double R_in, double R_out) {
  TubeLayer l;
  l.R_in = R_in;
  l.R_out = R_out;
  l.yeoh_c1 = p.yeoh_c1;
  l.yeoh_c2 = p.yeoh_c2;
  l.yeoh_c3 = p.yeoh_c3;
  return l;
}

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n, to round-off).
struct GaussLegendre {
  std::vector<double> x, w;
  explicit GaussLegendre(int n) : x(n), w(n) {
    const double pi = 3.14159265358979323846;
    for (int i = 0; i < n; ++i) {
      double z = std::cos(pi * (i + 0.75) / (n + 0.5)), dp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = 0.0;
        for (int k = 1; k <= n; ++k) {
          const double p2 = p1;
          p1 = p0;
          p0 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p2) / k;
        }
        dp = n * (z * p0 - p1) / (z * z - 1.0);
        const double dz = p0 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[i] = z;
      w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
  }
};

class ThickTube {
 public:
  struct Solution {
    double pressure;  // Pa, the target
    double r_i, r_o;  // current radii, m
    double area;      // lumen area pi r_i^2, m^2
    double residual;  // |p(r_i) - target|, Pa
  };
  struct Point {
    double R, r, lambda_theta;
    double sigma_rr, sigma_tt, sigma_zz;  // Cauchy, Pa
  };

  // Layers must be contiguous and ordered from the lumen outwards.
  ThickTube(std::vector<TubeLayer> layers, double lambda_z, int gauss_points = 24)
      : layers_(std::move(layers)), lambda_z_(lambda_z), gauss_(gauss_points) {
    if (layers_.empty()) throw InputError("thick tube: no layers");
    if (!(lambda_z_ > 0.0)) throw InputError("thick tube: lambda_z must be > 0");
    if (gauss_points < 1) throw InputError("thick tube: need at least one Gauss point");
    for (size_t k = 0; k < layers_.size(); ++k) {
      if (!(layers_[k].R_out > layers_[k].R_in && layers_[k].R_in > 0.0))
        throw InputError("thick tube: layer " + std::to_string(k) + " needs 0 < R_in < R_out");
      if (k > 0 && std::abs(layers_[k].R_in - layers_[k - 1].R_out) > 1e-12 * layers_[k].R_in)
        throw InputError("thick tube: layer " + std::to_string(k) + " does not start where the previous ends");
    }
  }

  // Media (+ SMC at uniform lambda_a) and adventitia with the mean radii of the parameters' geometry.
  static ThickTube from_parameters(const Parameters& p, double lambda_a, int gauss_points = 24) {
    const double Ri = p.geometry.inner_radius, Rm = Ri + p.geometry.intima_media_thickness;
    const double Ro = Rm + p.geometry.adventitia_thickness;
    return ThickTube({tube_layer(p.media, Ri, Rm, lambda_a, p.tone.xi_c),
                      tube_layer(p.adventitia, Rm, Ro, lambda_a, p.tone.xi_c)},
                     p.geometry.axial_stretch, gauss_points);
  }

  double lambda_z() const { return lambda_z_; }
  double R_i() const { return layers_.front().R_in; }
  double R_o() const { return layers_.back().R_out; }
  const std::vector<TubeLayer>& layers() const { return layers_; }

  // Current radius of the material circle R when the lumen radius is r_i.
  double r_of_R(double r_i, double R) const {
    return std::sqrt(r_i * r_i + (R * R - R_i() * R_i()) / lambda_z_);
  }

  // dW^/dlambda_theta of a layer, complex step on W^(lambda_theta) = W(1/(lt lz), lt, lz).
  double dW_dlambda_theta(const TubeLayer& l, double lt) const {
    const double h = 1e-30 * lt;
    const cplx t(lt, h);
    return std::imag(l.energy<cplx>(1.0 / (t * lambda_z_), t, cplx(lambda_z_))) / h;
  }
  // Partial derivative W_a = dW/dlambda_a (a = 0: r, 1: theta, 2: z) at independent stretches.
  static double partial(const TubeLayer& l, const double lam[3], int a) {
    const double h = 1e-30 * lam[a];
    cplx c[3] = {lam[0], lam[1], lam[2]};
    c[a] += cplx(0.0, h);
    return std::imag(l.energy<cplx>(c[0], c[1], c[2])) / h;
  }

  // Lumen pressure that holds the tube at inner radius r_i (Pa).
  double pressure(double r_i) const { return integral(r_i, R_i(), R_o()); }

  // Inner radius for a lumen pressure p: bracket by geometric scanning from the isotropic stress-free
  // radius R_i / sqrt(lambda_z), then Brent. Throws SolverError if no bracket exists (e.g. p above a
  // limit point of a softening tube).
  Solution solve(double p) const {
    auto f = [&](double r) { return pressure(r) - p; };
    double a = R_i() / std::sqrt(lambda_z_), fa = f(a);
    double b = a, fb = fa;
    const double step = 1.05;
    for (int k = 0; fa * fb > 0.0; ++k) {
      if (k > 400)
        throw SolverError("thick tube: no inner radius found for p = " + std::to_string(p) +
                          " Pa (no sign change of p(r_i) - p between " + std::to_string(std::min(a, b)) +
                          " and " + std::to_string(std::max(a, b)) + " m)");
      a = b;
      fa = fb;
      b = fb > 0.0 ? b / step : b * step;
      fb = f(b);
    }
    const double r = brent(f, a, fa, b, fb, 1e-15 * R_i());
    return {p, r, r_of_R(r, R_o()), 3.14159265358979323846 * r * r, std::abs(f(r))};
  }

  // Stresses at reference radii Rs (each in [R_i, R_o]) for the lumen radius r_i. At a layer interface
  // sigma_thth and sigma_zz jump; there the inner layer's values are returned (sigma_rr is continuous).
  std::vector<Point> profile(double r_i, const std::vector<double>& Rs) const {
    const double p = pressure(r_i);
    std::vector<Point> out;
    for (double R : Rs) {
      const TubeLayer& l = layer_at(R);
      const double r = r_of_R(r_i, R), lt = r / R;
      const double lam[3] = {1.0 / (lt * lambda_z_), lt, lambda_z_};
      Point q;
      q.R = R;
      q.r = r;
      q.lambda_theta = lt;
      q.sigma_rr = -p + integral(r_i, R_i(), R);
      q.sigma_tt = q.sigma_rr + lt * dW_dlambda_theta(l, lt);
      q.sigma_zz = q.sigma_rr + lambda_z_ * partial(l, lam, 2) - lam[0] * partial(l, lam, 0);
      out.push_back(q);
    }
    return out;
  }

  // int_{r_i}^{r_o} sigma_thth dr, which equilibrium of half the ring requires to equal p r_i.
  double hoop_force(double r_i) const {
    double sum = 0.0;
    for_each_piece(r_i, R_i(), R_o(), [&](const TubeLayer&, double R0, double R1) {
      const double c = 0.5 * (R0 + R1), h = 0.5 * (R1 - R0);
      std::vector<double> Rs(gauss_.x.size());
      for (size_t g = 0; g < Rs.size(); ++g) Rs[g] = c + h * gauss_.x[g];
      const std::vector<Point> pts = profile(r_i, Rs);
      for (size_t g = 0; g < Rs.size(); ++g) sum += h * gauss_.w[g] * pts[g].sigma_tt * Rs[g] / (lambda_z_ * pts[g].r);
    });
    return sum;
  }

 private:
  const TubeLayer& layer_at(double R) const {
    for (const TubeLayer& l : layers_)
      if (R <= l.R_out) return l;
    return layers_.back();
  }

  // Splits [Ra, Rb] at layer interfaces and collagen kinks; calls fn(layer, R0, R1) for each piece.
  template <class Fn>
  void for_each_piece(double r_i, double Ra, double Rb, Fn fn) const {
    // lambda_theta^2 = 1/lambda_z + K / R^2 with K = r_i^2 - R_i^2 / lambda_z (from r(R) above).
    const double K = r_i * r_i - R_i() * R_i() / lambda_z_;
    for (const TubeLayer& l : layers_) {
      const double lo = std::max(Ra, l.R_in), hi = std::min(Rb, l.R_out);
      if (!(hi > lo)) continue;
      std::vector<double> cuts{lo};
      for (double lt : l.kinks(lambda_z_)) {
        const double d = lt * lt - 1.0 / lambda_z_;
        if (d == 0.0 || K / d <= 0.0) continue;
        const double R = std::sqrt(K / d);
        if (R > lo && R < hi) cuts.push_back(R);
      }
      cuts.push_back(hi);
      std::sort(cuts.begin(), cuts.end());
      for (size_t k = 0; k + 1 < cuts.size(); ++k) fn(l, cuts[k], cuts[k + 1]);
    }
  }

  // int_{Ra}^{Rb} W^'(lambda_theta(R)) / (lambda_z r(R)) dR.
  double integral(double r_i, double Ra, double Rb) const {
    double sum = 0.0;
    for_each_piece(r_i, Ra, Rb, [&](const TubeLayer& l, double R0, double R1) {
      const double c = 0.5 * (R0 + R1), h = 0.5 * (R1 - R0);
      for (size_t g = 0; g < gauss_.x.size(); ++g) {
        const double R = c + h * gauss_.x[g];
        const double r = r_of_R(r_i, R);
        sum += h * gauss_.w[g] * dW_dlambda_theta(l, r / R) / (lambda_z_ * r);
      }
    });
    return sum;
  }

  // Brent's method on a bracket [a, b] with f(a) f(b) <= 0 (Brent 1973, "zero").
  template <class Fn>
  static double brent(Fn f, double a, double fa, double b, double fb, double tol) {
    if (fa == 0.0) return a;
    if (fb == 0.0) return b;
    double c = a, fc = fa, d = b - a, e = d;
    for (int it = 0; it < 200; ++it) {
      if ((fb > 0) == (fc > 0)) {
        c = a;
        fc = fa;
        d = e = b - a;
      }
      if (std::abs(fc) < std::abs(fb)) {
        a = b;
        b = c;
        c = a;
        fa = fb;
        fb = fc;
        fc = fa;
      }
      const double t = 2.0 * std::numeric_limits<double>::epsilon() * std::abs(b) + 0.5 * tol;
      const double m = 0.5 * (c - b);
      if (std::abs(m) <= t || fb == 0.0) return b;
      if (std::abs(e) >= t && std::abs(fa) > std::abs(fb)) {
        double s = fb / fa, pp, q;
        if (a == c) {
          pp = 2.0 * m * s;
          q = 1.0 - s;
        } else {
          const double qq = fa / fc, r = fb / fc;
          pp = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
          q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
        }
        if (pp > 0) q = -q;
        else pp = -pp;
        if (2.0 * pp < std::min(3.0 * m * q - std::abs(t * q), std::abs(e * q))) {
          e = d;
          d = pp / q;
        } else {
          d = m;
          e = m;
        }
      } else {
        d = m;
        e = m;
      }
      a = b;
      fa = fb;
      b += std::abs(d) > t ? d : (m > 0 ? t : -t);
      fb = f(b);
    }
    throw SolverError("thick tube: Brent's method did not converge in 200 iterations");
  }

  std::vector<TubeLayer> layers_;
  double lambda_z_;
  GaussLegendre gauss_;
};

}  // namespace vasotone::testref
