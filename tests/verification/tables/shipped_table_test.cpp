// The shipped table tables/default.h5 against the current code: a table is only as good as the code that
// built it, and the parameter hash cannot see code changes. Two points are recomputed with the full
// local model and compared with the stored ones; the basal state (N = 1) must come out of the table
// exactly as from a direct FE sweep at uniform lambda_a = lambda_b.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "common/config.h"
#include "common/table/table_io.h"
#include "offline/fe/cross_section_model.h"
#include "offline/sweep/pressure_sweep.h"
#include "offline/tables/point_solver.h"
#include "offline/tables/builder.h"
#include "runtime/local/local_model.h"

using namespace vasotone;

namespace {
const std::string kTable = std::string(VASOTONE_SOURCE_DIR) + "/tables/default.h5";
}

TEST_CASE("shipped table: complete, built with the default parameters, recomputed points agree") {
  const table::TableData t = table::read_table(kTable, false);
  REQUIRE(t.complete());
  const Parameters p;  // defaults
  INFO("rebuild with pipelines/build_default_table.sh if the defaults changed");
  REQUIRE(t.parameter_hash == table::parameter_hash(p));
  const table::Grid& G = t.grid;
  // One healthy point in the tone switch and one calcified point, away from the step-response (N = 1, 1.2) nodes.
  struct Probe {
    int v;
    double N, p_mmHg;
  };
  for (const Probe pr : {Probe{0, 1.0125, 100}, Probe{1, 0.95, 150}}) {
    int jn = -1, jp = -1;
    for (std::size_t k = 0; k < G.no_ratio.size(); ++k)
      if (std::abs(G.no_ratio[k] - pr.N) < 1e-12) jn = static_cast<int>(k);
    for (std::size_t k = 0; k < G.mean_pressure.size(); ++k)
      if (std::abs(G.mean_pressure[k] - pr.p_mmHg * units::mmHg) < 1e-6) jp = static_cast<int>(k);
    REQUIRE(jn >= 0);
    REQUIRE(jp >= 0);
    const int i = G.index(pr.v, jp, jn);
    offline::PointSpec s;
    s.index = i;
    s.variant_index = pr.v;
    s.variant = G.variants[pr.v];
    s.no_ratio = G.no_ratio[jn];
    s.mean_pressure = G.mean_pressure[jp];
    const table::PointData d = offline::solve_table_point(offline::variant_parameters(p, s.variant), s);
    const table::PointData& T = t.points[i];
    INFO("point " << i << " (" << s.variant.name() << ", N = " << s.no_ratio << ", p_mean = " << pr.p_mmHg << " mmHg)");
    REQUIRE(d.sweep_area.size() == T.sweep_area.size());
    for (std::size_t k = 0; k < d.sweep_area.size(); ++k) CHECK(d.sweep_area[k] == Approx(T.sweep_area[k]).epsilon(1e-8));
    CHECK(d.media.no_ratio == Approx(T.media.no_ratio).epsilon(1e-8));
    CHECK(d.media.lambda_a == Approx(T.media.lambda_a).epsilon(1e-8));
    const Eq27 a = d.fit, b = T.fit;
    for (double pk : d.sweep_pressure) CHECK(a.area(pk) == Approx(b.area(pk)).epsilon(1e-6));
  }
}

TEST_CASE("shipped table: the basal state (N = 1) is exact at any p_mean") {
  const Parameters p;
  LocalModelOptions o;
  o.table_path = kTable;
  o.fallback = Fallback::Error;
  auto m = make_table_local_model(p, o);
  // The basal chemistry is u = v = 0 exactly, so lambda_a = lambda_b everywhere whatever the configuration:
  // the tabulated surrogate at N = 1 must be the fit of a direct sweep at uniform lambda_b (to the FE Newton
  // tolerance: the table's sweep started from the state at p_mean, this one from the reference state).
  offline::CrossSectionModel model(p);
  const offline::SweepResult sw =
      offline::pressure_sweep(model, offline::uniform_active_state(p, model.mesh(), p.tone.lambda_basal), p.sweep);
  for (double pm : {94.0, 123.0, 281.0}) {
    const LocalResponse r = m->steady({1.0, pm * units::mmHg, Pathology::Healthy});
    CHECK(r.source == LocalSource::Table);
    CHECK(r.media.lambda_a == Approx(p.tone.lambda_basal).epsilon(1e-12));
    CHECK(r.media.no_ratio == Approx(1.0).epsilon(1e-12));
    CHECK(r.media.ros_ratio == Approx(1.0).epsilon(1e-12));
    for (std::size_t k = 0; k < sw.pressure.size(); ++k) {
      CHECK(r.surrogate.eq27_area(sw.pressure[k]) == Approx(sw.fit.surrogate.area(sw.pressure[k])).epsilon(1e-6));
      CHECK(r.surrogate.area(sw.pressure[k]) == Approx(sw.area[k]).epsilon(1e-6));  // the PCHIP law: the FE points
    }
    CHECK(r.unloaded_radius == Approx(std::sqrt(sw.area.front() / units::pi)).epsilon(1e-8));
  }
}
