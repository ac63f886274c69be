// Accuracy of a local-model table against full-model solves at off-grid points (issue 5, docs/tables.md).
//
//   table_accuracy_bench TABLE.h5 REFERENCE.h5 [--markdown]
//
// REFERENCE.h5 is a table built by the same builder (the full local model) at points that are not nodes of
// TABLE.h5, e.g. pipelines/grids/default-check.toml. For every reference point the interpolated surrogate
// of TABLE.h5 is compared with the reference point's own Eq. 27 surrogate (what the full model hands the
// coupling) and with its FE sweep areas, over the reference's sweep pressures. At reference points on a
// p_mean node of the table it also reports the error of interpolating the same surrogate lines in
// (a, b, c, d) instead of (a, b, s = b/c, d).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "common/surrogate.h"
#include <fmt/format.h>

#include "common/table/table_io.h"
#include "common/units.h"
#include "runtime/local/local_model_table.h"

using namespace vasotone;

namespace {
struct Stat {
  double max = 0, sum2 = 0;
  int n = 0;
  std::string where;
  void add(double e, const std::string& w) {
    if (e > max) {
      max = e;
      where = w;
    }
    sum2 += e * e;
    ++n;
  }
  double rms() const { return n ? std::sqrt(sum2 / n) : 0.0; }
};
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s TABLE.h5 REFERENCE.h5 [--markdown]\n", argv[0]);
    return 2;
  }
  const bool markdown = argc > 3 && std::string(argv[3]) == "--markdown";
  const bool verbose = argc > 3 && std::string(argv[3]) == "--points";
  try {
    const table::TableData T = table::read_table(argv[1], false), R = table::read_table(argv[2], false);
    if (T.parameter_hash != R.parameter_hash) {
      std::fprintf(stderr, "the tables were built with different parameters (%s vs %s)\n", T.parameter_hash.c_str(),
                   R.parameter_hash.c_str());
      return 2;
    }
    const TableInterpolator I(T);
    std::map<std::string, Stat> fit_err, fe_err, ref_fit_err, abcd_err, no_err, lambda_err, radius_err;
    for (int i = 0; i < R.grid.num_points(); ++i) {
      if (!R.done[i]) continue;
      const table::Variant& var = R.grid.variants[R.grid.variant_of(i)];
      const int v = I.variant(var.pathology, var.regulation);
      if (v < 0) continue;
      const double N = R.grid.no_ratio[R.grid.no_of(i)], pm = R.grid.mean_pressure[R.grid.pressure_of(i)];
      if (!I.covers_no(N) || !I.covers_pressure(pm)) continue;
      const table::PointData& P = R.points[i];
      const LocalResponse r = I.response(v, pm, N);
      const Eq27 ref = P.fit;
      const std::string where = fmt::format("N = {:.5g}, p_mean = {:.4g} mmHg", N, pm / units::mmHg);
      double ef = 0, efe = 0, eref = 0;
      for (std::size_t k = 0; k < P.sweep_pressure.size(); ++k) {
        const double p = P.sweep_pressure[k], A = r.surrogate.area(p);
        ef = std::max(ef, std::abs(A / ref.area(p) - 1));
        efe = std::max(efe, std::abs(A / P.sweep_area[k] - 1));
        eref = std::max(eref, std::abs(ref.area(p) / P.sweep_area[k] - 1));
      }
      const std::string key = var.name();
      if (verbose)
        std::printf("%s %s: vs full Eq. 27 %.4f %%, vs FE %.3f %%, full fit vs FE %.3f %%, lambda_a %.4f (table %.4f)\n",
                    key.c_str(), where.c_str(), 100 * ef, 100 * efe, 100 * eref, P.media.lambda_a, r.media.lambda_a);
      fit_err[key].add(ef, where);
      fe_err[key].add(efe, where);
      ref_fit_err[key].add(eref, where);
      no_err[key].add(std::abs(r.media.no_ratio - P.media.no_ratio), where);
      lambda_err[key].add(std::abs(r.media.lambda_a - P.media.lambda_a), where);
      radius_err[key].add(std::abs(r.unloaded_radius / std::sqrt(P.unloaded_area / units::pi) - 1), where);
      // The same surrogate line interpolated in (a, b, c, d) instead of (a, b, s = b/c, d), at p_mean nodes.
      const auto& pn = T.grid.mean_pressure;
      const auto it = std::find(pn.begin(), pn.end(), pm);
      if (it != pn.end()) {
        const table::SurrogateLine& L = T.lines[v * pn.size() + (it - pn.begin())];
        const int m = static_cast<int>(L.no_ratio.size());
        int j = 0;
        while (j + 2 < m && N > L.no_ratio[j + 1]) ++j;
        int lo = 0, hi = m - 1;
        for (int k : L.kinks) {
          if (k <= j) lo = std::max(lo, k);
          if (k >= j + 1) hi = std::min(hi, k);
        }
        double coef[4];
        for (int c = 0; c < 4; ++c) {
          std::vector<double> x(L.no_ratio.begin() + lo, L.no_ratio.begin() + hi + 1), y, d(x.size());
          for (int k = lo; k <= hi; ++k) y.push_back(c == 2 ? L.coef[k][1] / L.coef[k][2] : L.coef[k][c]);
          pchip_slopes(x.data(), y.data(), static_cast<int>(x.size()), d.data());
          coef[c] = hermite(x[j - lo], x[j + 1 - lo], y[j - lo], y[j + 1 - lo], d[j - lo], d[j + 1 - lo], N);
        }
        const Surrogate direct = Surrogate::eq27(coef[0], coef[1], std::max(coef[2], 1e-300), coef[3]);
        double e = 0;
        for (double p : P.sweep_pressure) e = std::max(e, std::abs(direct.area(p) / ref.area(p) - 1));
        abcd_err[key].add(e, where);
      }
    }
    if (markdown) {
      std::printf("| variant | points | A(p) vs full model's Eq. 27, max | rms | worst at | A(p) vs FE sweep, max | full model's own Eq. 27 vs FE, max | (a,b,c,d) interpolated directly, max | media-mean NO, max abs | media-mean lambda_a, max abs | unloaded radius, max |\n");
      std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    }
    for (const auto& [key, s] : fit_err) {
      const Stat& a = abcd_err[key];
      if (markdown)
        std::printf("| %s | %d | %.3f %% | %.3f %% | %s | %.2f %% | %.2f %% | %s | %.2e | %.2e | %.3f %% |\n", key.c_str(), s.n,
                    100 * s.max, 100 * s.rms(), s.where.c_str(), 100 * fe_err[key].max, 100 * ref_fit_err[key].max,
                    a.n ? (std::to_string(100 * a.max).substr(0, 6) + " %").c_str() : "-", no_err[key].max,
                    lambda_err[key].max, 100 * radius_err[key].max);
      else
        std::printf("%s: %d points; A(p) vs full Eq. 27: max %.4f %% (%s), rms %.4f %%; vs FE sweep max %.3f %% (full "
                    "model's own fit: %.3f %%); direct (a,b,c,d): max %.4f %% over %d points; media NO %.2e, lambda_a "
                    "%.2e, unloaded radius %.4f %%\n",
                    key.c_str(), s.n, 100 * s.max, s.where.c_str(), 100 * s.rms(), 100 * fe_err[key].max,
                    100 * ref_fit_err[key].max, 100 * a.max, a.n, no_err[key].max, lambda_err[key].max,
                    100 * radius_err[key].max);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "table_accuracy_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
