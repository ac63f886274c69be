#include "offline/sweep/pressure_sweep.h"

#include <chrono>
#include <string>
#include <thread>

#include "common/errors.h"
#include "common/stopwatch.h"
#include "common/worker_threads.h"

namespace vasotone::offline {

namespace {
// The end of a one-model sweep: back to the unloaded state, the solver counts since (it0, f0), the fit.
void finish_sweep(CrossSectionModel& model, const CrossSectionModel::Snapshot& unloaded, int it0, int f0,
                  SweepResult& out) {
  model.restore(unloaded);
  out.newton_iterations = model.stats().newton_iterations - it0;
  out.factorizations = model.stats().factorizations - f0;
  const auto t = std::chrono::steady_clock::now();
  out.fit = fit_surrogate(out.pressure, out.area);
  out.fit_seconds = seconds_since(t);
}
}  // namespace

SweepResult pressure_sweep(CrossSectionModel& model, const std::vector<InelasticState>& state, const SweepParams& sweep,
                           const SweepObserver& observer) {
  using Clock = std::chrono::steady_clock;
  SweepResult out;
  const int it0 = model.stats().newton_iterations, f0 = model.stats().factorizations;
  // Sect. 2.3: p from 0 to p_max in n_p increments, starting from the unloaded state at this field.
  auto t = Clock::now();
  model.solve(0.0, state);
  out.seconds += seconds_since(t);
  const CrossSectionModel::Snapshot unloaded = model.snapshot();
  for (int k = 0; k <= sweep.steps; ++k) {
    const double p = sweep.pressure(k);
    if (k > 0) {
      t = Clock::now();
      model.solve(p, state);
      out.seconds += seconds_since(t);
    }
    out.pressure.push_back(p);
    out.area.push_back(model.lumen_area());
    if (observer) observer(k, p, model);  // not FE time (e.g. writing files)
  }
  finish_sweep(model, unloaded, it0, f0, out);
  return out;
}

namespace {
// One warm-started sweep point k on `model` (see pressure_sweep(..., SweepWarmStarts&) in the header).
void warm_point(CrossSectionModel& model, const std::vector<InelasticState>& state, int k, double p,
                SweepWarmStarts& warm) {
  CrossSectionModel::WarmStart& w = warm.points[static_cast<std::size_t>(k)];
  // p = 0 (k = 0) can have more than one equilibrium (a contracted lobed wall folds in different
  // ways, measured on tawss-ramp-up at 1 min: unloaded areas 0.835 and 0.846 cm^2 for one field); the
  // plain sweep's is the one reached from the model's last solution (loaded, at p_mean). A full Newton
  // from the previous evaluation's unloaded state can land on the other, so there only the chord
  // iterations (a small change from that state) are accepted, and otherwise the continuation is used.
  if (w.valid() && model.solve_warm(p, state, w, /*newton_fallback=*/k > 0)) {
    ++warm.warm_points;
  } else {
    ++(w.valid() ? warm.fallbacks : warm.cold_points);
    try {
      model.solve(p, state);  // continuation from the model's last solution (the previous point it solved)
    } catch (const SolverError& e) {
      // The pressure path at this field can end at a limit point short of p (a folded lobe of a calcified wall that
      // opens: in the femoral preset's table training, from 5.84 mmHg towards 12.35 mmHg it stalled at 9.93 mmHg and
      // no snap-through found the far branch). The previous evaluation's equilibrium at this pressure, carried to
      // this field by the homotopy in the field alone, is the wall's own history (one slow step earlier). Only
      // where the continuation threw: every point it solves is unchanged.
      if (!w.valid()) throw;
      std::string why;
      if (!model.solve_from_warm(p, state, w, why))
        throw SolverError(std::string(e.what()) +
                          "; from the previous evaluation's equilibrium at this pressure: " + why);
      ++warm.field_paths;
    }
    model.store_warm_start(w);
  }
}
}  // namespace

SweepResult pressure_sweep(CrossSectionModel& model, const std::vector<InelasticState>& state, const SweepParams& sweep,
                           SweepWarmStarts& warm, const SweepObserver& observer) {
  using Clock = std::chrono::steady_clock;
  SweepResult out;
  const int it0 = model.stats().newton_iterations, f0 = model.stats().factorizations;
  if (static_cast<int>(warm.points.size()) != sweep.steps + 1) {
    warm.points.clear();
    warm.points.resize(static_cast<std::size_t>(sweep.steps) + 1);
  }
  CrossSectionModel::Snapshot unloaded;
  for (int k = 0; k <= sweep.steps; ++k) {
    const double p = sweep.pressure(k);
    const auto t = Clock::now();
    warm_point(model, state, k, p, warm);
    out.seconds += seconds_since(t);
    if (k == 0) unloaded = model.snapshot();
    out.pressure.push_back(p);
    out.area.push_back(model.lumen_area());
    if (observer) observer(k, p, model);  // not FE time (e.g. writing files)
  }
  finish_sweep(model, unloaded, it0, f0, out);
  return out;
}

SweepResult pressure_sweep(const std::vector<CrossSectionModel*>& models, const std::vector<InelasticState>& state,
                           const SweepParams& sweep, std::vector<SweepWarmStarts>& warm) {
  if (models.empty() || warm.size() != models.size())
    throw InputError("pressure_sweep: one SweepWarmStarts per model is needed");
  if (models.size() == 1) return pressure_sweep(*models[0], state, sweep, warm[0]);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const int M = static_cast<int>(models.size());
  std::vector<int> it0(M), f0(M);
  for (int m = 0; m < M; ++m) {
    it0[m] = models[m]->stats().newton_iterations;
    f0[m] = models[m]->stats().factorizations;
    if (static_cast<int>(warm[m].points.size()) != sweep.steps + 1) {
      warm[m].points.clear();
      warm[m].points.resize(static_cast<std::size_t>(sweep.steps) + 1);
    }
  }
  SweepResult out;
  out.pressure.resize(static_cast<std::size_t>(sweep.steps) + 1);
  out.area.resize(out.pressure.size());
  auto pressure_of = [&](int k) { return sweep.pressure(k); };
  // p = 0 first, on the first model, from its last solution (as the one-model sweep does).
  warm_point(*models[0], state, 0, 0.0, warm[0]);
  const CrossSectionModel::Snapshot unloaded = models[0]->snapshot();
  out.pressure[0] = 0.0;
  out.area[0] = models[0]->lumen_area();
  // Points k >= 1 dealt round-robin, model m in its own thread (m = 0 in this one); a model whose thread cannot be
  // made runs here, and the first failure in model order is rethrown after all have run (run_on_threads).
  auto run = [&](int m) {
    for (int k = 1 + m; k <= sweep.steps; k += M) {
      warm_point(*models[m], state, k, pressure_of(k), warm[m]);
      out.pressure[k] = pressure_of(k);
      out.area[k] = models[m]->lumen_area();
    }
  };
  run_on_threads(M, run, {});
  models[0]->restore(unloaded);
  for (int m = 0; m < M; ++m) {
    out.newton_iterations += models[m]->stats().newton_iterations - it0[m];
    out.factorizations += models[m]->stats().factorizations - f0[m];
  }
  out.seconds = seconds_since(t0);
  const auto t = Clock::now();
  out.fit = fit_surrogate(out.pressure, out.area);
  out.fit_seconds = seconds_since(t);
  return out;
}

}  // namespace vasotone::offline
