#include "runtime/coupling/fixed_point.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <fmt/format.h>

namespace vasotone {
namespace {

std::string format_taus(const std::vector<double>& tau) {
  std::string s;
  for (double t : tau) s += (s.empty() ? "" : ", ") + std::to_string(t);
  return s;
}

}  // namespace

void update_secant_slopes(std::vector<double>& slope, const std::vector<double>& tau_a, const std::vector<double>& g_a,
                          const std::vector<double>& tau_b, const std::vector<double>& g_b) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  slope.resize(tau_b.size(), nan);
  if (tau_a.size() != tau_b.size() || g_a.size() != tau_a.size() || g_b.size() != tau_b.size()) return;
  for (std::size_t i = 0; i < tau_b.size(); ++i) {
    const double dt = tau_b[i] - tau_a[i];
    if (!(std::fabs(dt) > kSlopeSeparation * std::fabs(tau_b[i]))) continue;
    const double s = (g_b[i] - g_a[i]) / dt;
    if (std::isfinite(s)) slope[i] = s;
  }
}

namespace {

// Aitken-Steffensen's update from tau_j, g(tau_j) and g(g(tau_j)), componentwise.
std::vector<double> aitken_update(const std::vector<double>& tau, const std::vector<double>& g1,
                                  const std::vector<double>& g2) {
  std::vector<double> next(tau.size());
  for (std::size_t i = 0; i < tau.size(); ++i) {
    // A vanishing second difference means g is locally a translation: fall back to the plain update.
    const double d = g2[i] - 2.0 * g1[i] + tau[i];
    next[i] = (std::fabs(d) > 1e-14 * (std::fabs(tau[i]) + std::fabs(g1[i])))
                  ? tau[i] - (g1[i] - tau[i]) * (g1[i] - tau[i]) / d
                  : g1[i];
  }
  return next;
}

bool usable_slopes(const std::vector<double>& slope, std::size_t n) {
  if (slope.size() != n) return false;
  for (double s : slope)
    if (!(std::isfinite(s) && s < kMaxSlope)) return false;
  return true;
}

// One update from tau_j (g1 = g(tau_j) evaluated): Aitken's (evaluates g(g1) into it.gg) or the secant's with
// r.slope; keeps r.slope, r.last_tau and r.last_g current.
template <class Eval>
std::vector<double> fixed_point_update(const std::vector<double>& tau, VectorFixedPointIterate& it,
                                       const FixedPointOptions& options, Eval& eval, VectorFixedPointResult& r) {
  const std::vector<double>& g1 = it.g;
  const std::size_t n = tau.size();
  const bool secant = options.method == FixedPointMethod::Secant;
  if (secant && !r.last_tau.empty()) update_secant_slopes(r.slope, r.last_tau, r.last_g, tau, g1);
  r.last_tau = tau;
  r.last_g = g1;
  if (secant && usable_slopes(r.slope, n)) {
    std::vector<double> next(n);
    for (std::size_t i = 0; i < n; ++i) next[i] = tau[i] + (g1[i] - tau[i]) / (1.0 - r.slope[i]);
    return next;
  }
  it.gg = eval(g1);
  if (secant) {
    update_secant_slopes(r.slope, tau, g1, g1, it.gg);
    r.last_tau = g1;
    r.last_g = it.gg;
  }
  return aitken_update(tau, g1, it.gg);
}

}  // namespace

VectorFixedPointResult solve_tawss_fixed_point(
    const std::function<std::vector<double>(const std::vector<double>&)>& g,
    const std::function<double(int, double)>& no_ratio, const std::vector<double>& tau_start,
    const FixedPointOptions& options, const std::vector<double>& slope_start) {
  VectorFixedPointResult r;
  const std::size_t n = tau_start.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.slope = slope_start.size() == n ? slope_start : std::vector<double>(n, nan);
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
    VectorFixedPointIterate it{tau, eval(tau), {}, nan, false};
    bool fixed = true;
    for (std::size_t i = 0; i < n; ++i) fixed = fixed && it.g[i] == tau[i];
    std::vector<double> next = tau;  // already a fixed point to round-off
    if (fixed) {
      r.last_tau = tau;
      r.last_g = it.g;
    } else {
      next = fixed_point_update(tau, it, options, eval, r);
    }
    for (double x : next)
      if (!std::isfinite(x)) {
        r.history.push_back(it);
        r.tau = tau;
        r.iterations = j + 1;
        r.message = std::string(options.method == FixedPointMethod::Secant ? "secant" : "Aitken-Steffensen") +
                    " update is not finite at tau = " + format_taus(tau) + " Pa";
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
  r.message =
      fmt::format("TAWSS fixed point not converged after {} {} iterations (last err {:g} > coupling.tolerance {:g})",
                  options.max_iterations, options.method == FixedPointMethod::Secant ? "secant" : "Aitken-Steffensen",
                  previous_error, options.tolerance);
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
