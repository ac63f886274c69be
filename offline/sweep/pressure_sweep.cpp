#include "offline/sweep/pressure_sweep.h"

#include <chrono>

namespace vasotone::offline {

SweepResult pressure_sweep(CrossSectionModel& model, const std::vector<InelasticState>& state, const SweepParams& sweep,
                           const SweepObserver& observer) {
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  SweepResult out;
  const int it0 = model.stats().newton_iterations, f0 = model.stats().factorizations;
  // Sect. 2.3: p from 0 to p_max in n_p increments, starting from the unloaded state at this field.
  auto t = Clock::now();
  model.solve(0.0, state);
  out.seconds += since(t);
  const CrossSectionModel::Snapshot unloaded = model.snapshot();
  for (int k = 0; k <= sweep.steps; ++k) {
    const double p = sweep.max_pressure * k / sweep.steps;
    if (k > 0) {
      t = Clock::now();
      model.solve(p, state);
      out.seconds += since(t);
    }
    out.pressure.push_back(p);
    out.area.push_back(model.lumen_area());
    if (observer) observer(k, p, model);  // not FE time (e.g. writing files)
  }
  model.restore(unloaded);
  out.newton_iterations = model.stats().newton_iterations - it0;
  out.factorizations = model.stats().factorizations - f0;
  t = Clock::now();
  out.fit = fit_surrogate(out.pressure, out.area);
  out.fit_seconds = since(t);
  return out;
}

SweepResult pressure_sweep(CrossSectionModel& model, const std::vector<InelasticState>& state, const SweepParams& sweep,
                           SweepWarmStarts& warm, const SweepObserver& observer) {
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  SweepResult out;
  const int it0 = model.stats().newton_iterations, f0 = model.stats().factorizations;
  if (static_cast<int>(warm.points.size()) != sweep.steps + 1) {
    warm.points.clear();
    warm.points.resize(static_cast<std::size_t>(sweep.steps) + 1);
  }
  CrossSectionModel::Snapshot unloaded;
  for (int k = 0; k <= sweep.steps; ++k) {
    const double p = sweep.max_pressure * k / sweep.steps;
    CrossSectionModel::WarmStart& w = warm.points[static_cast<std::size_t>(k)];
    const auto t = Clock::now();
    // p = 0 (k = 0) can have more than one equilibrium (a contracted lobed wall folds in different
    // ways, measured on tawss-ramp-up at 1 min: unloaded areas 0.835 and 0.846 cm^2 for one field); the
    // plain sweep's is the one reached from the model's last solution (loaded, at p_mean). A full Newton
    // from the previous evaluation's unloaded state can land on the other, so there only the chord
    // iterations (a small change from that state) are accepted, and otherwise the continuation is used.
    if (w.valid() && model.solve_warm(p, state, w, /*newton_fallback=*/k > 0)) {
      ++warm.warm_points;
    } else {
      ++(w.valid() ? warm.fallbacks : warm.cold_points);
      model.solve(p, state);  // continuation from the previous point (k = 0: from the model's last solution)
      model.store_warm_start(w);
    }
    out.seconds += since(t);
    if (k == 0) unloaded = model.snapshot();
    out.pressure.push_back(p);
    out.area.push_back(model.lumen_area());
    if (observer) observer(k, p, model);  // not FE time (e.g. writing files)
  }
  model.restore(unloaded);
  out.newton_iterations = model.stats().newton_iterations - it0;
  out.factorizations = model.stats().factorizations - f0;
  const auto t = Clock::now();
  out.fit = fit_surrogate(out.pressure, out.area);
  out.fit_seconds = since(t);
  return out;
}

}  // namespace vasotone::offline
