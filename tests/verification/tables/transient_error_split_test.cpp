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
#include "common/table/table_io.h"
#include "common/units.h"
#include "offline/chemistry/wall_chemistry.h"
#include "offline/fe/cross_section_model.h"
#include "offline/sweep/pressure_sweep.h"
#include "runtime/local/local_model_table.h"

using namespace vasotone;
using namespace vasotone::offline;

namespace {
struct Split {
  double reconstruction = 0, mapping = 0;  // max relative A(0) errors while the tone switches
  double settled = 0;                      // max relative difference of (b), (c) from (a) for t >= 2.5 min
  // The table path's switch test (TableInterpolator::departure_from_steady): of the table's reconstructed field
  // (largest while switching, largest once settled) and of the full model's own field.
  double departure_switching = 0, departure_settled = 0, full_departure_max = 0, full_departure_last = 0;
  double mean_mismatch = 0;  // |lambda_a mean of the steady state picked by the departure - the field's mean|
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
    // the table model's step (LagTransientModel::advance, runtime/local/lag_transient_model.cpp)
    for (int q = 0; q < table::kTransientRates; ++q) x[q] = lag_update(x[q], table::transient_rates()[q], n0, N, dt);
    n0 = N;
    std::vector<double> rebuilt = full;  // elements without SMC: lambda_a is not used
    const auto field = I.transient_lambda_field(v, jp, x.data());
    REQUIRE(!field.empty());
    for (const auto& [e, la] : field) rebuilt[e] = la;
    const double mean = I.transient_lambda_mean(v, pm, x.data());
    const LocalResponse answer = I.response(v, pm, I.no_ratio_for_lambda_mean(v, pm, mean, N));
    // The switch test on the reconstructed field (any p_mean: the element field is interpolated in p_mean as
    // the mean is) and on the full model's field; the steady state it compares with has the field's mean.
    const int ne = model.mesh().num_elements();
    double n_steady = 0;
    const double dep = I.departure_from_steady(v, pm, I.transient_lambda_elements(v, pm, x.data(), ne), N, &n_steady);
    std::array<double, table::kTransientRates> xs;
    xs.fill(n_steady);
    s.mean_mismatch = std::max(s.mean_mismatch, std::abs(I.transient_lambda_mean(v, pm, xs.data()) - mean));
    const double full_dep = I.departure_from_steady(v, pm, full, N, nullptr);
    const double a = unloaded_area(full), b = unloaded_area(rebuilt);
    const double c = units::pi * answer.unloaded_radius * answer.unloaded_radius;
    std::printf("             %4.1f         %.4f          %.4f           %.4f\n", time / 60, a / units::cm2,
                b / units::cm2, c / units::cm2);
    std::printf("             departure from the steady field: table %.4f, full %.4f\n", dep, full_dep);
    s.full_departure_max = std::max(s.full_departure_max, full_dep);
    s.full_departure_last = full_dep;
    if (time >= 150.0) {
      s.settled = std::max({s.settled, std::abs(b / a - 1), std::abs(c / a - 1)});
      s.departure_settled = std::max(s.departure_settled, dep);
    } else {
      s.departure_switching = std::max(s.departure_switching, dep);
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
  // The table path's switch (coupling.table_transient_tolerance = 0.005, docs/tables.md section 7) sees both
  // ramps while they switch the tone, on the table's field and on the full model's; the table's lags settle
  // within 30 s of the ramp's end (too fast: the reconstruction error), the full model's field an order of
  // factor 4 or more within 1 min (the hand-back to the table waits for it, tested end to end in
  // check_consistency_cli_test.cpp); the steady field compared with has the field's mean.
  const double tol = Parameters{}.coupling.table_transient_tolerance;
  for (const Split* r : {&up, &down}) {
    CHECK(r->departure_switching > tol);
    CHECK(r->departure_settled < 0.5 * tol);
    CHECK(r->full_departure_max > tol);
    // (default reading of 2026-12-17: 0.0078 / 0.044 = 0.18 for the ramp up; 0.1 with the literal reading)
    CHECK(r->full_departure_last < 0.25 * r->full_departure_max);
    CHECK(r->mean_mismatch < 1e-9);
  }
}

TEST_CASE("table transients: a state at rest is its own tabulated steady field, at and between p_mean nodes") {
  const std::string path = std::string(VASOTONE_SOURCE_DIR) + "/tables/default.h5";
  const Parameters p;
  const table::TableData t = table::read_table(path, false);
  TableInterpolator I(t);
  I.load_lambda_fields(t, table::read_point_field(path, "/points/lambda_a", t.grid.num_points(), t.mesh.num_elements()));
  const int v = I.variant(Pathology::Healthy, true), ne = t.mesh.num_elements();
  for (double pm_mmHg : {100.0, 107.5}) {
    for (double N : {0.97, 1.0, 1.013, 1.03, 1.2}) {
      INFO("p_mean " << pm_mmHg << " mmHg, N " << N);
      const double pm = pm_mmHg * units::mmHg;
      std::array<double, table::kTransientRates> x;
      x.fill(N);
      double n_steady = 0;
      CHECK(I.departure_from_steady(v, pm, I.transient_lambda_elements(v, pm, x.data(), ne), N, &n_steady) < 1e-9);
      // where lambda_a varies with N the steady state found is N itself
      if (N > 0.99 && N < 1.05) CHECK(n_steady == Approx(N).epsilon(1e-7));
    }
  }
}
