#include "runtime/scenario_runner.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "common/errors.h"
#include "common/tone_maps.h"
#include "common/units.h"
#include "runtime/fixed_point.h"
#include "runtime/inflow.h"
#include "runtime/network.h"

namespace vasotone {

double schedule_value(const std::vector<double>& times, const std::vector<double>& values, double t, double fallback) {
  if (times.empty()) return fallback;
  if (t <= times.front()) return values.front();
  if (t >= times.back()) return values.back();
  std::size_t i = 1;
  while (times[i] < t) ++i;
  const double w = (t - times[i - 1]) / (times[i] - times[i - 1]);
  return (1 - w) * values[i - 1] + w * values[i];
}

namespace {

std::unique_ptr<Inflow> inflow_at(const Parameters& p, double rate) {
  if (!p.heart.waveform_csv.empty()) return make_inflow(p);  // a measured waveform fixes its own period
  return std::make_unique<CosinePulse>(rate, p.heart.stroke_volume);
}

SegmentStep segment_step(const Network& net, int s, const PeriodicSolution& sol, const LocalResponse& r, double N) {
  SegmentStep st;
  st.segment = net.segment_names()[s];
  const SegmentSummary& m = sol.segments[s];
  st.p_mean = m.p_mean;
  st.pulse_pressure = m.p_max - m.p_min;
  st.tawss = m.tawss;
  st.r_mean = m.r_mean;
  st.R_mean = m.R_mean;
  st.C_mean = m.C_mean;
  st.r_unloaded = r.unloaded_radius;
  st.no_endothelial_ratio = N;
  st.no_media_mean_ratio = r.no_media_mean;
  st.ros_media_mean_ratio = r.ros_media_mean;
  st.lambda_a_media_mean = r.lambda_a_media_mean;
  st.surrogate = r.surrogate;
  st.local_source = r.source;
  return st;
}

std::string fixed1(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", x);
  return buf;
}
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

}  // namespace

ScenarioResult run_scenario(const Parameters& p, const std::function<std::unique_ptr<LocalModel>()>& make_local,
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
  const bool local_mode = sc.mode == "local";
  const double dt = p.coupling.slow_time_step;
  // validate() bounds the count (<= 1e6) and makes the duration a whole number of steps
  const double steps_real = sc.duration / dt;
  VASOTONE_EXPECT(std::isfinite(steps_real) && steps_real >= 0 && steps_real <= 1e6);
  const int n_steps = static_cast<int>(std::floor(steps_real + 1e-9));

  std::vector<std::unique_ptr<LocalModel>> models;
  std::vector<Pathology> pathology;
  for (int s : active) {
    models.push_back(make_local());
    pathology.push_back(parse_pathology(p.network.segments.at(net.segment_names()[s]).pathology));
  }
  const double alpha = p.endothelium.alpha_dys;

  // tau_b: the basal state, healthy cross-sections at N = 1 (Sect. 2.4.2).
  const double rate0 = schedule_value(sc.heart_rate_times, sc.heart_rate_values, 0.0, p.heart.rate);
  auto inflow = inflow_at(p, rate0);
  const double p_guess = 100.0 * units::mmHg;  // first guess of the cycle-mean pressure; iterated below
  PeriodicSolution basal;
  {
    std::vector<double> pm(na, p_guess);
    // p_mean enters the chemistry's deformation; iterate it to consistency (a few passes suffice).
    for (int pass = 0; pass < 4; ++pass) {
      for (std::size_t i = 0; i < na; ++i)
        net.set_surrogate(active[i], models[i]->steady({1.0, pm[i], Pathology::Healthy}).surrogate);
      basal = solve_periodic(net, *inflow, p.integration, basal.y_start);
      double change = 0;
      for (std::size_t i = 0; i < na; ++i) {
        change = std::max(change, std::fabs(basal.segments[active[i]].p_mean - pm[i]) / pm[i]);
        pm[i] = basal.segments[active[i]].p_mean;
      }
      if (change < 1e-6) break;
    }
  }
  const RangePolicy range_policy{p.surrogate.out_of_range == "error", strict_range};
  std::vector<bool> range_noted(na, false);
  try {
    check_law_ranges(net, active, basal, 0.0, range_policy, res.notes, range_noted);
    for (std::size_t n = 0; progress && n < res.notes.size(); ++n) progress("note: " + res.notes[n]);
  } catch (const SolverError& e) {
    res.failure = std::string("basal state: ") + e.what();
    return res;
  }
  res.tau_b = basal.segments[active.front()].tawss;
  std::vector<double> tau_b(na);
  for (std::size_t i = 0; i < na; ++i) tau_b[i] = basal.segments[active[i]].tawss;
  res.tau_b_segments = tau_b;
  auto no_ratio = [&](int i, double tau) {
    return tau_b[static_cast<std::size_t>(i)] > 0 ? endothelial_no_ratio(p, tau, tau_b[static_cast<std::size_t>(i)], alpha)
                                                  : 1.0;
  };

  // Committed chemistry states and the warm starts carried between steps.
  std::vector<ChemistryState> state(na);
  std::vector<double> tau(na), p_mean(na);
  for (std::size_t i = 0; i < na; ++i) {
    tau[i] = tau_b[i];
    p_mean[i] = basal.segments[active[i]].p_mean;
  }
  Eigen::VectorXd y_warm = basal.y_start;
  FixedPointOptions fpo;
  fpo.tolerance = p.coupling.tolerance;
  fpo.max_iterations = p.coupling.max_iterations;

  for (int k = 0; k <= n_steps; ++k) {
    const double t = k * dt;
    const double rate = schedule_value(sc.heart_rate_times, sc.heart_rate_values, t, p.heart.rate);
    inflow = inflow_at(p, rate);
    SlowStep step;
    step.t = t;
    step.heart_rate = 1.0 / inflow->period();
    std::vector<LocalResponse> resp(na);
    std::vector<ChemistryState> trial(na);
    // Which model answered each evaluation (the table path hands a step to the full model at the iterate
    // whose transient it cannot carry): a fixed point whose last Aitken update mixes models is solved again.
    std::vector<std::vector<LocalSource>> sources(na);
    try {
      // The local responses for a TAWSS vector (steady at k = 0, transient from the committed state after).
      auto local_at = [&](const std::vector<double>& tv) {
        for (std::size_t i = 0; i < na; ++i) {
          const LocalQuery q{no_ratio(static_cast<int>(i), tv[i]), p_mean[i], pathology[i]};
          if (k == 0) {
            resp[i] = models[i]->steady(q);
            trial[i] = models[i]->steady_state(q);
          } else {
            resp[i] = models[i]->advance(state[i], q, dt, &trial[i]);
          }
          sources[i].push_back(resp[i].source);
          net.set_surrogate(active[i], resp[i].surrogate);
        }
      };
      PeriodicSolution sol;
      if (local_mode) {
        for (std::size_t i = 0; i < na; ++i)
          tau[i] = tau_b[i] * schedule_value(sc.tawss_ratio_times, sc.tawss_ratio_values, t, 1.0);
        local_at(tau);
        sol = solve_periodic(net, *inflow, p.integration, y_warm);
      } else {
        // A local model that answers this step expensively (the table path while the tone switches) may offer
        // a cheap estimate (LocalModel::advance_estimate): the fixed point with it gives the initial guess (the
        // previous step's TAWSS otherwise), and the expensive model's iteration starts there.
        bool any_estimate = false;
        for (std::size_t i = 0; k > 0 && i < na; ++i) {
          const LocalQuery q{no_ratio(static_cast<int>(i), tau[i]), p_mean[i], pathology[i]};
          any_estimate = models[i]->advance_estimate(state[i], q, dt).has_value() || any_estimate;
        }
        // The global model's TAWSS with the local models' (or their estimates') lumen laws at N(tv).
        auto tawss_for = [&](const std::vector<double>& tv, bool estimates) {
          if (estimates) {
            for (std::size_t i = 0; i < na; ++i) {
              const LocalQuery q{no_ratio(static_cast<int>(i), tv[i]), p_mean[i], pathology[i]};
              std::optional<LocalResponse> r = models[i]->advance_estimate(state[i], q, dt);
              if (!r) r = models[i]->advance(state[i], q, dt, nullptr);
              net.set_surrogate(active[i], r->surrogate);
            }
          } else {
            local_at(tv);
          }
          sol = solve_periodic(net, *inflow, p.integration, y_warm);
          std::vector<double> out(na);
          for (std::size_t i = 0; i < na; ++i) {
            out[i] = sol.segments[active[i]].tawss;
            p_mean[i] = sol.segments[active[i]].p_mean;  // the chemistry's configuration follows the flow
          }
          return out;
        };
        auto g = [&](const std::vector<double>& tv) { return tawss_for(tv, false); };
        std::vector<double> tau_start = tau;
        if (any_estimate) {
          const std::vector<double> p_mean_before = p_mean;
          auto g_stand_in = [&](const std::vector<double>& tv) { return tawss_for(tv, true); };
          bool guessed = false;
          try {
            const VectorFixedPointResult guess = solve_tawss_fixed_point(g_stand_in, no_ratio, tau, fpo);
            step.evaluations += guess.evaluations;
            if (guess.converged) {
              tau_start = guess.tau;
              guessed = true;
            }
          } catch (const SolverError&) {
            // only a guess: the previous step's TAWSS instead
          }
          if (!guessed) p_mean = p_mean_before;
        }
        // The accepted state must be a fixed point of one model per segment: solved again from the result while
        // the last update (its two evaluations and the closing one) mixes models; decisions to switch stick for
        // the rest of a step, so each segment changes at most once (the solve count bounds the rest).
        for (std::size_t solve = 0; solve <= na; ++solve) {
          for (auto& v : sources) v.clear();
          const VectorFixedPointResult fp = solve_tawss_fixed_point(g, no_ratio, tau_start, fpo);
          step.iterations += fp.iterations;
          step.evaluations += fp.evaluations;
          step.converged = fp.converged;
          if (!fp.converged) throw SolverError("slow step t = " + std::to_string(t / 60.0) + " min: " + fp.message);
          tau = fp.tau;
          g(tau);  // the state at the fixed point itself (the last evaluation was g(g(tau_j)))
          bool mixed = false;
          for (const auto& v : sources) {
            const std::size_t n = v.size(), last = std::min<std::size_t>(n, 3);
            for (std::size_t e = n - last; e < n; ++e) mixed = mixed || v[e] != v.back();
          }
          if (!mixed) break;
          tau_start = tau;
        }
      }
      const std::size_t notes_before = res.notes.size();
      const std::vector<bool> outside = check_law_ranges(net, active, sol, t, range_policy, res.notes, range_noted);
      for (std::size_t n = notes_before; progress && n < res.notes.size(); ++n) progress("note: " + res.notes[n]);
      y_warm = sol.y_start;
      for (std::size_t i = 0; i < na; ++i) {
        const double N = no_ratio(static_cast<int>(i), tau[i]);
        step.segments.push_back(segment_step(net, active[i], sol, resp[i], N));
        step.segments.back().out_of_range = outside[i];
        if (local_mode) step.segments.back().tawss = tau[i];
        state[i] = trial[i];
      }
      step.global = std::move(sol);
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
    }
    if (progress) {
      char buf[256];
      const SegmentStep& s0 = step.segments.front();
      bool any_full = false, any_outside = false;  // the model that answered: "full" if any active segment's did
      for (const auto& seg : step.segments) {
        any_full = any_full || seg.local_source == LocalSource::Full;
        any_outside = any_outside || seg.out_of_range;
      }
      std::snprintf(buf, sizeof buf, "step %d/%d  t = %6.1f min  %5.1f bpm  TAWSS %.4f Pa  N_e %.4f  lambda_a %.4f  (%d iterations, %s%s)",
                    k, n_steps, t / 60.0, step.heart_rate * 60.0, s0.tawss, s0.no_endothelial_ratio,
                    s0.lambda_a_media_mean, step.iterations, any_full ? "full" : "table",
                    any_outside ? ", LAW EXTRAPOLATED: pressure outside the sweep" : "");
      progress(buf);
    }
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
