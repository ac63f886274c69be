// The table's steady quantities (PCHIP in N, three-point Hermite in p_mean) and transient lag weights
// (runtime/local/table_interpolator.h).
#include "runtime/local/table_interpolator.h"

#include <algorithm>
#include <cmath>

#include "common/bracketing.h"
#include "common/errors.h"

namespace vasotone {

double lag_update(double x, double r, double n0, double n1, double dt) {
  // x' = r (n0 + beta s - x), beta = (n1 - n0)/dt: x(dt) = n1 - beta/r + (x0 - n0 + beta/r) e^{-r dt}.
  const double beta = (n1 - n0) / dt, e = std::exp(-r * dt);
  return n1 - beta / r + (x - n0 + beta / r) * e;
}

TableInterpolator::TableInterpolator(const table::TableData& t)
    : variants_(t.grid.variants), no_(t.grid.no_ratio), pm_(t.grid.mean_pressure) {
  const table::Grid& G = t.grid;
  if (!t.complete()) throw InputError("table: incomplete (" + std::to_string(t.points_done()) + " points)");
  const int nn = static_cast<int>(no_.size()), np = static_cast<int>(pm_.size());
  values_.assign(variants_.size(), std::vector<double>(std::size_t(kQuantities) * np * nn));
  slopes_ = values_;
  weights_.assign(variants_.size(), {});
  p_max_ = 0;
  for (std::size_t v = 0; v < variants_.size(); ++v) {
    bool all_transient = true;
    std::vector<double> w(std::size_t(np) * table::kTransientRates, 0.0);
    for (int jp = 0; jp < np; ++jp) {
      bool found = false;
      for (int jn = 0; jn < nn; ++jn) {
        const table::PointData& P = t.points[G.index(static_cast<int>(v), jp, jn)];
        const Eq27::SlopeForm f = P.fit.to_slope_form();
        const double q[kQuantities] = {f[0],
                                       f[1],
                                       f[2],
                                       f[3],
                                       P.media.no_ratio,
                                       P.media.ros_ratio,
                                       P.media.lambda_a,
                                       std::sqrt(std::max(P.unloaded_area, 0.0) / units::pi),
                                       P.fit_rms};
        for (int k = 0; k < kQuantities; ++k) values_[v][(std::size_t(k) * np + jp) * nn + jn] = q[k];
        if (!P.sweep_pressure.empty()) p_max_ = std::max(p_max_, P.sweep_pressure.back());
        // Media-mean lags: the line's step-response point with the highest N (the saturated tone,
        // docs/tables.md section 7); a table with one such point per line uses that one.
        if (P.has_transient) {
          std::copy(P.transient_weights, P.transient_weights + table::kTransientRates,
                    w.begin() + std::size_t(jp) * table::kTransientRates);
          found = true;
        }
      }
      all_transient = all_transient && found;
      for (int k = 0; k < kQuantities; ++k) {
        const std::size_t off = (std::size_t(k) * np + jp) * nn;
        pchip_slopes(no_.data(), values_[v].data() + off, nn, slopes_[v].data() + off);
      }
    }
    if (all_transient) weights_[v] = std::move(w);
  }
  load_sweep_areas(t);
  // Surrogate lines: one-sided PCHIP pieces between kinks.
  if (t.lines.size() != variants_.size() * pm_.size())
    throw InputError("table: surrogate lines missing (" + std::to_string(t.lines.size()) + " for " +
                     std::to_string(variants_.size() * pm_.size()) + " variant x p_mean lines)");
  lines_.assign(variants_.size(), std::vector<Line>(np));
  for (std::size_t v = 0; v < variants_.size(); ++v) {
    for (int jp = 0; jp < np; ++jp) {
      const table::SurrogateLine& S = t.lines[v * np + jp];
      Line& L = lines_[v][jp];
      L.x = S.no_ratio;
      L.y = S.coef;
      const int m = static_cast<int>(L.x.size());
      L.d_left.assign(m, {});
      L.d_right.assign(m, {});
      std::vector<int> cuts = {0};
      for (int k : S.kinks)
        if (k > 0 && k < m - 1) cuts.push_back(k);
      cuts.push_back(m - 1);
      for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
        const int lo = cuts[c], hi = cuts[c + 1], n = hi - lo + 1;
        std::vector<double> y(n), d(n);
        for (int q = 0; q < 4; ++q) {
          for (int k = 0; k < n; ++k) y[k] = L.y[lo + k][q];
          pchip_slopes(L.x.data() + lo, y.data(), n, d.data());
          for (int k = 0; k < n; ++k) {
            if (k > 0) L.d_left[lo + k][q] = d[k];
            if (k < n - 1) L.d_right[lo + k][q] = d[k];
          }
        }
      }
    }
  }
}

void TableInterpolator::load_sweep_areas(const table::TableData& t) {
  const table::Grid& G = t.grid;
  const int nn = static_cast<int>(no_.size()), np = static_cast<int>(pm_.size()), ns = t.n_sweep;
  if (t.points.empty() || ns < 2) return;
  sweep_p_ = t.points.front().sweep_pressure;
  for (const table::PointData& P : t.points)
    if (P.sweep_pressure != sweep_p_ || static_cast<int>(P.sweep_area.size()) != ns)
      throw InputError("table: the sweep pressures differ between points (one sweep per table is required)");
  area_.assign(variants_.size(), std::vector<double>(std::size_t(ns) * np * nn));
  area_slope_ = area_;
  for (std::size_t v = 0; v < variants_.size(); ++v)
    for (int k = 0; k < ns; ++k)
      for (int jp = 0; jp < np; ++jp) {
        const std::size_t off = (std::size_t(k) * np + jp) * nn;
        for (int jn = 0; jn < nn; ++jn)
          area_[v][off + jn] = t.points[G.index(static_cast<int>(v), jp, jn)].sweep_area[k];
        pchip_slopes(no_.data(), area_[v].data() + off, nn, area_slope_[v].data() + off);
      }
}

void TableInterpolator::p_weights(double p_mean, int& jp0, double w[4]) const {
  // The combination of combine_in_p applied to unit data: exact weights of nodes jp0 - 1 .. jp0 + 2.
  const int np = static_cast<int>(pm_.size());
  jp0 = np == 1 ? 0 : bracket(pm_, std::clamp(p_mean, pm_.front(), pm_.back()));
  const int base = jp0 - 1;
  combine_in_p<4>(
      p_mean,
      [&](int jp) {
        std::array<double, 4> e{0, 0, 0, 0};
        e[static_cast<std::size_t>(jp - base)] = 1.0;
        return e;
      },
      w);
}

std::vector<double> TableInterpolator::sweep_areas(int v, double p_mean, double N) const {
  const int nn = static_cast<int>(no_.size()), np = static_cast<int>(pm_.size());
  const int ns = static_cast<int>(sweep_p_.size());
  std::vector<double> out(static_cast<std::size_t>(ns), 0.0);
  if (ns == 0) return out;
  N = std::clamp(N, no_.front(), no_.back());
  const int jn = nn == 1 ? 0 : bracket(no_, N);
  // The cubic Hermite basis in N is the same for every sweep pressure (hermite() of common/pchip.h, expanded).
  double b00 = 1, b10 = 0, b01 = 0, b11 = 0, h = 0;
  if (nn > 1) {
    h = no_[jn + 1] - no_[jn];
    const double t = (N - no_[jn]) / h, t2 = t * t, t3 = t2 * t;
    b00 = 2 * t3 - 3 * t2 + 1;
    b10 = (t3 - 2 * t2 + t) * h;
    b01 = -2 * t3 + 3 * t2;
    b11 = (t3 - t2) * h;
  }
  int jp0 = 0;
  double w[4];
  p_weights(p_mean, jp0, w);
  for (int i = 0; i < 4; ++i) {
    const int jp = jp0 - 1 + i;
    if (w[i] == 0.0 || jp < 0 || jp >= np) continue;
    for (int k = 0; k < ns; ++k) {
      const std::size_t off = (std::size_t(k) * np + jp) * nn;
      const double* y = area_[v].data() + off;
      const double* d = area_slope_[v].data() + off;
      out[k] += w[i] * (nn == 1 ? y[0] : b00 * y[jn] + b10 * d[jn] + b01 * y[jn + 1] + b11 * d[jn + 1]);
    }
  }
  // Between N nodes the interpolated areas need not be ordered in p to round-off: keep them non-decreasing.
  for (int k = 1; k < ns; ++k) out[k] = std::max(out[k], out[k - 1]);
  return out;
}

Eq27::SlopeForm TableInterpolator::line_value(const Line& L, double N) const {
  if (L.x.size() == 1) return L.y[0];
  N = std::clamp(N, L.x.front(), L.x.back());
  const int j = bracket(L.x, N);
  Eq27::SlopeForm out;
  for (int q = 0; q < 4; ++q)
    out[q] = hermite(L.x[j], L.x[j + 1], L.y[j][q], L.y[j + 1][q], L.d_right[j][q], L.d_left[j + 1][q], N);
  return out;
}

template <int M, class F>
void TableInterpolator::combine_in_p(double p_mean, const F& f, double* out) const {
  const int np = static_cast<int>(pm_.size());
  if (np == 1) {
    const auto y = f(0);
    for (int q = 0; q < M; ++q) out[q] = y[q];
    return;
  }
  p_mean = std::clamp(p_mean, pm_.front(), pm_.back());
  const int jp = bracket(pm_, p_mean);
  const double x0 = pm_[jp], x1 = pm_[jp + 1], h = x1 - x0;
  const auto y0 = f(jp), y1 = f(jp + 1);
  if (np == 2) {
    const double t = (p_mean - x0) / h;
    for (int q = 0; q < M; ++q) out[q] = (1 - t) * y0[q] + t * y1[q];
    return;
  }
  const bool has_left = jp > 0, has_right = jp + 2 < np;
  const auto yl = has_left ? f(jp - 1) : y0;
  const auto yr = has_right ? f(jp + 2) : y1;
  const double hl = has_left ? x0 - pm_[jp - 1] : 0, hr = has_right ? pm_[jp + 2] - x1 : 0;
  for (int q = 0; q < M; ++q) {
    const double dc = (y1[q] - y0[q]) / h;
    double d0, d1;
    // Three-point (parabola) slopes: linear in the data, so the result stays C^1 in N.
    if (has_left) {
      d0 = (h * ((y0[q] - yl[q]) / hl) + hl * dc) / (hl + h);
    } else {
      const double d2 = (yr[q] - y1[q]) / hr;
      d0 = ((2 * h + hr) * dc - h * d2) / (h + hr);
    }
    if (has_right) {
      d1 = (hr * dc + h * ((yr[q] - y1[q]) / hr)) / (h + hr);
    } else {
      const double dl = (y0[q] - yl[q]) / hl;
      d1 = ((2 * h + hl) * dc - h * dl) / (h + hl);
    }
    out[q] = hermite(x0, x1, y0[q], y1[q], d0, d1, p_mean);
  }
}

void TableInterpolator::coefficients(int v, double p_mean, double N, double out[4]) const {
  // Each line at the same N. (Combining the lines at the same distance from their kinks instead was
  // tried: no measurable gain on the default table's check points, and it loses exactness at N nodes.)
  const auto& lines = lines_[v];
  combine_in_p<4>(
      p_mean, [&](int jp) { return line_value(lines[jp], N); }, out);
}

int TableInterpolator::variant(Pathology pathology, bool regulation) const {
  for (std::size_t v = 0; v < variants_.size(); ++v)
    if (variants_[v].pathology == pathology && variants_[v].regulation == regulation) return static_cast<int>(v);
  return -1;
}

int TableInterpolator::bracket(const std::vector<double>& x, double v) {
  const int n = static_cast<int>(x.size());
  if (n < 2) return 0;
  // first node > v, minus one, clamped to [0, n-2]
  const int k = static_cast<int>(std::upper_bound(x.begin(), x.end(), v) - x.begin()) - 1;
  return std::clamp(k, 0, n - 2);
}

double TableInterpolator::value_in_n(int v, int q, int jp, int jn, double N) const {
  const int nn = static_cast<int>(no_.size()), np = static_cast<int>(pm_.size());
  const std::size_t off = (std::size_t(q) * np + jp) * nn;
  const double* y = values_[v].data() + off;
  if (nn == 1) return y[0];
  const double* d = slopes_[v].data() + off;
  return hermite(no_[jn], no_[jn + 1], y[jn], y[jn + 1], d[jn], d[jn + 1], N);
}

void TableInterpolator::evaluate(int v, double p_mean, double N, double out[kQuantities]) const {
  N = std::clamp(N, no_.front(), no_.back());
  const int jn = bracket(no_, N);
  constexpr int first = NoMean, m = kQuantities - NoMean;
  combine_in_p<m>(
      p_mean,
      [&](int jp) {
        std::array<double, m> y;
        for (int q = 0; q < m; ++q) y[q] = value_in_n(v, first + q, jp, jn, N);
        return y;
      },
      out + first);
  coefficients(v, p_mean, N, out);
}

double TableInterpolator::evaluate(int v, double p_mean, double N, Quantity q) const {
  double out[kQuantities];
  evaluate(v, p_mean, N, out);
  return out[q];
}

LocalResponse TableInterpolator::response(int v, double p_mean, double N, bool pchip_law) const {
  double q[kQuantities];
  evaluate(v, p_mean, N, q);
  LocalResponse r;
  r.surrogate = Surrogate(Eq27::from_slope_form({q[A], q[B], q[S], q[D]}));
  r.surrogate.p_lo = sweep_p_.empty() ? 0.0 : sweep_p_.front();
  r.surrogate.p_hi = p_max_;
  if (pchip_law) r.surrogate.pchip = PchipArea::make(sweep_p_, sweep_areas(v, p_mean, N), "table sweep areas");
  r.media.no_ratio = q[NoMean];
  r.media.ros_ratio = q[RosMean];
  r.media.lambda_a = q[LambdaMean];
  r.unloaded_radius = q[UnloadedRadius];
  r.fit_rms = q[FitRms];
  r.max_pressure = p_max_;
  r.source = LocalSource::Table;
  return r;
}

double TableInterpolator::no_ratio_for_media_mean(int v, double p_mean, double m) const {
  double lo = no_.front(), hi = no_.back();
  double f_lo = evaluate(v, p_mean, lo, NoMean) - m, f_hi = evaluate(v, p_mean, hi, NoMean) - m;
  if (f_lo * f_hi > 0) return std::abs(f_lo) < std::abs(f_hi) ? lo : hi;
  const bool lo_negative = f_lo < 0;
  auto on_lo_side = [&](double N) { return (evaluate(v, p_mean, N, NoMean) - m < 0) == lo_negative; };
  using bracketing::BisectionStop;
  return bracketing::bisect(lo, hi, on_lo_side, {100, BisectionStop::Width::Relative, 1e-13}).mid();
}

std::array<double, table::kTransientRates> TableInterpolator::transient_weights(int v, double p_mean) const {
  std::array<double, table::kTransientRates> w{};
  const auto& W = weights_[v];
  const int np = static_cast<int>(pm_.size());
  if (np == 1) {
    std::copy(W.begin(), W.begin() + table::kTransientRates, w.begin());
    return w;
  }
  p_mean = std::clamp(p_mean, pm_.front(), pm_.back());
  const int jp = bracket(pm_, p_mean);
  const double t = (p_mean - pm_[jp]) / (pm_[jp + 1] - pm_[jp]);
  for (int k = 0; k < table::kTransientRates; ++k)
    w[k] = (1 - t) * W[std::size_t(jp) * table::kTransientRates + k] +
           t * W[std::size_t(jp + 1) * table::kTransientRates + k];
  return w;  // convex combination of weight vectors that sum to 1: sums to 1
}

}  // namespace vasotone
