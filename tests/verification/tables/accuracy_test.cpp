// Interpolation accuracy on a small real table (coarse mesh) against full solves at off-grid N, and the
// reason for the surrogate lines: without the offline refinement across the c > 0 kink the error is
// several times larger (docs/tables.md, section 6).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "offline/local/local_steady.h"
#include "runtime/local/local_model_table.h"
#include "tests/verification/tables/fe_line_table.h"

using namespace vasotone;

TEST_CASE("table A(p) at off-grid N within 0.5 % of the full model, refined lines beat plain node lines") {
  const Parameters p = testing::coarse_parameters();
  const std::string dir = testing::temp_dir("accuracy");
  const double pm = 100 * units::mmHg;
  const std::string out = dir + "/t.h5";
  testing::build_fe_line_table(p, {0.8, 0.9, 0.95, 0.9625, 0.975, 0.9875, 1.0, 1.0125, 1.025, 1.0375, 1.05, 1.0625, 1.075,
                                   1.0875, 1.1, 1.2, 1.5},
                               pm, out);
  const table::TableData t = table::read_table(out, false);
  table::TableData plain = t;
  plain.lines = table::coarse_surrogate_lines(plain);
  const TableInterpolator refined(t), coarse(plain);
  double e_refined = 0, e_plain = 0;
  for (double N : {0.93, 0.99375, 1.00625, 1.01875, 1.03125, 1.04375, 1.06875, 1.09375, 1.15}) {
    const LocalSteadyState full = offline::solve_local_steady(p, N, pm);
    for (const auto* I : {&refined, &coarse}) {
      const LocalResponse r = I->response(0, pm, N);
      double e = 0;
      for (double pk : full.sweep_pressure)
        e = std::max(e, std::abs(r.surrogate.area(pk) / full.fit.area(pk) - 1));
      (I == &refined ? e_refined : e_plain) = std::max(I == &refined ? e_refined : e_plain, e);
    }
  }
  INFO("max A(p) error: refined lines " << 100 * e_refined << " %, node lines " << 100 * e_plain << " %");
  CHECK(e_refined < 0.005);
  CHECK(e_plain > 2 * e_refined);
  std::filesystem::remove_all(dir);
}
