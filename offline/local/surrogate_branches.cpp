// Free and b = 0 branches of the Eq. 27 fit (offline/local/surrogate_branches.h).
#include "offline/local/surrogate_branches.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "common/errors.h"

namespace vasotone::offline {

namespace {

inline double sigma(double x) { return 1.0 / (1.0 + std::exp(-x)); }

struct Scaled {
  std::vector<double> p, A;  // p / p_scale, A / A_scale
  double p_scale = 1, A_scale = 1;
};

// Best (a, d) for the sigmoid values g and the sum of squared residuals.
double project(const Scaled& D, const std::vector<double>& g, double& a, double& d) {
  const std::size_t n = D.p.size();
  double s = 0, ss = 0, y = 0, sy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    s += g[i];
    ss += g[i] * g[i];
    y += D.A[i];
    sy += g[i] * D.A[i];
  }
  const double det = ss * n - s * s;
  if (det > 1e-14 * (ss * n + 1e-300)) {
    a = (sy * n - s * y) / det;
    d = (ss * y - s * sy) / det;
  } else {
    a = 0;
    d = y / n;
  }
  double sse = 0;
  for (std::size_t i = 0; i < n; ++i) sse += std::pow(a * g[i] + d - D.A[i], 2);
  return sse;
}

double zero_branch_sse(const Scaled& D, double log_s, double& a, double& d) {
  std::vector<double> g(D.p.size());
  const double s = std::exp(log_s);
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = sigma(s * D.p[i]);
  return project(D, g, a, d);
}

// Levenberg-Marquardt on r_i = a sigma(s p_i - b) + d - A_i over x = (a, b, log s, d), scaled units.
double lm(const Scaled& D, Eigen::Vector4d& x) {
  const int n = static_cast<int>(D.p.size());
  auto residual = [&](const Eigen::Vector4d& y, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
    r.resize(n);
    if (J) J->resize(n, 4);
    const double s = std::exp(y(2));
    for (int i = 0; i < n; ++i) {
      const double g = sigma(s * D.p[i] - y(1));
      r(i) = y(0) * g + y(3) - D.A[i];
      if (J) {
        const double dg = g * (1 - g);
        (*J)(i, 0) = g;
        (*J)(i, 1) = -y(0) * dg;
        (*J)(i, 2) = y(0) * dg * s * D.p[i];
        (*J)(i, 3) = 1.0;
      }
    }
    return r.squaredNorm();
  };
  Eigen::VectorXd r, rt;
  Eigen::MatrixXd J;
  double f = residual(x, r, &J), mu = 1e-3;
  for (int it = 0; it < 200; ++it) {
    const Eigen::Matrix4d H = J.transpose() * J;
    const Eigen::Vector4d g = J.transpose() * r;
    if (g.norm() < 1e-15) break;
    bool accepted = false;
    for (int tries = 0; tries < 30; ++tries) {
      Eigen::Matrix4d M = H;
      M.diagonal() += mu * (H.diagonal().array() + 1e-12).matrix();
      const Eigen::Vector4d step = M.ldlt().solve(-g);
      Eigen::Vector4d xt = x + step;
      xt(2) = std::clamp(xt(2), std::log(1e-6), std::log(1e4));
      const double ft = residual(xt, rt, nullptr);
      if (std::isfinite(ft) && ft < f) {
        const double rel = (f - ft) / std::max(f, 1e-300);
        x = xt;
        f = residual(x, r, &J);
        mu = std::max(mu / 3, 1e-12);
        accepted = true;
        if (rel < 1e-15 || step.norm() < 1e-13) return f;
        break;
      }
      mu *= 4;
    }
    if (!accepted) break;
  }
  return f;
}

}  // namespace

SurrogateBranches fit_surrogate_branches(const std::vector<double>& pressure, const std::vector<double>& area,
                                         const SurrogateFit& constrained) {
  const std::size_t n = pressure.size();
  if (n < 4 || area.size() != n) throw InputError("fit_surrogate_branches: need >= 4 matching (p, A) points");
  Scaled D;
  D.p_scale = *std::max_element(pressure.begin(), pressure.end());
  for (double a : area) D.A_scale = std::max(D.A_scale == 1 ? 0.0 : D.A_scale, std::abs(a));
  if (!(D.p_scale > 0) || !(D.A_scale > 0)) throw InputError("fit_surrogate_branches: need positive p and A");
  for (std::size_t i = 0; i < n; ++i) {
    D.p.push_back(pressure[i] / D.p_scale);
    D.A.push_back(area[i] / D.A_scale);
  }
  SurrogateBranches B;

  // Zero branch: one nonlinear unknown (log s); dense log scan, then golden section around the best.
  const double lo = std::log(1e-6), hi = std::log(1e4);
  const int m = 400;
  int best = 0;
  double best_f = std::numeric_limits<double>::infinity(), a, d;
  for (int k = 0; k <= m; ++k) {
    const double f = zero_branch_sse(D, lo + (hi - lo) * k / m, a, d);
    if (f < best_f) {
      best_f = f;
      best = k;
    }
  }
  double x0 = lo + (hi - lo) * std::max(best - 1, 0) / m, x3 = lo + (hi - lo) * std::min(best + 1, m) / m;
  const double phi = 0.5 * (std::sqrt(5.0) - 1);
  double x1 = x3 - phi * (x3 - x0), x2 = x0 + phi * (x3 - x0);
  double f1 = zero_branch_sse(D, x1, a, d), f2 = zero_branch_sse(D, x2, a, d);
  for (int it = 0; it < 200 && x3 - x0 > 1e-14; ++it) {
    if (f1 < f2) {
      x3 = x2;
      x2 = x1;
      f2 = f1;
      x1 = x3 - phi * (x3 - x0);
      f1 = zero_branch_sse(D, x1, a, d);
    } else {
      x0 = x1;
      x1 = x2;
      f1 = f2;
      x2 = x0 + phi * (x3 - x0);
      f2 = zero_branch_sse(D, x2, a, d);
    }
  }
  const double log_s0 = 0.5 * (x0 + x3);
  const double f0 = zero_branch_sse(D, log_s0, a, d);
  B.zero = {a * D.A_scale, std::exp(log_s0) / D.p_scale, d * D.A_scale};
  B.zero_rms = std::sqrt(f0 / n) * D.A_scale;

  // Free branch: the constrained fit where it is interior; else LM from the zero branch (b = 0), which
  // may move b below zero (centre at negative pressure).
  const Surrogate& c = constrained.surrogate;
  Eigen::Vector4d x;
  const double b_min = 1e-6;  // fit_surrogate's lower bound is 1e-8: above this the fit is interior
  if (c.b > b_min) {
    x << c.a / D.A_scale, c.b, std::log(c.b / c.c * D.p_scale), c.d / D.A_scale;
  } else {
    x << a, 0.0, log_s0, d;
  }
  const double f_free = lm(D, x);
  B.free = {x(0) * D.A_scale, x(1), std::exp(x(2)) / D.p_scale, x(3) * D.A_scale};
  B.free_rms = std::sqrt(f_free / n) * D.A_scale;
  return B;
}

}  // namespace vasotone::offline
