// One slow step of a study: what is iterated, carried and committed (runtime/coupling/slow_step.h).
#include "runtime/coupling/slow_step.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "common/errors.h"
#include "common/tone_maps.h"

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
  st.media = r.media;
  st.surrogate = r.surrogate;
  st.local_source = r.source;
  return st;
}

}  // namespace

SlowStepSolver::SlowStepSolver(const Parameters& p, Network& net, std::vector<CoupledSegment> segments,
                               const PeriodicSolution& basal)
    : p_(p), net_(net), segments_(std::move(segments)), local_mode_(p.scenario.mode == ScenarioMode::Local),
      dt_(p.coupling.slow_time_step) {
  fixed_point_.tolerance = p.coupling.tolerance;
  fixed_point_.max_iterations = p.coupling.max_iterations;
  fixed_point_.method = p.coupling.fixed_point;
  const std::size_t n = segments_.size();
  carried_.chemistry.resize(n);
  carried_.tawss.resize(n);
  carried_.p_mean.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    carried_.tawss[i] = segments_[i].tau_b;
    carried_.p_mean[i] = basal.segments[segments_[i].index].p_mean;
  }
  carried_.y_warm = basal.y_start;
  carried_.slope.assign(n, std::numeric_limits<double>::quiet_NaN());
}

double SlowStepSolver::no_ratio(int i, double tau) const {
  const CoupledSegment& seg = segments_[static_cast<std::size_t>(i)];
  const Parameters& sp = seg.params ? *seg.params : p_;
  return seg.tau_b > 0 ? endothelial_no_ratio(sp, tau, seg.tau_b, sp.endothelium.alpha_dys) : 1.0;
}

SlowStepSolver::Evaluation SlowStepSolver::solve(int k, double t, const Inflow& inflow, SlowStep& record) {
  iter_ = Iteration{};
  iter_.k = k;
  iter_.t = t;
  iter_.inflow = &inflow;
  iter_.p_mean = carried_.p_mean;
  iter_.slope = carried_.slope;
  if (k > 0) plan_step();
  if (local_mode_) return solve_local();
  const std::vector<double> tau_start = k > 0 ? initial_guess(record) : carried_.tawss;
  return solve_fixed_point(tau_start, record);
}

void SlowStepSolver::commit(Evaluation accepted, const std::vector<bool>& out_of_range, SlowStep& record) {
  carried_.y_warm = accepted.global.y_start;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const double N = no_ratio(static_cast<int>(i), accepted.tawss[i]);
    record.segments.push_back(segment_step(net_, segments_[i].index, accepted.global, accepted.local[i], N));
    record.segments.back().out_of_range = out_of_range[i];
    if (local_mode_) record.segments.back().tawss = accepted.tawss[i];  // prescribed, not the network's
  }
  carried_.chemistry = std::move(accepted.end_state);
  carried_.tawss = accepted.tawss;
  carried_.p_mean = iter_.p_mean;
  carried_.slope = iter_.slope;
  record.global = std::move(accepted.global);
}

SlowStepSolver::Evaluation SlowStepSolver::evaluate(const std::vector<double>& tau, bool accepted) {
  const std::size_t n = segments_.size();
  Evaluation e;
  e.tawss = tau;
  e.local.resize(n);
  e.query.resize(n);
  e.end_state.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    LocalModel& model = *segments_[i].model;
    const LocalQuery q = e.query[i] = query(i, tau[i]);
    if (iter_.k == 0) {
      e.local[i] = model.steady(q);
      e.end_state[i] = model.steady_state(q);
    } else {
      e.local[i] = model.advance(carried_.chemistry[i], q, dt_, &e.end_state[i]);
    }
    net_.set_surrogate(segments_[i].index, e.local[i].surrogate);
  }
  e.global = global_solve(accepted);
  return e;
}

PeriodicSolution SlowStepSolver::global_solve(bool accepted) {
  IntegrationParams ip = p_.integration;
  if (!accepted && p_.coupling.iterate_physical_beats > 0) ip.physical_beats = p_.coupling.iterate_physical_beats;
  const bool latest = p_.coupling.periodic_warm_start == PeriodicWarmStart::Evaluation && iter_.y_latest.size() > 0;
  PeriodicSolution sol = solve_periodic(net_, *iter_.inflow, ip, latest ? iter_.y_latest : carried_.y_warm);
  iter_.y_latest = sol.y_start;
  return sol;
}

std::vector<double> SlowStepSolver::transfer(const std::vector<double>& tau, bool accepted) {
  iter_.latest = evaluate(tau, accepted);
  follow_flow(iter_.latest.global);
  return tawss_of(iter_.latest.global);
}

std::vector<double> SlowStepSolver::estimated_transfer(const std::vector<double>& tau) {
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    LocalModel& model = *segments_[i].model;
    const LocalQuery q = query(i, tau[i]);
    std::optional<LocalResponse> r;
    if (iter_.plan[i].estimate) r = model.advance_estimate(carried_.chemistry[i], q, dt_);
    if (!r) r = model.advance(carried_.chemistry[i], q, dt_, nullptr);
    net_.set_surrogate(segments_[i].index, r->surrogate);
  }
  const PeriodicSolution sol = global_solve(false);
  follow_flow(sol);
  return tawss_of(sol);
}

void SlowStepSolver::plan_step() {
  iter_.plan.resize(segments_.size());
  for (std::size_t i = 0; i < segments_.size(); ++i)
    iter_.plan[i] = segments_[i].model->plan_step(carried_.chemistry[i], query(i, carried_.tawss[i]), dt_);
}

std::vector<double> SlowStepSolver::initial_guess(SlowStep& record) {
  const bool offered = std::any_of(iter_.plan.begin(), iter_.plan.end(), [](const StepPlan& s) { return s.estimate; });
  if (!offered) return carried_.tawss;
  const std::vector<double> p_mean_before = iter_.p_mean;
  try {
    const VectorFixedPointResult guess = solve_tawss_fixed_point(
        [this](const std::vector<double>& tau) { return estimated_transfer(tau); },
        [this](int i, double tau) { return no_ratio(i, tau); }, carried_.tawss, fixed_point_);
    record.evaluations += guess.evaluations;
    if (guess.converged) return guess.tau;
  } catch (const SolverError&) {
    // only a guess: the previous step's TAWSS instead
  }
  iter_.p_mean = p_mean_before;
  return carried_.tawss;
}

SlowStepSolver::Evaluation SlowStepSolver::solve_fixed_point(std::vector<double> tau_start, SlowStep& record) {
  for (std::size_t solve = 0; solve <= segments_.size(); ++solve) {
    const VectorFixedPointResult fp = solve_tawss_fixed_point(
        [this](const std::vector<double>& tau) { return transfer(tau); },
        [this](int i, double tau) { return no_ratio(i, tau); }, tau_start, fixed_point_, iter_.slope);
    record.iterations += fp.iterations;
    record.evaluations += fp.evaluations;
    record.converged = fp.converged;
    if (!fp.converged) throw SolverError("slow step t = " + std::to_string(iter_.t / 60.0) + " min: " + fp.message);
    // The state at the fixed point itself (the last evaluation was g(g(tau_j)), or g(tau_j) for the secant), and
    // with it one more secant slope, the nearest to the fixed point.
    const std::vector<double> g_star = transfer(fp.tau, true);
    iter_.slope = fp.slope;
    update_secant_slopes(iter_.slope, fp.last_tau, fp.last_g, fp.tau, g_star);
    if (iter_.k == 0 || !replan()) break;
    tau_start = fp.tau;  // a local model moved the step to another model: solve again on the one that answers now
  }
  return std::move(iter_.latest);
}

SlowStepSolver::Evaluation SlowStepSolver::solve_local() {
  const std::vector<double> tau = prescribed_tawss(iter_.t);
  iter_.latest = evaluate(tau, true);
  // The TAWSS does not depend on the answers: one evaluation more, on the new model, answers a re-plan; its global
  // solve starts where the first one did (the carried periodic start), as if the step had been planned so.
  if (iter_.k > 0 && replan()) {
    iter_.y_latest.resize(0);
    iter_.latest = evaluate(tau, true);
  }
  return std::move(iter_.latest);
}

bool SlowStepSolver::replan() {
  bool changed = false;
  for (std::size_t i = 0; i < segments_.size(); ++i)
    changed = segments_[i].model->replan(carried_.chemistry[i], iter_.latest.query[i], dt_) || changed;
  return changed;
}

LocalQuery SlowStepSolver::query(std::size_t i, double tau) const {
  return {no_ratio(static_cast<int>(i), tau), iter_.p_mean[i], segments_[i].pathology};
}

std::vector<double> SlowStepSolver::tawss_of(const PeriodicSolution& sol) const {
  std::vector<double> out(segments_.size());
  for (std::size_t i = 0; i < segments_.size(); ++i) out[i] = sol.segments[segments_[i].index].tawss;
  return out;
}

void SlowStepSolver::follow_flow(const PeriodicSolution& sol) {
  for (std::size_t i = 0; i < segments_.size(); ++i) iter_.p_mean[i] = sol.segments[segments_[i].index].p_mean;
}

std::vector<double> SlowStepSolver::prescribed_tawss(double t) const {
  const auto& sc = p_.scenario;
  std::vector<double> tau(segments_.size());
  for (std::size_t i = 0; i < segments_.size(); ++i)
    tau[i] = segments_[i].tau_b * schedule_value(sc.tawss_ratio_times, sc.tawss_ratio_values, t, 1.0);
  return tau;
}

}  // namespace vasotone
