#include "runtime/coupling/fixed_point.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

namespace vasotone {
namespace {

std::string format_taus(const std::vector<double>& tau) {
  std::string s;
  for (double t : tau) s += (s.empty() ? "" : ", ") + std::to_string(t);
  return s;
}

}  // namespace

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
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> tau = tau_start;
  double previous_error = std::numeric_limits<double>::infinity();
  for (int j = 0; j < options.max_iterations; ++j) {
    VectorFixedPointIterate it{tau, eval(tau), {}, nan, false};
    const std::vector<double>& g1 = it.g;
    std::vector<double> next(n);
    bool fixed = true;
    for (std::size_t i = 0; i < n; ++i) fixed = fixed && g1[i] == tau[i];
    if (fixed) {
      next = tau;  // already a fixed point to round-off
    } else {
      it.gg = eval(g1);
      const std::vector<double>& g2 = it.gg;
      for (std::size_t i = 0; i < n; ++i) {
        // A vanishing second difference means g is locally a translation: fall back to the plain update.
        const double d = g2[i] - 2.0 * g1[i] + tau[i];
        next[i] = (std::fabs(d) > 1e-14 * (std::fabs(tau[i]) + std::fabs(g1[i])))
                      ? tau[i] - (g1[i] - tau[i]) * (g1[i] - tau[i]) / d
                      : g1[i];
      }
    }
    for (double x : next)
      if (!std::isfinite(x)) {
        r.history.push_back(it);
        r.tau = tau;
        r.iterations = j + 1;
        r.message = "Aitken-Steffensen update is not finite at tau = " + format_taus(tau) + " Pa";
        return r;
      }
    double err = error_between(next, tau);  // Eq. 33: |C_{j+1} - C_j| / C_NO^b
    if (err > previous_error) {  // the paper's restart: halve back towards the last iterate
      for (std::size_t i = 0; i < n; ++i) next[i] = 0.5 * (next[i] + tau[i]);
      ++r.restarts;
      it.restarted = true;
      err = error_between(next, tau);
    }
    it.error = err;
    r.history.push_back(std::move(it));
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
  char buf[160];
  std::snprintf(buf, sizeof buf, " Aitken-Steffensen iterations (last err %g > coupling.tolerance %g)", previous_error,
                options.tolerance);
  r.message = "TAWSS fixed point not converged after " + std::to_string(options.max_iterations) + buf;
  return r;
}

FixedPointResult solve_tawss_fixed_point(const std::function<double(double)>& g,
                                         const std::function<double(double)>& no_ratio, double tau_start,
                                         const FixedPointOptions& options) {
  const VectorFixedPointResult v = solve_tawss_fixed_point(
      [&](const std::vector<double>& t) { return std::vector<double>{g(t[0])}; },
      [&](int, double t) { return no_ratio(t); }, {tau_start}, options);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  FixedPointResult r;
  r.converged = v.converged;
  r.tau = v.tau[0];
  r.iterations = v.iterations;
  r.evaluations = v.evaluations;
  r.restarts = v.restarts;
  r.message = v.message;
  for (const auto& it : v.history)
    r.history.push_back({it.tau[0], it.g[0], it.gg.empty() ? nan : it.gg[0], it.error, it.restarted});
  return r;
}

}  // namespace vasotone
