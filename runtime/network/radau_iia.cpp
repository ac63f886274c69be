#include "runtime/network/radau_iia.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "common/errors.h"

namespace vasotone::network {

namespace {

// The Butcher tableau of the 3-stage Radau IIA method (Hairer & Wanner II, Table IV.5.6).
const double kS6 = std::sqrt(6.0);
const double kA[3][3] = {{(88.0 - 7.0 * kS6) / 360.0, (296.0 - 169.0 * kS6) / 1800.0, (-2.0 + 3.0 * kS6) / 225.0},
                         {(296.0 + 169.0 * kS6) / 1800.0, (88.0 + 7.0 * kS6) / 360.0, (-2.0 - 3.0 * kS6) / 225.0},
                         {(16.0 - kS6) / 36.0, (16.0 + kS6) / 36.0, 1.0 / 9.0}};
const double kC[3] = {(4.0 - kS6) / 10.0, (4.0 + kS6) / 10.0, 1.0};

}  // namespace

std::vector<std::pair<double, double>> series_kinks(const NetworkModel& m, double min_spacing) {
  std::vector<std::pair<double, double>> k;
  for (const auto& e : m.elements())
    for (const TimeSeries* s : e->series()) {
      if (s->constant() || !(s->span() > 0)) continue;
      if (s->span() < min_spacing * (1.0 - 1e-9) * static_cast<double>(s->times().size() - 1)) continue;
      for (double t : s->times()) {
        double b = std::fmod(t, s->span());
        if (b < 0) b += s->span();
        k.emplace_back(b, s->span());
      }
    }
  std::sort(k.begin(), k.end());
  k.erase(std::unique(k.begin(), k.end()), k.end());
  return k;
}

namespace {

// Y = y + h sum_j a_ij X_j for stage i, X the stacked stage derivatives.
void stage_value(const Eigen::VectorXd& y, double h, const Eigen::VectorXd& x, int i, Eigen::VectorXd& Y) {
  const Eigen::Index n = y.size();
  Y = y;
  for (int j = 0; j < 3; ++j) Y.noalias() += (h * kA[i][j]) * x.segment(j * n, n);
}

}  // namespace

RadauIIA::RadauIIA(NetworkModel& model, double dt, double atol, int max_iterations)
    : model_(model), dt_(dt), atol_(atol), max_iterations_(max_iterations), kinks_(series_kinks(model, dt)) {
  model_.set_mode(false);
}

State RadauIIA::advance(const State& old, double t) {
  // The kinks strictly inside (t, t + dt); one within 1e-6 dt of an end is taken as at that end.
  const double tol = 1e-6 * dt_, end = t + dt_;
  std::vector<double> cuts;
  for (const auto& [b, span] : kinks_) {
    for (double m = std::ceil((t + tol - b) / span); b + m * span < end - tol; m += 1.0) cuts.push_back(b + m * span);
  }
  std::sort(cuts.begin(), cuts.end());
  State s = old;
  double a = t;
  for (double c : cuts) {
    if (c - a <= tol) continue;
    s = step(s, a, c - a);
    a = c;
  }
  return step(s, a, end - a);
}

void RadauIIA::stage_residuals(const State& old, double t, double h, const Eigen::VectorXd& x, Eigen::VectorXd& r) {
  const Eigen::Index n = old.y.size();
  r.resize(3 * n);
  for (int i = 0; i < 3; ++i) {
    stage_value(old.y, h, x, i, Yi_);
    const auto xi = x.segment(i * n, n);
    model_.update_time(t + kC[i] * h);
    model_.update_solution(Yi_, xi);
    model_.system().residual(Yi_, xi, r_i_);
    r.segment(i * n, n) = r_i_;
  }
}

// K from the nine blocks J_[i][j] (rows of stage i, columns of the derivatives of stage j), column-major with the
// stage blocks of a column stacked: the pattern built once, the values copied in place.
void RadauIIA::assemble_blocks() {
  const DaeSystem::Matrix& P = J_[0][0];
  const Eigen::Index n = P.rows(), p = P.nonZeros();
  bool same = true;
  for (auto& row : J_)
    for (auto& J : row) same = same && J.isCompressed() && J.nonZeros() == p;
  if (!same) {  // patterns differ (an element wrote outside the finalised pattern): by triplets
    std::vector<Eigen::Triplet<double>> tr;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int c = 0; c < J_[i][j].outerSize(); ++c)
          for (DaeSystem::Matrix::InnerIterator it(J_[i][j], c); it; ++it)
            tr.emplace_back(static_cast<int>(i * n + it.row()), static_cast<int>(j * n + c), it.value());
    K_.resize(3 * n, 3 * n);
    K_.setFromTriplets(tr.begin(), tr.end());
    K_.makeCompressed();
    return;
  }
  const int* op = P.outerIndexPtr();
  const int* ii = P.innerIndexPtr();
  if (K_.rows() != 3 * n || K_.nonZeros() != 9 * p || !K_.isCompressed()) {
    K_.resize(3 * n, 3 * n);
    K_.resizeNonZeros(9 * p);
    int* ko = K_.outerIndexPtr();
    int* ki = K_.innerIndexPtr();
    for (int j = 0; j < 3; ++j)
      for (Eigen::Index c = 0; c < n; ++c) {
        const int start = static_cast<int>(j * 3 * p + 3 * op[c]), len = op[c + 1] - op[c];
        ko[j * n + c] = start;
        for (int i = 0; i < 3; ++i)
          for (int k = 0; k < len; ++k) ki[start + i * len + k] = static_cast<int>(i * n + ii[op[c] + k]);
      }
    ko[3 * n] = static_cast<int>(9 * p);
  }
  double* kv = K_.valuePtr();
  for (int j = 0; j < 3; ++j)
    for (Eigen::Index c = 0; c < n; ++c) {
      const int start = static_cast<int>(j * 3 * p + 3 * op[c]), len = op[c + 1] - op[c];
      for (int i = 0; i < 3; ++i) std::copy_n(J_[i][j].valuePtr() + op[c], len, kv + start + i * len);
    }
}

void RadauIIA::build_matrix(const State& old, double t, double h, const Eigen::VectorXd& x) {
  const Eigen::Index n = old.y.size();
  for (int i = 0; i < 3; ++i) {
    stage_value(old.y, h, x, i, Yi_);
    model_.update_time(t + kC[i] * h);
    model_.update_solution(Yi_, x.segment(i * n, n));
    for (int j = 0; j < 3; ++j) model_.system().jacobian(i == j ? 1.0 : 0.0, h * kA[i][j], J_[i][j]);
  }
  assemble_blocks();
}

Eigen::VectorXd RadauIIA::stage_residual(const State& old, double t, double h, const Eigen::VectorXd& x) {
  Eigen::VectorXd r;
  stage_residuals(old, t, h, x, r);
  return r;
}

const DaeSystem::Matrix& RadauIIA::newton_matrix(const State& old, double t, double h, const Eigen::VectorXd& x) {
  build_matrix(old, t, h, x);
  return K_;
}

bool RadauIIA::factorize(const State& old, double t, double h, const Eigen::VectorXd& x, Factor& f) {
  build_matrix(old, t, h, x);
  ++factorizations_;
  f.h = h;
  return f.lu.factorize(K_);
}

RadauIIA::Factor& RadauIIA::factor_for(double h) {
  for (auto& f : cache_)
    if (std::abs(f->h - h) <= 1e-12 * h) {
      f->used = ++clock_;
      return *f;
    }
  const long nnz = std::max<long>(1, K_.nonZeros());
  const std::size_t capacity = static_cast<std::size_t>(std::clamp<long>(5000000 / nnz, 2, 64));
  if (cache_.size() < capacity) {
    cache_.push_back(std::make_unique<Factor>());
  } else {  // the least recently used one is refactorised for h
    std::sort(cache_.begin(), cache_.end(), [](const auto& a, const auto& b) { return a->used > b->used; });
    cache_.back()->h = -1.0;
  }
  cache_.back()->used = ++clock_;
  return *cache_.back();
}

State RadauIIA::step(const State& old, double t, double h) {
  const Eigen::Index n = old.y.size();
  Eigen::VectorXd x(3 * n), R;
  for (int j = 0; j < 3; ++j) x.segment(j * n, n) = old.yd;
  Factor& f = factor_for(h);
  double prev = std::numeric_limits<double>::infinity(), norm = 0.0;
  int it = 0;
  const char* why = "";
  for (;; ++it) {
    stage_residuals(old, t, h, x, R);
    norm = R.lpNorm<Eigen::Infinity>();
    if (!std::isfinite(norm)) {
      why = "non-finite residual";
      break;
    }
    if (norm <= atol_) break;
    if (it >= max_iterations_) {
      why = "too many iterations";
      break;
    }
    // A factorisation for another h, none, or an iteration that reduced the residual by less than 10: the exact
    // Jacobian at the current iterate.
    if (std::abs(f.h - h) > 1e-12 * h || !f.lu.valid() || (it > 0 && norm > 0.1 * prev)) {
      if (!factorize(old, t, h, x, f)) {
        why = "singular system (check the connections, boundary conditions and parameters)";
        break;
      }
    }
    rhs_ = -R;
    if (!f.lu.solve(rhs_, dx_)) {
      why = "the linear solve failed";
      break;
    }
    x += dx_;
    prev = norm;
  }
  ++steps_;
  iterations_ += it;
  if (*why) {
    f.h = -1.0;
    throw SolverError(fmt::format(
        "network: Radau IIA step from t = {:.9g} (h = {:.3g}) did not converge: {} (max |residual| {:.3g} after {} "
        "iterations)",
        t, h, why, norm, it));
  }
  State s;
  s.yd = x.segment(2 * n, n);
  stage_value(old.y, h, x, 2, s.y);
  return s;
}

}  // namespace vasotone::network
