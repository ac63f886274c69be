#include "runtime/fixed_point.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vasotone {

FixedPointResult solve_tawss_fixed_point(const std::function<double(double)>& g,
                                         const std::function<double(double)>& no_ratio, double tau_start,
                                         const FixedPointOptions& options) {
  FixedPointResult r;
  auto eval = [&](double tau) {
    ++r.evaluations;
    return g(tau);
  };
  double tau = tau_start;
  double previous_error = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int j = 0; j < options.max_iterations; ++j) {
    FixedPointIterate it{tau, eval(tau), nan, nan, false};
    double next;
    if (it.g == tau) {
      next = tau;  // already a fixed point to round-off
    } else {
      it.gg = eval(it.g);
      const double denominator = it.gg - 2.0 * it.g + tau;
      // A vanishing second difference means g is locally a translation: fall back to the plain update.
      next = (std::fabs(denominator) > 1e-14 * (std::fabs(tau) + std::fabs(it.g)))
                 ? tau - (it.g - tau) * (it.g - tau) / denominator
                 : it.g;
    }
    if (!std::isfinite(next)) {
      r.history.push_back(it);
      r.tau = tau;
      r.iterations = j + 1;
      r.message = "Aitken-Steffensen update is not finite at tau = " + std::to_string(tau) + " Pa";
      return r;
    }
    it.error = std::fabs(no_ratio(next) - no_ratio(tau));  // Eq. 33: |C_{j+1} - C_j| / C_NO^b
    if (it.error > previous_error) {  // the paper's restart: halve back towards the last iterate
      next = 0.5 * (next + tau);
      it.restarted = true;
      ++r.restarts;
      it.error = std::fabs(no_ratio(next) - no_ratio(tau));
    }
    r.history.push_back(it);
    previous_error = it.error;
    tau = next;
    if (it.error < options.tolerance) {
      r.converged = true;
      r.tau = tau;
      r.iterations = j + 1;
      return r;
    }
  }
  r.tau = tau;
  r.iterations = options.max_iterations;
  r.message = "TAWSS fixed point not converged after " + std::to_string(options.max_iterations) +
              " Aitken-Steffensen iterations (last err " + std::to_string(previous_error) + " > coupling.tolerance " +
              std::to_string(options.tolerance) + ")";
  return r;
}

VectorFixedPointResult solve_tawss_fixed_point(
    const std::function<std::vector<double>(const std::vector<double>&)>& g,
    const std::function<double(int, double)>& no_ratio, const std::vector<double>& tau_start,
    const FixedPointOptions& options) {
  VectorFixedPointResult r;
  const std::size_t n = tau_start.size();
  auto eval = [&](const std::vector<double>& t) {
    ++r.evaluations;
    return g(t);
  };
  auto error_between = [&](const std::vector<double>& a, const std::vector<double>& b) {
    double e = 0;
    for (std::size_t i = 0; i < n; ++i)
      e = std::max(e, std::fabs(no_ratio(static_cast<int>(i), a[i]) - no_ratio(static_cast<int>(i), b[i])));
    return e;
  };
  std::vector<double> tau = tau_start;
  double previous_error = std::numeric_limits<double>::infinity();
  for (int j = 0; j < options.max_iterations; ++j) {
    const std::vector<double> g1 = eval(tau);
    std::vector<double> next(n);
    bool fixed = true;
    for (std::size_t i = 0; i < n; ++i) fixed = fixed && g1[i] == tau[i];
    if (fixed) {
      next = tau;
    } else {
      const std::vector<double> g2 = eval(g1);
      for (std::size_t i = 0; i < n; ++i) {
        const double d = g2[i] - 2.0 * g1[i] + tau[i];
        next[i] = (std::fabs(d) > 1e-14 * (std::fabs(tau[i]) + std::fabs(g1[i])))
                      ? tau[i] - (g1[i] - tau[i]) * (g1[i] - tau[i]) / d
                      : g1[i];
      }
    }
    for (double x : next)
      if (!std::isfinite(x)) {
        r.tau = tau;
        r.iterations = j + 1;
        r.message = "Aitken-Steffensen update is not finite";
        return r;
      }
    double err = error_between(next, tau);
    if (err > previous_error) {
      for (std::size_t i = 0; i < n; ++i) next[i] = 0.5 * (next[i] + tau[i]);
      ++r.restarts;
      err = error_between(next, tau);
    }
    r.errors.push_back(err);
    previous_error = err;
    tau = next;
    if (err < options.tolerance) {
      r.converged = true;
      r.tau = tau;
      r.iterations = j + 1;
      return r;
    }
  }
  r.tau = tau;
  r.iterations = options.max_iterations;
  r.message = "TAWSS fixed point not converged after " + std::to_string(options.max_iterations) +
              " Aitken-Steffensen iterations (last err " + std::to_string(previous_error) + " > coupling.tolerance " +
              std::to_string(options.tolerance) + ")";
  return r;
}

}  // namespace vasotone
