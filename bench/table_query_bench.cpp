// Cost of one interpolated steady query of the table LocalModel (issue 5 target: < 1 us), for both lumen
// laws (surrogate.law = eq27: coefficients; pchip: the sweep areas interpolated and the PCHIP law built).
//
//   table_query_bench [TABLE.h5]     (default: the shipped table)
//
// Times LocalModel::steady at pseudo-random (N, p_mean) inside the axes (a different point every call, so
// nothing is cached), after a warm-up; prints ns per query, best of 5 repetitions.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "common/config.h"
#include "common/table/table_io.h"
#include "common/units.h"
#include "runtime/local/local_model.h"

using namespace vasotone;

int main(int argc, char** argv) {
  try {
    const std::string path = argc > 1 ? argv[1] : default_table_path();
    const table::TableData t = table::read_table(path, false);
    // Parameters of the table itself (so the hash matches).
    Parameters p;
    apply_toml_text(p, "", "defaults");
    LocalModelOptions o;
    o.table_path = path;
    o.fallback = Fallback::Error;
    // Rebuild the parameter set from the table's canonical text: section.key=value lines.
    {
      std::string line;
      for (std::size_t pos = 0; pos < t.parameters_canonical.size();) {
        const std::size_t end = t.parameters_canonical.find('\n', pos);
        line = t.parameters_canonical.substr(pos, end - pos);
        pos = end == std::string::npos ? t.parameters_canonical.size() : end + 1;
        if (line.rfind("network.", 0) == 0 || line.empty()) continue;
        try {
          apply_override(p, line);
        } catch (const std::exception&) {
        }
      }
    }
    for (const SurrogateLaw law : {SurrogateLaw::Eq27, SurrogateLaw::Pchip}) {
    p.surrogate.law = law;
    auto model = make_table_local_model(p, o);
    const double n0 = t.grid.no_ratio.front(), n1 = t.grid.no_ratio.back();
    const double p0 = t.grid.mean_pressure.front(), p1 = t.grid.mean_pressure.back();
    const Pathology path_kind = t.grid.variants[0].pathology;
    const int n = 2000000;
    double best = 1e300, sink = 0;
    std::uint64_t s = 12345;
    auto uniform = [&s] {
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      return (s >> 11) * (1.0 / 9007199254740992.0);
    };
    for (int rep = 0; rep < 6; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < n; ++i) {
        const LocalQuery q{n0 + (n1 - n0) * uniform(), p0 + (p1 - p0) * uniform(), path_kind};
        sink += model->steady(q).surrogate.coefficients.a;
      }
      const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / n;
      if (rep > 0) best = std::min(best, ns);  // the first repetition is the warm-up
    }
    // One transient step (lag update, transient lambda_a field, bisection), from a steady start.
    double best_t = 1e300;
    const int m = 2000;
    for (int rep = 0; rep < 4; ++rep) {
      ChemistryState st = model->steady_state({1.0, 100 * units::mmHg, path_kind}), next;
      const auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < m; ++i) {
        const LocalQuery q{n0 + (std::min(n1, 3.0) - n0) * uniform(), p0 + (p1 - p0) * uniform(), path_kind};
        sink += model->advance(st, q, 60.0, &next).surrogate.coefficients.a;
        st = next;
      }
      const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / m;
      if (rep > 0) best_t = std::min(best_t, us);
    }
    std::printf("table %s: %d N x %d p_mean nodes, %zu variants\n", path.c_str(), static_cast<int>(t.grid.no_ratio.size()),
                static_cast<int>(t.grid.mean_pressure.size()), t.grid.variants.size());
    std::printf("one steady query (LocalModel::steady, random N and p_mean): %.1f ns (best of 5 x %d)   [checksum %.3g]\n",
                best, n, sink);
    std::printf("one transient step (LocalModel::advance, 60 s, random N and p_mean): %.1f us (best of 3 x %d)\n", best_t, m);
    std::printf("  (surrogate.law = %s)\n", to_string(law));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "table_query_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
