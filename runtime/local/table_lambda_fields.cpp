// The table's element lambda_a fields: transient fields, departures from steady (runtime/local/table_interpolator.h).
#include "runtime/local/table_interpolator.h"

#include <algorithm>
#include <cmath>

#include "common/bracketing.h"
#include "common/errors.h"
#include "common/polygon.h"

namespace vasotone {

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
    if (e >= n_elements)
      throw InputError("lambda_a field of " + std::to_string(n_elements) + " elements: the table has element " +
                       std::to_string(e));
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
  const std::vector<double> steady = transient_lambda_elements(v, p_mean, x.data(), static_cast<int>(lambda_a.size()));
  double d = 0;
  for (int e : F.elem)
    d = std::max(d, std::abs(lambda_a[static_cast<std::size_t>(e)] - steady[static_cast<std::size_t>(e)]));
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

}  // namespace vasotone
