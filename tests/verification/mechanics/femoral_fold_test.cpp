// The calcified femoral wall's pressure path has limit points at low pressure (docs/results.md section 8): a folded
// lobe of the unloaded wall opens. The full local model's warm-started sweeps must get past them. Measured case
// (2026-12-25): the femoral table's training (`tables train`, pipelines/grids/fast.toml), its mechanics job on the
// calcified variant at p_mean 100 mmHg along default training schedule 13 (N 1 -> 0.4 -> 1.8 within 90 s); at
// the third slow step the sweep point 12.35 mmHg was not reached: its warm start (the previous step's equilibrium
// there) did not converge by Newton, the continuation from 5.84 mmHg stalled at a limit point at 9.93 mmHg and no
// snap-through found the far branch. Now that point is solved from the previous step's equilibrium along the field
// (CrossSectionModel::solve_from_warm, offline/sweep/pressure_sweep.cpp). About 40 s of CPU (default femoral mesh).
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "common/config.h"
#include "common/units.h"
#include "offline/local/full_local_model.h"
#include "offline/tables/reduced_training.h"
#include "runtime/local/local_model.h"

using namespace vasotone;

TEST_CASE("full local model: the calcified femoral wall's sweeps pass the fold of training schedule 13",
          "[femoral][fold]") {
  Parameters q = load_parameters(std::string(VASOTONE_SOURCE_DIR) + "/pipelines/arteries/femoral.toml", {});
  q.coupling.full_model_threads = 1;  // as the training's mechanics jobs
  q.surrogate.law = SurrogateLaw::Pchip;
  const double pm = 100 * units::mmHg, dt = 30.0;
  const offline::TrainingSchedule s = offline::default_training_schedules().at(13);
  auto full = offline::make_full_local_model(q);
  ChemistryState st = full->steady_state({s.at(0), pm, Pathology::Calcified});
  for (double t = dt; t <= 90.0 + 1e-9; t += dt) {
    ChemistryState e;
    INFO("slow step to t = " << t << " s, N = " << s.at(t));
    LocalResponse r;
    REQUIRE_NOTHROW(r = full->advance(st, {s.at(t), pm, Pathology::Calcified}, dt, &e));
    // The answer is a lumen law through equilibria: the area grows with pressure over the whole sweep, the folded
    // range included (an equilibrium on a wrong branch, e.g. a lobe snapped shut at a higher pressure, breaks this).
    double last = 0.0;
    for (int k = 0; k <= q.sweep.steps; ++k) {
      const double a = r.surrogate.area(q.sweep.pressure(k));
      INFO("sweep point " << k << ", " << q.sweep.pressure(k) / units::mmHg << " mmHg");
      CHECK(a > last);
      last = a;
    }
    st = e;
  }
}
