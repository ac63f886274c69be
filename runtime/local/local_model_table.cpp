// Table interpolation and the table's steady states (runtime/local/local_model_table.h).
#include "runtime/local/local_model_table.h"

#include "runtime/local/table_cache.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/bracketing.h"
#include "common/errors.h"
#include "common/polygon.h"
#include "common/units.h"

namespace vasotone {

double lag_update(double x, double r, double n0, double n1, double dt) {
  // x' = r (n0 + beta s - x), beta = (n1 - n0)/dt: x(dt) = n1 - beta/r + (x0 - n0 + beta/r) e^{-r dt}.
  const double beta = (n1 - n0) / dt, e = std::exp(-r * dt);
  return n1 - beta / r + (x - n0 + beta / r) * e;
}

// ---- interpolator ---------------------------------------------------------------------------------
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
                                       P.no_media_mean,
                                       P.ros_media_mean,
                                       P.lambda_a_media_mean,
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
  combine_in_p<4>(p_mean,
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
  combine_in_p<4>(p_mean, [&](int jp) { return line_value(lines[jp], N); }, out);
}

int TableInterpolator::variant(Pathology pathology, bool regulation) const {
  for (std::size_t v = 0; v < variants_.size(); ++v)
    if (variants_[v].pathology == pathology && variants_[v].regulation == regulation)
      return static_cast<int>(v);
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
  r.no_media_mean = q[NoMean];
  r.ros_media_mean = q[RosMean];
  r.lambda_a_media_mean = q[LambdaMean];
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
    w[k] = (1 - t) * W[std::size_t(jp) * table::kTransientRates + k] + t * W[std::size_t(jp + 1) * table::kTransientRates + k];
  return w;  // convex combination of weight vectors that sum to 1: sums to 1
}

namespace {

// Reference element areas (bilinear quadrilateral: the shoelace formula is exact).
std::vector<double> element_areas(const table::TableMesh& m) {
  const int ne = m.num_elements();
  std::vector<double> area(ne);
  for (int e = 0; e < ne; ++e) {
    auto vertex = [&](std::size_t k) { return m.nodes.col(m.elements(static_cast<int>(k), e)); };
    area[e] = 0.5 * std::abs(twice_signed_area(4, vertex));
  }
  return area;
}

// Depth of each element's centroid below the lumen: distance to the intima polygon (reference mesh).
std::vector<double> element_depths(const table::TableMesh& m) {
  const int ne = m.num_elements();
  std::vector<double> depth(ne, 0.0);
  const auto& I = m.intima_nodes;
  const int ni = static_cast<int>(I.size());
  for (int e = 0; e < ne; ++e) {
    double cx = 0, cy = 0;
    for (int k = 0; k < 4; ++k) {
      cx += 0.25 * m.nodes(0, m.elements(k, e));
      cy += 0.25 * m.nodes(1, m.elements(k, e));
    }
    double best = ni > 0 ? 1e300 : 0.0;
    for (int k = 0; k < ni; ++k) {
      const double ax = m.nodes(0, I[k]), ay = m.nodes(1, I[k]);
      const double bx = m.nodes(0, I[(k + 1) % ni]), by = m.nodes(1, I[(k + 1) % ni]);
      const double ex = bx - ax, ey = by - ay, l2 = ex * ex + ey * ey;
      const double u = l2 > 0 ? std::clamp(((cx - ax) * ex + (cy - ay) * ey) / l2, 0.0, 1.0) : 0.0;
      const double dx = cx - ax - u * ex, dy = cy - ay - u * ey;
      best = std::min(best, dx * dx + dy * dy);
    }
    depth[e] = std::sqrt(best);
  }
  return depth;
}

// The step-response point of line (v, jp) closest to N = 1 (where the tone switches; docs/tables.md section 7),
// nullptr if the line has none.
const table::PointData* step_response_point(const table::TableData& t, int v, int jp, const std::vector<double>& no) {
  const table::PointData* T = nullptr;
  double dist = 1e300;
  for (int jn = 0; jn < static_cast<int>(no.size()); ++jn) {
    const table::PointData& P = t.points[t.grid.index(v, jp, jn)];
    if (P.has_transient && std::abs(no[jn] - 1.0) < dist) {
      T = &P;
      dist = std::abs(no[jn] - 1.0);
    }
  }
  return T;
}

// Per-element lag weights [q * K + k]: the row fits row_w interpolated at the element's depth below the lumen.
// The media is thicker at some angles (lobed intima and media, docs/model.md §2), so the elements of one row are
// at different depths and the NO front reaches them at different times; a row fit is the mean over its depths.
// Element e at depth d_e gets the fractional row rho_e with dbar(rho_e) = d_e (dbar_j: area-mean depth of row
// j, linear between rows, clamped) and the weights interpolated linearly between the rows around rho_e (convex:
// they still sum to 1). elem_depth[q], row[q], weight[q]: element q's depth, radial row and area weight.
std::vector<double> depth_lag_weights(const std::vector<double>& elem_depth, const std::vector<int>& row,
                                      const std::vector<double>& weight, const double* row_w, int rows) {
  constexpr int K = table::kTransientRates;
  const std::size_t n = elem_depth.size();
  std::vector<double> dbar(rows, 0.0), abar(rows, 0.0);
  for (std::size_t q = 0; q < n; ++q) {
    dbar[row[q]] += weight[q] * elem_depth[q];
    abar[row[q]] += weight[q];
  }
  for (int j = 0; j < rows; ++j) dbar[j] = abar[j] > 0 ? dbar[j] / abar[j] : (j > 0 ? dbar[j - 1] : 0.0);
  std::vector<double> elem_w(n * K);
  for (std::size_t q = 0; q < n; ++q) {
    const double d = elem_depth[q];
    int j0 = 0;
    double f = 0;
    if (rows > 1 && d > dbar[0]) {
      if (d >= dbar[rows - 1]) {
        j0 = rows - 2;
        f = 1;
      } else {
        while (j0 + 2 < rows && dbar[j0 + 1] < d) ++j0;
        f = dbar[j0 + 1] > dbar[j0] ? (d - dbar[j0]) / (dbar[j0 + 1] - dbar[j0]) : 0.0;
      }
    }
    const int j1 = std::min(j0 + 1, rows - 1);
    for (int k = 0; k < K; ++k) elem_w[q * K + k] = (1 - f) * row_w[j0 * K + k] + f * row_w[j1 * K + k];
  }
  return elem_w;
}

}  // namespace

void TableInterpolator::load_lambda_fields(const table::TableData& t, const std::vector<double>& lambda_a) {
  const table::Grid& G = t.grid;
  const int ne = t.mesh.num_elements(), nn = static_cast<int>(no_.size()), np = static_cast<int>(pm_.size());
  fields_.assign(variants_.size(), {});
  const std::vector<double> area = element_areas(t.mesh);
  const std::vector<double> depth = element_depths(t.mesh);
  for (std::size_t v = 0; v < variants_.size(); ++v) {
    std::vector<ElementField> lines(np);
    bool ok = true;
    for (int jp = 0; jp < np && ok; ++jp) {
      ElementField& F = lines[jp];
      const table::PointData* T = step_response_point(t, static_cast<int>(v), jp, no_);
      if (!T || T->transient_rows < 1) {
        ok = false;
        break;
      }
      F.rows = T->transient_rows;
      const double* row_w = &T->transient_row_weights[0][0];
      F.row_w.assign(row_w, row_w + F.rows * table::kTransientRates);
      double total = 0;
      std::vector<int> elems;
      for (int e = 0; e < ne; ++e) {
        const int j = e / std::max(t.mesh.n_circumferential, 1);
        if (t.mesh.tissue[v][e] != 0 || j >= t.mesh.n_radial_media) continue;
        elems.push_back(e);
        F.row.push_back(std::min(j, F.rows - 1));
        F.weight.push_back(area[e]);
        total += area[e];
      }
      for (double& w : F.weight) w /= total;
      F.elem = elems;
      // Without the lumen nodes in the file: the row fits as they are.
      if (!t.mesh.intima_nodes.empty()) {
        for (int e : elems) F.depth.push_back(depth[e]);
        F.elem_w = depth_lag_weights(F.depth, F.row, F.weight, row_w, F.rows);
      }
      F.y.resize(elems.size() * nn);
      F.d.resize(elems.size() * nn);
      std::vector<double> y(nn);
      for (std::size_t q = 0; q < elems.size(); ++q) {
        for (int jn = 0; jn < nn; ++jn)
          y[jn] = lambda_a[std::size_t(G.index(static_cast<int>(v), jp, jn)) * ne + elems[q]];
        std::copy(y.begin(), y.end(), F.y.begin() + q * nn);
        pchip_slopes(no_.data(), y.data(), nn, F.d.data() + q * nn);
      }
    }
    if (ok) fields_[v] = std::move(lines);
  }
}

double TableInterpolator::element_lambda(const ElementField& F, std::size_t q, const double* x) const {
  const int nn = static_cast<int>(no_.size()), K = table::kTransientRates;
  const double* w = F.elem_w.data() + q * K;
  double N = 0;
  for (int k = 0; k < K; ++k) N += w[k] * x[k];
  const double* y = F.y.data() + q * nn;
  if (nn == 1) return y[0];
  N = std::clamp(N, no_.front(), no_.back());
  const int j = bracket(no_, N);
  return hermite(no_[j], no_[j + 1], y[j], y[j + 1], F.d[q * nn + j], F.d[q * nn + j + 1], N);
}

double TableInterpolator::lambda_mean_elements(const ElementField& F, const double* x) const {
  double mean = 0;
  for (std::size_t q = 0; q < F.weight.size(); ++q) mean += F.weight[q] * element_lambda(F, q, x);
  return mean;
}

std::vector<std::pair<int, double>> TableInterpolator::transient_lambda_field(int v, int jp, const double* x) const {
  std::vector<std::pair<int, double>> out;
  if (!has_lambda_fields(v)) return out;
  const ElementField& F = fields_[v][jp];
  if (F.elem_w.empty()) return out;
  for (std::size_t q = 0; q < F.weight.size(); ++q) out.push_back({F.elem[q], element_lambda(F, q, x)});
  return out;
}

bool TableInterpolator::has_element_fields(int v) const {
  if (!has_lambda_fields(v)) return false;
  for (const ElementField& F : fields_[v])
    if (F.elem_w.empty()) return false;
  return true;
}

std::vector<double> TableInterpolator::transient_lambda_elements(int v, double p_mean, const double* x,
                                                                 int n_elements) const {
  if (!has_element_fields(v)) return {};
  for (int e : fields_[v][0].elem)
    if (e >= n_elements) throw InputError("lambda_a field of " + std::to_string(n_elements) + " elements: the table has element " + std::to_string(e));
  std::vector<double> out(static_cast<std::size_t>(n_elements), 1.0);
  // out = (1 - t) field(jp) + t field(jp + 1) on the healthy media elements (the same on both lines)
  auto blend = [&](int jp, double t) {
    const ElementField& F = fields_[v][jp];
    const ElementField& G = fields_[v][t > 0 ? jp + 1 : jp];
    for (std::size_t q = 0; q < F.weight.size(); ++q) {
      const double a = element_lambda(F, q, x);
      out[static_cast<std::size_t>(F.elem[q])] = t > 0 ? (1 - t) * a + t * element_lambda(G, q, x) : a;
    }
  };
  if (pm_.size() == 1) {
    blend(0, 0.0);
    return out;
  }
  p_mean = std::clamp(p_mean, pm_.front(), pm_.back());
  const int jp = bracket(pm_, p_mean);
  blend(jp, (p_mean - pm_[jp]) / (pm_[jp + 1] - pm_[jp]));
  return out;
}

double TableInterpolator::departure_from_steady(int v, double p_mean, const std::vector<double>& lambda_a,
                                                double N_fallback, double* N_steady) const {
  if (N_steady) *N_steady = N_fallback;
  if (!has_element_fields(v)) return 0.0;
  const ElementField& F = fields_[v][0];  // the elements and their area weights are those of every line
  double mean = 0;
  for (std::size_t q = 0; q < F.weight.size(); ++q) {
    const auto e = static_cast<std::size_t>(F.elem[q]);
    if (e >= lambda_a.size())
      throw InputError("lambda_a field of " + std::to_string(lambda_a.size()) + " elements: the table has element " +
                       std::to_string(e));
    mean += F.weight[q] * lambda_a[e];
  }
  const double N = no_ratio_for_lambda_mean(v, p_mean, mean, N_fallback);
  if (N_steady) *N_steady = N;
  std::array<double, table::kTransientRates> x;
  x.fill(N);
  const std::vector<double> steady =
      transient_lambda_elements(v, p_mean, x.data(), static_cast<int>(lambda_a.size()));
  double d = 0;
  for (int e : F.elem) d = std::max(d, std::abs(lambda_a[static_cast<std::size_t>(e)] - steady[static_cast<std::size_t>(e)]));
  return d;
}

double TableInterpolator::lambda_mean_at(const ElementField& F, const double* n_rows) const {
  const int nn = static_cast<int>(no_.size());
  // Hermite basis per row (all elements of a row share N_j)
  double b[table::kMaxTransientRows][4];
  int jr[table::kMaxTransientRows];
  for (int j = 0; j < F.rows; ++j) {
    const double N = std::clamp(n_rows[j], no_.front(), no_.back());
    const int k = nn > 1 ? bracket(no_, N) : 0;
    jr[j] = k;
    if (nn == 1) {
      b[j][0] = 1;
      b[j][1] = b[j][2] = b[j][3] = 0;
      continue;
    }
    const double h = no_[k + 1] - no_[k], t = (N - no_[k]) / h, t2 = t * t, t3 = t2 * t;
    b[j][0] = 2 * t3 - 3 * t2 + 1;
    b[j][1] = (t3 - 2 * t2 + t) * h;
    b[j][2] = -2 * t3 + 3 * t2;
    b[j][3] = (t3 - t2) * h;
  }
  double mean = 0;
  const std::size_t m = F.weight.size();
  for (std::size_t q = 0; q < m; ++q) {
    const int j = F.row[q], k = jr[j];
    const double* y = F.y.data() + q * nn;
    const double* d = F.d.data() + q * nn;
    const double la = nn == 1 ? y[0] : b[j][0] * y[k] + b[j][1] * d[k] + b[j][2] * y[k + 1] + b[j][3] * d[k + 1];
    mean += F.weight[q] * la;
  }
  return mean;
}

double TableInterpolator::transient_lambda_mean(int v, double p_mean, const double* x) const {
  const auto& lines = fields_[v];
  auto at_line = [&](int jp) {
    const ElementField& F = lines[jp];
    // Per-element lags; with every lag at the same value (a steady state, and the bisection of
    // no_ratio_for_lambda_mean) all elements see that N, which the cheaper row path gives exactly.
    const bool uniform = std::all_of(x, x + table::kTransientRates, [&](double xk) { return xk == x[0]; });
    if (!F.elem_w.empty() && !uniform) return lambda_mean_elements(F, x);
    double n_rows[table::kMaxTransientRows];
    for (int j = 0; j < F.rows; ++j) {
      n_rows[j] = 0;
      for (int k = 0; k < table::kTransientRates; ++k) n_rows[j] += F.row_w[j * table::kTransientRates + k] * x[k];
    }
    return lambda_mean_at(F, n_rows);
  };
  const int np = static_cast<int>(pm_.size());
  if (np == 1) return at_line(0);
  p_mean = std::clamp(p_mean, pm_.front(), pm_.back());
  const int jp = bracket(pm_, p_mean);
  const double t = (p_mean - pm_[jp]) / (pm_[jp + 1] - pm_[jp]);
  return (1 - t) * at_line(jp) + t * at_line(jp + 1);
}

double TableInterpolator::no_ratio_for_lambda_mean(int v, double p_mean, double lambda_mean, double N_fallback) const {
  double x[table::kTransientRates];
  auto f = [&](double N) {
    std::fill(x, x + table::kTransientRates, N);
    return transient_lambda_mean(v, p_mean, x) - lambda_mean;
  };
  double a = no_.front(), b = no_.back(), fa = f(a), fb = f(b);
  if (std::abs(fb - fa) < 1e-9) return N_fallback;  // lambda_a does not depend on N (no regulation)
  if (fa * fb > 0) return std::abs(fa) < std::abs(fb) ? a : b;
  // Illinois (regula falsi with halving of the retained end): superlinear on this monotone function,
  // always bracketed. Stops at a bracket below 1e-12 (1 + |c|) or |f| < 1e-13 (lambda_a units: far below the
  // interpolation error).
  return bracketing::illinois(f, a, b, fa, fb, {bracketing::IllinoisRule::ScaledWidthThenResidual, 100, 1e-12, 1e-13});
}

// ---- the table's steady states (TableSteadyModel) --------------------------------------------------
namespace {

std::string mmHg_text(double pa) { return note_number(pa / units::mmHg); }

// The keys whose values differ between two canonical texts ("section.key=value" lines).
std::string differing_keys(const std::string& a, const std::string& b) {
  auto lines = [](const std::string& s) {
    std::vector<std::string> v;
    std::stringstream ss(s);
    for (std::string l; std::getline(ss, l);) v.push_back(l);
    return v;
  };
  const auto la = lines(a), lb = lines(b);
  std::string out;
  int shown = 0;
  for (const auto& l : lb) {
    if (std::find(la.begin(), la.end(), l) != la.end()) continue;
    const auto eq = l.find('=');
    const std::string key = l.substr(0, eq);
    std::string table_value = "(absent)";
    for (const auto& m : la)
      if (m.rfind(key + "=", 0) == 0) table_value = m.substr(eq + 1);
    if (shown++ < 4) out += (out.empty() ? "" : ", ") + key + " = " + l.substr(eq + 1) + " (table: " + table_value + ")";
  }
  if (shown > 4) out += ", ... (" + std::to_string(shown) + " keys)";
  return out;
}

}  // namespace

TableSteadyModel::TableSteadyModel(const Parameters& p, const LocalModelOptions& o, ModelNotes& notes)
    : p_(p), o_(o), notes_(notes), pchip_law_(p.surrogate.law == SurrogateLaw::Pchip) {
  path_ = o.table_path.empty() ? default_table_path() : o.table_path;
  try {
    const CachedTable cached = cached_table(path_);  // read once per process (runtime/local/table_cache.h)
    const table::TableData& t = *cached.meta;
    if (!t.complete())
      throw InputError("table " + path_ + ": incomplete, " + std::to_string(t.points_done()) + " of " +
                       std::to_string(t.grid.num_points()) + " points" +
                       (t.shard.empty() ? "" : " (shard " + t.shard + ": `vasotone tables merge` the shards first)"));
    hash_ = t.parameter_hash;
    const std::string run_hash = table::parameter_hash(p);
    if (run_hash != hash_)
      hash_reason_ = "table " + path_ + " was built with other parameters (hash " + hash_ + ", this run " + run_hash +
                     "; " + differing_keys(t.hashed_canonical, table::hashed_canonical(p)) + ")";
    interp_ = cached.steady;
    meta_ = cached.meta;
  } catch (const InputError& e) {
    unusable_ = e.what();
    if (o_.fallback == Fallback::Error || !o_.full_factory)
      throw InputError(unusable_ + (o_.fallback == Fallback::Error ? " (--fallback=error)" : " (and no FE fallback in this build)"));
  }
  if (!unusable_.empty()) notes_.say("unusable", unusable_ + ": using the full FE model for every query");
  if (!hash_reason_.empty()) {
    if (o_.fallback == Fallback::Error || !o_.full_factory)
      throw InputError(hash_reason_ + (o_.fallback == Fallback::Error ? " (--fallback=error)" : " (and no FE fallback in this build)"));
    notes_.say("hash", hash_reason_ + ": using the full FE model for every query");
  }
}

bool TableSteadyModel::usable(const LocalQuery& q, int& v) {
  if (!in_use()) return false;
  std::string kind, reason;
  v = interp_->variant(q.pathology, p_.tone.regulation);
  if (v < 0) {
    kind = "variant";
    reason = std::string("variant ") + to_string(q.pathology) + (p_.tone.regulation ? "" : "/no-regulation") +
             " is not in table " + path_;
  } else if (!(q.no_ratio >= 0) || !interp_->covers_no(q.no_ratio)) {
    kind = "no";
    reason = "N = " + note_number(q.no_ratio) + " outside the table's no_ratio axis [" +
             note_number(interp_->no_axis().front()) + ", " + note_number(interp_->no_axis().back()) + "]";
  } else if (!interp_->covers_pressure(q.mean_pressure)) {
    kind = "pressure";
    reason = "p_mean = " + mmHg_text(q.mean_pressure) + " mmHg outside the table's mean_pressure axis [" +
             mmHg_text(interp_->pressure_axis().front()) + ", " + mmHg_text(interp_->pressure_axis().back()) + "] mmHg";
  } else {
    return true;
  }
  fall_back(kind, reason, ": falling back to the full FE model (said once)");
  return false;
}

void TableSteadyModel::fall_back(const std::string& kind, const std::string& reason, const std::string& consequence) {
  if (o_.fallback == Fallback::Error) throw InputError(reason + " (--fallback=error)");
  if (!o_.full_factory) throw InputError(reason + " (and this vasotone has no FE fallback)");
  notes_.say(kind, reason + consequence);
}

int TableSteadyModel::variant(Pathology pathology) const {
  return in_use() ? interp_->variant(pathology, p_.tone.regulation) : -1;
}

LocalResponse TableSteadyModel::steady(int v, const LocalQuery& q) const {
  return interp_->response(v, q.mean_pressure, q.no_ratio, pchip_law_);
}

ChemistryState TableSteadyModel::steady_state(int v, const LocalQuery& q) const {
  ChemistryState s;
  s.no_ratio = q.no_ratio;
  s.mean_pressure = q.mean_pressure;
  s.pathology = q.pathology;
  double out[TableInterpolator::kQuantities];
  interp_->evaluate(v, q.mean_pressure, q.no_ratio, out);
  s.no_media_mean = out[TableInterpolator::NoMean];
  s.ros_media_mean = out[TableInterpolator::RosMean];
  s.owner = LocalSource::Table;
  return s;
}

void TableSteadyModel::load_fields() {
  if (fields_loaded_) return;
  fields_loaded_ = true;
  try {
    interp_ = cached_table_with_fields(path_);
  } catch (const InputError& e) {  // a damaged table: an error where the user asked for one
    if (o_.fallback == Fallback::Error) throw InputError(std::string(e.what()) + " (--fallback=error)");
    notes_.say("fields", std::string(e.what()) + ": transient lambda_a from the media-mean NO only");
  }
}

std::string TableSteadyModel::describe() const {
  if (!unusable_.empty()) return "full FE (table unusable: " + unusable_ + ")";
  std::string s = "table " + path_ + " (hash " + hash_ + ", N " + note_number(interp_->no_axis().front()) + ".." +
                  note_number(interp_->no_axis().back()) + ", p_mean " + mmHg_text(interp_->pressure_axis().front()) +
                  ".." + mmHg_text(interp_->pressure_axis().back()) + " mmHg, sweep to " +
                  mmHg_text(interp_->max_sweep_pressure()) + " mmHg, variants";
  for (int v = 0; v < interp_->num_variants(); ++v) s += " " + interp_->variant_info(v).name();
  s += ")";
  if (!hash_reason_.empty()) s += " NOT USED: parameter hash differs";
  return s;
}

}  // namespace vasotone
