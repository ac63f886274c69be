// Refinement of the Eq. 27 coefficient lines (offline/tables/surrogate_grid.h).
#include "offline/tables/surrogate_grid.h"

#include <algorithm>
#include <cmath>

#include "common/bracketing.h"
#include "common/errors.h"
#include "common/pchip.h"
#include "common/surrogate.h"
#include "offline/sweep/pressure_sweep.h"

namespace vasotone::offline {

namespace {

void pchip(const std::vector<double>& x, const std::vector<double>& y, std::vector<double>& d) {
  d.assign(x.size(), 0.0);
  if (!x.empty()) pchip_slopes(x.data(), y.data(), static_cast<int>(x.size()), d.data());
}

// One line: FE areas per sweep pressure as PCHIP interpolants in N.
struct LineData {
  std::vector<double> N;                   // FE nodes
  std::vector<std::vector<double>> A, dA;  // [k][node]
  std::vector<double> p;                   // sweep pressures
  std::vector<double> area_at(double n) const {
    int j = 0;
    while (j + 2 < static_cast<int>(N.size()) && n > N[j + 1]) ++j;
    std::vector<double> out(p.size());
    for (std::size_t k = 0; k < p.size(); ++k)
      out[k] = N.size() == 1 ? A[k][0] : hermite(N[j], N[j + 1], A[k][j], A[k][j + 1], dA[k][j], dA[k][j + 1], n);
    return out;
  }
};

// Coefficient predictions on a line whose interpolation is split at its kinks.
Eq27::SlopeForm predict(const table::SurrogateLine& L, double n) {
  const int m = static_cast<int>(L.no_ratio.size());
  int j = 0;
  while (j + 2 < m && n > L.no_ratio[j + 1]) ++j;
  // segment [lo, hi] containing interval j
  int lo = 0, hi = m - 1;
  for (int k : L.kinks) {
    if (k <= j) lo = std::max(lo, k);
    if (k >= j + 1) hi = std::min(hi, k);
  }
  std::vector<double> x(L.no_ratio.begin() + lo, L.no_ratio.begin() + hi + 1), y(x.size()), d;
  Eq27::SlopeForm out{};
  for (int c = 0; c < 4; ++c) {
    for (int k = lo; k <= hi; ++k) y[k - lo] = L.coef[k][c];
    pchip(x, y, d);
    out[c] = hermite(x[j - lo], x[j + 1 - lo], y[j - lo], y[j + 1 - lo], d[j - lo], d[j + 1 - lo], n);
  }
  return out;
}

void insert_node(table::SurrogateLine& L, double n, const Eq27::SlopeForm& c) {
  const auto it = std::upper_bound(L.no_ratio.begin(), L.no_ratio.end(), n);
  const int pos = static_cast<int>(it - L.no_ratio.begin());
  L.no_ratio.insert(it, n);
  L.coef.insert(L.coef.begin() + pos, c);
  L.refit.insert(L.refit.begin() + pos, 1);
  for (int& k : L.kinks)
    if (k >= pos) ++k;
}

}  // namespace

RefineReport refine_surrogate_lines(table::TableData& t, const RefineOptions& o) {
  if (!t.complete()) throw std::logic_error("refine_surrogate_lines: the table is not complete");
  RefineReport rep;
  std::vector<table::SurrogateLine> lines;
  for (std::size_t v = 0; v < t.grid.variants.size(); ++v)
    for (std::size_t jp = 0; jp < t.grid.mean_pressure.size(); ++jp)
      lines.push_back(refine_surrogate_line(t, static_cast<int>(v), static_cast<int>(jp), o, &rep));
  t.lines = std::move(lines);
  return rep;
}

namespace {

// Line (v, jp) of the table: its FE sweep areas with their PCHIP slopes in N (D) and its FE nodes' fits (L).
void line_from_table(const table::TableData& t, int v, int jp, LineData& D, table::SurrogateLine& L) {
  const table::Grid& G = t.grid;
  D.N = G.no_ratio;
  const int nn = static_cast<int>(D.N.size());
  const auto& first = t.points[G.index(v, jp, 0)];
  D.p = first.sweep_pressure;
  D.A.assign(D.p.size(), std::vector<double>(nn));
  D.dA.resize(D.p.size());
  for (int jn = 0; jn < nn; ++jn) {
    const auto& P = t.points[G.index(v, jp, jn)];
    for (std::size_t k = 0; k < D.p.size(); ++k) D.A[k][jn] = P.sweep_area[k];
    L.no_ratio.push_back(D.N[jn]);
    L.coef.push_back(P.fit.to_slope_form());
    L.refit.push_back(0);
  }
  for (std::size_t k = 0; k < D.p.size(); ++k) pchip(D.N, D.A[k], D.dA[k]);
}

// The Eq. 27 fit (a, b, s = b/c, d) of the PCHIP-interpolated FE areas at N = n, counted in the report.
struct Refit {
  const LineData& D;
  RefineReport& rep;
  Eq27::SlopeForm operator()(double n) const {
    ++rep.refits;
    const SurrogateFit f = fit_surrogate(D.p, D.area_at(n));
    return f.surrogate.coefficients.to_slope_form();
  }
};

// 1. Kinks between FE nodes on different branches (b on its bound on one side only), found by bisection.
void add_kinks(table::SurrogateLine& L, const LineData& D, const RefineOptions& o, const Refit& refit,
               RefineReport& rep) {
  auto on_bound = [&](const Eq27::SlopeForm& c) { return c[1] <= o.b_bound; };
  const int nn = static_cast<int>(D.N.size());
  std::vector<std::pair<double, Eq27::SlopeForm>> kink_nodes;
  for (int jn = 0; jn + 1 < nn; ++jn) {
    if (on_bound(L.coef[jn]) == on_bound(L.coef[jn + 1])) continue;
    double lo = D.N[jn], hi = D.N[jn + 1];
    const bool lo_bound = on_bound(L.coef[jn]);
    Eq27::SlopeForm c_bound = lo_bound ? L.coef[jn] : L.coef[jn + 1];
    double n_bound = lo_bound ? lo : hi;
    auto lo_side = [&](double mid) {  // keeps the last point on the bound side
      const auto c = refit(mid);
      if (on_bound(c)) {
        n_bound = mid;
        c_bound = c;
      }
      return on_bound(c) == lo_bound;
    };
    bracketing::bisect(lo, hi, lo_side, {o.kink_bisections});  // kink_bisections halvings, no width test
    // The node on the bound side closest to the switch: there both branches (nearly) coincide.
    if (n_bound > D.N[jn] && n_bound < D.N[jn + 1]) kink_nodes.push_back({n_bound, c_bound});
    else kink_nodes.push_back({lo_bound ? D.N[jn] : D.N[jn + 1], c_bound});
  }
  for (const auto& [n, c] : kink_nodes) {
    const auto it = std::find(L.no_ratio.begin(), L.no_ratio.end(), n);
    if (it == L.no_ratio.end()) {
      insert_node(L, n, c);
      ++rep.nodes_added;
    }
    L.kinks.push_back(static_cast<int>(std::find(L.no_ratio.begin(), L.no_ratio.end(), n) - L.no_ratio.begin()));
    ++rep.kinks;
  }
  std::sort(L.kinks.begin(), L.kinks.end());
}

// 2. Refinement at midpoints. Only intervals next to new nodes can change their prediction (PCHIP slopes are
// local), so later rounds test those; a final pass over all intervals confirms. Returns the largest midpoint
// error of the last full pass.
double refine_midpoints(table::SurrogateLine& L, const LineData& D, const RefineOptions& o, const Refit& refit,
                        RefineReport& rep) {
  double last_max = 0;
  std::vector<double> dirty;  // left ends of intervals to test (empty: all)
  bool full_pass = true;
  for (int round = 0; round < 4 * o.max_rounds; ++round) {
    std::vector<std::pair<double, Eq27::SlopeForm>> add;
    double round_max = 0;
    for (std::size_t j = 0; j + 1 < L.no_ratio.size(); ++j) {
      if (!full_pass && !std::binary_search(dirty.begin(), dirty.end(), L.no_ratio[j])) continue;
      const double mid = 0.5 * (L.no_ratio[j] + L.no_ratio[j + 1]);
      const auto c = refit(mid);
      const Eq27 S = Eq27::from_slope_form(c), P = Eq27::from_slope_form(predict(L, mid));
      double e = 0;
      for (double p : D.p) e = std::max(e, std::abs(P.area(p) / S.area(p) - 1));
      round_max = std::max(round_max, e);
      if (e > o.tolerance) add.push_back({mid, c});
    }
    if (full_pass) last_max = round_max;
    if (add.empty()) {
      if (full_pass) break;
      full_pass = true;  // confirm everything once more
      continue;
    }
    if (round >= 2 * o.max_rounds) break;  // give up refining: last_max reports what is left
    for (const auto& [n, c] : add) insert_node(L, n, c);
    rep.nodes_added += static_cast<int>(add.size());
    // intervals within two of a new node
    dirty.clear();
    for (const auto& [n, c] : add) {
      const int k = static_cast<int>(std::find(L.no_ratio.begin(), L.no_ratio.end(), n) - L.no_ratio.begin());
      for (int q = std::max(0, k - 2); q <= std::min(static_cast<int>(L.no_ratio.size()) - 2, k + 1); ++q)
        dirty.push_back(L.no_ratio[q]);
    }
    std::sort(dirty.begin(), dirty.end());
    full_pass = false;
  }
  return last_max;
}

}  // namespace

table::SurrogateLine refine_surrogate_line(const table::TableData& t, int v, int jp, const RefineOptions& o,
                                           RefineReport* report) {
  RefineReport& rep = *report;
  LineData D;
  table::SurrogateLine L;
  line_from_table(t, v, jp, D, L);
  const Refit refit{D, rep};
  add_kinks(L, D, o, refit, rep);
  const double last_max = refine_midpoints(L, D, o, refit, rep);
  rep.max_midpoint_error = std::max(rep.max_midpoint_error, last_max);
  return L;
}

}  // namespace vasotone::offline
