// Constrained least-squares fit of the Eq. 27 surrogate A(p) = a / (1 + exp(-b (p/c - 1))) + d.
//
// Method (why): for fixed (b, c) the model is linear in (a, d), so those two are eliminated exactly by
// a 2x2 linear least-squares solve (variable projection); NLopt's BOBYQA then minimises the projected
// residual over the two nonlinear parameters, from a grid of starts (the problem has several local
// minima and, for a relaxed wall, a nearly degenerate optimum: Table 4's lambda_a = 1.3 row has
// b = 0.013, c = 0.748 mmHg, i.e. a sigmoid whose centre sits at p ~ 0).
// Parametrisation: b (p/c - 1) = k p - b with the slope k = b/c. The curve is invariant under
// (a, b, c, d) -> (-a, -b, c, d + a), so b > 0 is no restriction; then c > 0 <=> k > 0. Both are
// optimised as logarithms inside bounds, which enforces c = b/k > 0 strictly (Sect. 2.3: "enforcing
// c > 0"). Scaled units inside (p in units of p_max, A in units of max A) for conditioning.
#include <algorithm>
#include <cmath>
#include <limits>

#include <nlopt.hpp>

#include "common/errors.h"
#include "offline/sweep/pressure_sweep.h"

namespace vasotone::offline {

namespace {
struct Data {
  std::vector<double> p, A;  // scaled
  int evaluations = 0;
};

// Sigmoid value of the scaled model at p for (log b, log k).
inline double sigmoid(double p, double b, double k) { return 1.0 / (1.0 + std::exp(b - k * p)); }

// Best (a, d) for given (b, k) and the sum of squared residuals.
double project(const Data& D, double b, double k, double& a, double& d) {
  const std::size_t n = D.p.size();
  double s = 0, ss = 0, y = 0, sy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double g = sigmoid(D.p[i], b, k);
    s += g;
    ss += g * g;
    y += D.A[i];
    sy += g * D.A[i];
  }
  const double det = ss * n - s * s;
  if (det > 1e-14 * (ss * n + 1e-300)) {
    a = (sy * n - s * y) / det;
    d = (ss * y - s * sy) / det;
  } else {  // the sigmoid is constant on the data: only a + d is determined
    a = 0.0;
    d = y / n;
  }
  double sse = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = a * sigmoid(D.p[i], b, k) + d - D.A[i];
    sse += r * r;
  }
  return sse;
}

double objective(unsigned, const double* x, double*, void* data) {
  Data& D = *static_cast<Data*>(data);
  ++D.evaluations;
  double a, d;
  const double v = project(D, std::exp(x[0]), std::exp(x[1]), a, d);
  return std::isfinite(v) ? v : std::numeric_limits<double>::max();
}
}  // namespace

SurrogateFit fit_surrogate(const std::vector<double>& pressure, const std::vector<double>& area) {
  const std::size_t n = pressure.size();
  if (n != area.size()) throw InputError("fit_surrogate: pressure and area arrays differ in length");
  if (n < 4) throw InputError("fit_surrogate: Eq. 27 has 4 coefficients, need at least 4 points");
  const double p_scale = *std::max_element(pressure.begin(), pressure.end());
  double A_scale = 0.0;
  for (double a : area) A_scale = std::max(A_scale, std::abs(a));
  if (!(p_scale > 0.0) || !(A_scale > 0.0)) throw InputError("fit_surrogate: need positive pressures and areas");
  Data D;
  for (std::size_t i = 0; i < n; ++i) {
    D.p.push_back(pressure[i] / p_scale);
    D.A.push_back(area[i] / A_scale);
  }

  // Bounds: b in [1e-8, 200], k = b/c in [1e-6, 1e4] per p_max (c from ~1e-4 p_max to ~2e8 p_max).
  const std::vector<double> lb = {std::log(1e-8), std::log(1e-6)}, ub = {std::log(200.0), std::log(1e4)};
  nlopt::opt opt(nlopt::LN_BOBYQA, 2);
  opt.set_lower_bounds(lb);
  opt.set_upper_bounds(ub);
  opt.set_min_objective(objective, &D);
  opt.set_xtol_rel(1e-12);
  opt.set_ftol_abs(1e-30);
  opt.set_maxeval(4000);

  SurrogateFit best;
  double best_f = std::numeric_limits<double>::infinity();
  std::vector<double> best_x(2);
  for (double b0 : {0.01, 0.1, 0.5, 1.0, 2.0, 4.0, 10.0}) {
    for (double c0 : {0.02, 0.1, 0.2, 0.3, 0.45, 0.6, 0.8}) {  // centre in units of p_max
      std::vector<double> x = {std::log(b0), std::log(b0 / c0)};
      double f = 0.0;
      ++best.starts;
      try {
        opt.optimize(x, f);
      } catch (const std::exception&) {
        continue;  // roundoff_limited and similar: keep whatever the other starts give
      }
      if (f < best_f) {
        best_f = f;
        best_x = x;
      }
    }
  }
  if (!std::isfinite(best_f)) throw SolverError("fit_surrogate: no start of the Eq. 27 fit converged");
  const double b = std::exp(best_x[0]), k = std::exp(best_x[1]);
  double a, d;
  project(D, b, k, a, d);
  best.evaluations = D.evaluations;
  best.surrogate.coefficients.a = a * A_scale;
  best.surrogate.coefficients.b = b;
  best.surrogate.coefficients.c = b / k * p_scale;
  best.surrogate.coefficients.d = d * A_scale;
  double sse = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = best.surrogate.area(pressure[i]) - area[i];
    sse += r * r;
  }
  best.rms = std::sqrt(sse / n);
  return best;
}

}  // namespace vasotone::offline
