// Where the table's transient error comes from, on the shipped table (docs/tables.md, section 7): along the
// Sect. 3.1 TAWSS ramps (N 1 -> 1.55 / 0.45 over 2 min, i.e. +-50 % TAWSS at the default basal 1.25 Pa;
// p_mean = 100 mmHg, a table node; slow steps of 30 s) the unloaded lumen area A(0) of
//   (a) the full model's own transient lambda_a field (WallChemistry, as the full LocalModel steps it),
//   (b) the table's reconstructed field (per-element lags, TableInterpolator::transient_lambda_field)
//       swept with the FE model: (b) - (a) is the error of the chemistry reconstruction,
//   (c) the table model's answer (the tabulated steady state with the same lambda_a mean): (c) - (b) is the
//       error of mapping a non-uniform field onto a steady state.
// Once the tone has settled all three agree; while it switches both parts are measured and bounded by the
// figures documented in docs/tables.md (not targets: issue 7 wants them far smaller).
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "common/config.h"
#include "common/table_io.h"
#include "common/units.h"
#include "offline/chemistry/wall_chemistry.h"
#include "offline/fe/cross_section_model.h"
#include "offline/sweep/pressure_sweep.h"
#include "runtime/local_model_table.h"

using namespace vasotone;
using namespace vasotone::offline;

namespace {
struct Split {
  double reconstruction = 0, mapping = 0;  // max relative A(0) errors while the tone switches
  double settled = 0;                      // max relative difference of (b), (c) from (a) for t >= 2.5 min
};

Split ramp_split(const Parameters& p, const table::TableData& t, const TableInterpolator& I, double n_end) {
  const double pm = 100 * units::mmHg, dt = 30.0;
  int jp = -1;
  for (std::size_t k = 0; k < t.grid.mean_pressure.size(); ++k)
    if (std::abs(t.grid.mean_pressure[k] - pm) < 1e-6) jp = static_cast<int>(k);
  REQUIRE(jp >= 0);
  const int v = I.variant(Pathology::Healthy, true);
  CrossSectionModel model(p);
  WallChemistry chem(p, model, pm);
  chem.reset_to_basal(0.0);
  chem.set_endothelium(endothelium_for_no_ratio(1.0));
  chem.solve_steady();
  std::array<double, table::kTransientRates> x;
  x.fill(1.0);
  auto unloaded_area = [&](const std::vector<double>& field) {
    return pressure_sweep(model, element_state_from_active_stretch(p, model.mesh(), field), p.sweep).area.front();
  };
  Split s;
  double n0 = 1.0;
  std::printf("N -> %.2f:  t [min]   A(0) [cm^2]: (a) full field  (b) table field  (c) table answer\n", n_end);
  for (int k = 1; k <= 6; ++k) {
    const double time = k * dt, N = 1.0 + (n_end - 1.0) * std::min(time / 120.0, 1.0);
    // the full LocalModel's step (offline/local/full_local_model.cpp)
    const ChemFields f = chem.fields();
    chem.set_fields(f, 0.0);
    chem.set_endothelium(linear_ramp(endothelium_for_no_ratio(n0), endothelium_for_no_ratio(N), 0.0, dt));
    chem.update_mechanics();
    chem.advance(dt);
    const std::vector<double> full = chem.element_lambda_a();
    // the table model's step (runtime/local_model_table.cpp)
    for (int q = 0; q < table::kTransientRates; ++q) x[q] = lag_update(x[q], table::transient_rates()[q], n0, N, dt);
    n0 = N;
    std::vector<double> rebuilt = full;  // elements without SMC: lambda_a is not used
    const auto field = I.transient_lambda_field(v, jp, x.data());
    REQUIRE(!field.empty());
    for (const auto& [e, la] : field) rebuilt[e] = la;
    const double mean = I.transient_lambda_mean(v, pm, x.data());
    const LocalResponse answer = I.response(v, pm, I.no_ratio_for_lambda_mean(v, pm, mean, N));
    const double a = unloaded_area(full), b = unloaded_area(rebuilt);
    const double c = units::pi * answer.unloaded_radius * answer.unloaded_radius;
    std::printf("             %4.1f         %.4f          %.4f           %.4f\n", time / 60, a / units::cm2,
                b / units::cm2, c / units::cm2);
    if (time >= 150.0) {
      s.settled = std::max({s.settled, std::abs(b / a - 1), std::abs(c / a - 1)});
    } else {
      s.reconstruction = std::max(s.reconstruction, std::abs(b / a - 1));
      s.mapping = std::max(s.mapping, std::abs(c / b - 1));
    }
  }
  std::printf("  max while switching: reconstruction %.2f %%, mapping %.2f %%; settled %.3f %%\n",
              100 * s.reconstruction, 100 * s.mapping, 100 * s.settled);
  return s;
}
}  // namespace

TEST_CASE("table transients on the shipped table: the A(0) error split into reconstruction and mapping") {
  const std::string path = std::string(VASOTONE_SOURCE_DIR) + "/tables/default.h5";
  const Parameters p;  // defaults, as the shipped table
  const table::TableData t = table::read_table(path, false);
  REQUIRE(t.parameter_hash == table::parameter_hash(p));
  TableInterpolator I(t);
  I.load_lambda_fields(t, table::read_point_field(path, "/points/lambda_a", t.grid.num_points(), t.mesh.num_elements()));
  const Split up = ramp_split(p, t, I, 1.55), down = ramp_split(p, t, I, 0.45);
  // At rest the reconstruction and the mapping are exact up to the table's interpolation.
  CHECK(up.settled < 2e-3);
  CHECK(down.settled < 2e-3);
  // Measured 2026-12-15 (docs/tables.md, section 7): up 6.8 % / 7.0 %, down 0.8 % / 1.4 %; bounds with a margin.
  CHECK(up.reconstruction < 0.1);
  CHECK(up.mapping < 0.1);
  CHECK(down.reconstruction < 0.02);
  CHECK(down.mapping < 0.03);
}
