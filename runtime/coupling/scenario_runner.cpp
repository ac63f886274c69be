#include "runtime/coupling/scenario_runner.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "common/config.h"
#include "common/errors.h"
#include "common/interrupt.h"
#include "common/table/table_io.h"
#include "common/units.h"
#include "runtime/global/file_network.h"
#include "runtime/global/inflow.h"
#include "runtime/global/network.h"
#include "runtime/coupling/slow_step.h"

namespace vasotone {

namespace {

std::unique_ptr<Inflow> inflow_at(const Parameters& p, const Network& net, double rate) {
  if (net.from_file()) return net.file_network().inflow_at(rate, p.heart);  // the file's, time-scaled
  if (!p.heart.waveform_csv.empty()) return make_inflow(p);  // a measured waveform fixes its own period
  return std::make_unique<CosinePulse>(rate, p.heart.stroke_volume_at(rate));
}

std::string fixed1(double x) { return fmt::format("{:.1f}", x); }
std::string mmHg(double pa) { return fixed1(pa / units::mmHg); }

// The range check of every active segment's law on a committed global solution (RangePolicy). Returns, per
// active segment, whether it left the range; throws SolverError when the policy stops the run; adds one note
// per segment (the first time) otherwise.
std::vector<bool> check_law_ranges(const Network& net, const std::vector<int>& active, const PeriodicSolution& sol,
                                   double t, const RangePolicy& policy, std::vector<std::string>& notes,
                                   std::vector<bool>& noted) {
  std::vector<bool> out(active.size(), false);
  for (std::size_t i = 0; i < active.size(); ++i) {
    const Surrogate& law = net.surrogate(active[i]);
    const SegmentSummary& m = sol.segments[active[i]];
    const double tol = 1e-9 * std::max(1.0, std::fabs(law.p_hi));
    const bool above = m.p_max > law.p_hi + tol, below = m.p_min < law.p_lo - tol;
    if (!above && !below) continue;
    out[i] = true;
    const std::string what = "segment '" + net.segment_names()[active[i]] + "': at t = " + fixed1(t / 60.0) +
                             " min its pressure over the beat reaches " + mmHg(above ? m.p_max : m.p_min) +
                             " mmHg, outside the range " + mmHg(law.p_lo) + " .. " + mmHg(law.p_hi) + " mmHg its " +
                             law.law_name() + " lumen law was built on (the local model's pressure sweep)";
    if (policy.stop || policy.strict)
      throw SolverError(what + ": raise sweep.max_pressure_mmHg (and use a table built with it), or set "
                               "surrogate.out_of_range = \"note\" to go on extrapolating" +
                        std::string(policy.strict ? " (--fallback=error)" : ""));
    if (!noted[i]) {
      notes.push_back(what + "; the law is extrapolated there (surrogate.out_of_range = \"note\"; later steps "
                             "are flagged out_of_range)");
      noted[i] = true;
    }
  }
  return out;
}

// The basal equilibrium (Sect. 2.4.2): healthy cross-sections at N = 1 under the t = 0 inflow; the cycle-mean
// pressures, in which the chemistry diffuses, iterated to consistency (a few passes suffice).
PeriodicSolution basal_equilibrium(const Parameters& p, Network& net, const std::vector<int>& active,
                                   const std::vector<std::unique_ptr<LocalModel>>& models, const Inflow& inflow) {
  const double p_guess = 100.0 * units::mmHg;  // first guess of the cycle-mean pressure
  std::vector<double> pm(active.size(), p_guess);
  PeriodicSolution basal;
  for (int pass = 0; pass < 4; ++pass) {
    for (std::size_t i = 0; i < active.size(); ++i)
      net.set_surrogate(active[i], models[i]->steady({1.0, pm[i], Pathology::Healthy}).surrogate);
    basal = solve_periodic(net, inflow, p.integration, basal.y_start);
    double change = 0;
    for (std::size_t i = 0; i < active.size(); ++i) {
      change = std::max(change, std::fabs(basal.segments[active[i]].p_mean - pm[i]) / pm[i]);
      pm[i] = basal.segments[active[i]].p_mean;
    }
    if (change < 1e-6) break;
  }
  return basal;
}

// The progress line of an accepted step k of n: the model that answered is "full" if any active segment's was.
std::string progress_line(const SlowStep& step, int k, int n) {
  const SegmentStep& s0 = step.segments.front();
  bool any_full = false, any_outside = false;
  for (const auto& seg : step.segments) {
    any_full = any_full || seg.local_source == LocalSource::Full;
    any_outside = any_outside || seg.out_of_range;
  }
  // {:>6.1f}: right-aligned like printf's %6.1f also for inf and nan (fmt aligns those left by default)
  return fmt::format(
      "step {}/{}  t = {:>6.1f} min  {:>5.1f} bpm  TAWSS {:.4f} Pa  N_e {:.4f}  lambda_a {:.4f}  ({} iterations, {}{})",
      k, n, step.t / 60.0, step.heart_rate * 60.0, s0.tawss, s0.no_endothelial_ratio, s0.media.lambda_a,
      step.iterations, any_full ? "full" : "table",
      any_outside ? ", LAW EXTRAPOLATED: pressure outside the sweep" : "");
}

}  // namespace

namespace {

// The one-factory form: every segment gets the run's parameters, so a segment with an artery of its own is refused.
SegmentModelFactory same_for_every_segment(const Parameters& p, const std::function<std::unique_ptr<LocalModel>()>& f,
                                           const std::string& who) {
  for (const auto& [name, seg] : p.network.segments)
    if (seg.active && (!seg.local.empty() || !seg.local_overrides.empty()))
      throw InputError("network.segments." + name + ": " + who +
                       " uses one local model for every segment; an artery of its own (local, "
                       "[network.segments." +
                       name + ".SECTION]) needs `vasotone run`");
  return [f](const std::string&, const Parameters&) { return f(); };
}

// The segments' own parameters (segment_parameters) and a local model of each.
struct SegmentModels {
  std::vector<Parameters> params;
  std::vector<std::unique_ptr<LocalModel>> models;
  SegmentModels(const Parameters& p, const Network& net, const std::vector<int>& active,
                const SegmentModelFactory& make_local) {
    for (int s : active) {
      const std::string& name = net.segment_names()[s];
      params.push_back(segment_parameters(p, name));
      models.push_back(make_local(name, params.back()));
    }
  }
};

}  // namespace

BasalTawss basal_tawss(const Parameters& p, const std::function<std::unique_ptr<LocalModel>()>& make_local) {
  return basal_tawss(p, same_for_every_segment(p, make_local, "tau_b"));
}

BasalTawss basal_tawss(const Parameters& p, const SegmentModelFactory& make_local) {
  Network net(p);
  const std::vector<int> active = net.active_segments();
  if (active.empty()) throw InputError("tau_b: the network has no active segment (network.segments.*.active)");
  const SegmentModels own(p, net, active, make_local);
  const auto& models = own.models;
  const auto& sc = p.scenario;
  const double rate0 = schedule_value(sc.heart_rate_times, sc.heart_rate_values, 0.0, p.heart.rate);
  const PeriodicSolution basal = basal_equilibrium(p, net, active, models, *inflow_at(p, net, rate0));
  BasalTawss b;
  for (int s : active) {
    b.active.push_back(net.segment_names()[s]);
    b.tau_b_segments.push_back(basal.segments[s].tawss);
  }
  b.tau_b = b.tau_b_segments.front();
  b.segment = b.active.front();
  b.local_model = models.front()->describe();
  return b;
}

ScenarioResult run_scenario(const Parameters& p, const std::function<std::unique_ptr<LocalModel>()>& make_local,
                            const std::function<void(const std::string&)>& progress,
                            const std::function<bool(const ScenarioResult&)>& after_step, bool strict_range) {
  return run_scenario(p, same_for_every_segment(p, make_local, "this command"), progress, after_step, strict_range);
}

ScenarioResult run_scenario(const Parameters& p, const SegmentModelFactory& make_local,
                            const std::function<void(const std::string&)>& progress,
                            const std::function<bool(const ScenarioResult&)>& after_step, bool strict_range) {
  ScenarioResult res;
  res.name = p.scenario.name;
  Network net(p);
  const std::vector<int> active = net.active_segments();
  if (active.empty()) throw InputError("scenario: the network has no active segment (network.segments.*.active)");
  for (int s : active) res.active.push_back(net.segment_names()[s]);
  const std::size_t na = active.size();
  const auto& sc = p.scenario;
  const double dt = p.coupling.slow_time_step;
  // validate() bounds the count (<= 1e6) and makes the duration a whole number of steps
  const double steps_real = sc.duration / dt;
  VASOTONE_EXPECT(std::isfinite(steps_real) && steps_real >= 0 && steps_real <= 1e6);
  const int n_steps = static_cast<int>(std::floor(steps_real + 1e-9));

  const SegmentModels own(p, net, active, make_local);
  const auto& models = own.models;
  std::vector<Pathology> pathology;
  for (std::size_t i = 0; i < na; ++i) {
    const SegmentParams& seg = p.network.segments.at(res.active[i]);
    pathology.push_back(seg.pathology);
    res.local_models.push_back({res.active[i], segment_artery(seg), table::parameter_hash(own.params[i]),
                                models[i]->table_file(),
                                models[i]->uses_table() ? LocalSource::Table : LocalSource::Full});
  }

  // tau_b: the basal state, healthy cross-sections at N = 1 (Sect. 2.4.2).
  const double rate0 = schedule_value(sc.heart_rate_times, sc.heart_rate_values, 0.0, p.heart.rate);
  const PeriodicSolution basal = basal_equilibrium(p, net, active, models, *inflow_at(p, net, rate0));
  const RangePolicy range_policy{p.surrogate.out_of_range == OutOfRange::Error, strict_range};
  std::vector<bool> range_noted(na, false);
  try {
    check_law_ranges(net, active, basal, 0.0, range_policy, res.notes, range_noted);
    for (std::size_t n = 0; progress && n < res.notes.size(); ++n) progress("note: " + res.notes[n]);
  } catch (const SolverError& e) {
    res.failure = std::string("basal state: ") + e.what();
    return res;
  }
  res.tau_b = basal.segments[active.front()].tawss;
  std::vector<CoupledSegment> segments(na);
  for (std::size_t i = 0; i < na; ++i) {
    segments[i] = {active[i], models[i].get(), pathology[i], basal.segments[active[i]].tawss, &own.params[i]};
    res.tau_b_segments.push_back(segments[i].tau_b);
  }
  SlowStepSolver slow(p, net, std::move(segments), basal);

  for (int k = 0; k <= n_steps; ++k) {
    const double t = k * dt;
    const auto inflow = inflow_at(p, net, schedule_value(sc.heart_rate_times, sc.heart_rate_values, t, p.heart.rate));
    SlowStep step;
    step.t = t;
    step.heart_rate = 1.0 / inflow->period();
    try {
      SlowStepSolver::Evaluation accepted = slow.solve(k, t, *inflow, step);
      const std::size_t notes_before = res.notes.size();
      const std::vector<bool> outside = check_law_ranges(net, active, accepted.global, t, range_policy, res.notes, range_noted);
      for (std::size_t n = notes_before; progress && n < res.notes.size(); ++n) progress("note: " + res.notes[n]);
      slow.commit(std::move(accepted), outside, step);
    } catch (const SolverError& e) {
      res.failure = e.what();
      step.converged = false;
      res.steps.push_back(std::move(step));
      return res;
    } catch (const InputError& e) {  // e.g. --fallback error at a query of this step: keep what was done
      res.failure = e.what();
      res.failure_is_input = true;
      step.converged = false;
      res.steps.push_back(std::move(step));
      return res;
    } catch (const Interrupted&) {  // an interruption requested in the step (InterruptScope): the steps before kept
      res.failure = "interrupted during slow step " + std::to_string(k) + " of " + std::to_string(n_steps);
      res.interrupted = true;
      return res;
    }
    if (progress) progress(progress_line(step, k, n_steps));
    res.steps.push_back(std::move(step));
    if (after_step && !after_step(res) && k < n_steps) {
      res.failure = "interrupted after slow step " + std::to_string(k) + " of " + std::to_string(n_steps);
      res.interrupted = true;
      return res;
    }
  }
  res.complete = true;
  return res;
}

}  // namespace vasotone
