#include "runtime/network/simulation.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include <fmt/format.h>

#include "common/errors.h"
#include "common/interrupt.h"
#include "runtime/network/generalized_alpha.h"

namespace vasotone::network {

namespace {}  // namespace

// The peer's steady start: 31 steps at T/10 in the steady mode, from `initial`.
State steady_start(NetworkModel& m, const SimulationParameters& p, const State& initial, Trajectory& out) {
  State s = initial;
  if (p.steady_initial) {
    const double dt = m.period() / 10.0;
    GeneralizedAlpha ga(m, dt, p.rho_infty, p.absolute_tolerance, p.max_nonlinear_iterations, true);
    for (int i = 0; i < 31; ++i) s = ga.step(s, dt * i);
    out.steps += ga.steps();
    out.newton_iterations += ga.newton_iterations();
  }
  m.initialise(s, p.steady_initial);
  return s;
}

namespace {

// The vessel caps whose mean flow and pressure the cycle-to-cycle test compares (the peer's
// get_vessel_caps_dof_indices): a vessel fed by a boundary block gives its inlet node, else one that feeds a
// boundary block its outlet node.
std::vector<std::pair<int, int>> cap_dofs(const NetworkModel& m) {
  std::vector<std::pair<int, int>> caps;
  const auto& el = m.elements();
  for (const auto& e : el) {
    if (e->category() != Category::Vessel) continue;
    const Node &a = *e->inlets()[0], &b = *e->outlets()[0];
    if (el[a.up]->category() == Category::Boundary) {
      caps.emplace_back(a.flow, a.pressure);
    } else if (el[b.down]->category() == Category::Boundary) {
      caps.emplace_back(b.flow, b.pressure);
    }
  }
  return caps;
}

// The largest relative change of a cap's mean flow or pressure between two cycles of states.
double cycle_change(const std::vector<State>& prev, const std::vector<State>& last,
                    const std::vector<std::pair<int, int>>& caps) {
  double worst = 0.0;
  for (const auto& [q, pr] : caps) {
    for (int k : {q, pr}) {
      double a = 0.0, b = 0.0;
      for (const State& s : prev) a += s.y[k];
      for (const State& s : last) b += s.y[k];
      a /= static_cast<double>(prev.size());
      b /= static_cast<double>(last.size());
      worst = std::max(worst, std::abs((b - a) / a));
    }
  }
  return worst;
}

}  // namespace

double cycles_to_run(const NetworkModel& m, const SimulationParameters& p) {
  if (!(p.use_cycle_to_cycle_error && m.has_windkessel())) return p.cycles;
  const double eps = p.cycle_to_cycle_percent_error / 100.0;
  const double tau = m.largest_windkessel_time_constant(), c = std::ceil(-tau / m.period() * std::log(eps));
  // In a double first: Rd C = 1e9 s made the int wrap to -2^31 (no cycle ran, exit 0; probe 2026-12-25).
  if (!(c * (p.points_per_cycle - 1.0) <= 1e8))
    throw InputError(fmt::format("simulation_parameters: use_cycle_to_cycle_error: the slowest Windkessel (Rd C = {:.3g}) "
                                 "needs {:.3g} cycles of {} steps, more than the limit of 1e8 steps",
                                 tau, c, p.points_per_cycle - 1));
  return std::max(1.0, c);
}

Trajectory simulate(NetworkModel& m, const SimulationParameters& p, const State& initial) {
  Trajectory out;
  const double T = m.period();
  const int pts = p.points_per_cycle;
  const double dt = T / (pts - 1.0);
  const int cycles = static_cast<int>(cycles_to_run(m, p));
  const double eps = p.cycle_to_cycle_percent_error / 100.0;
  const long N = static_cast<long>(pts - 1) * cycles + 1;
  // The states kept for the output (y and y' of every unknown): refused before the run if they would not fit.
  const double kept = (p.output_all_cycles ? static_cast<double>(N) / p.output_interval + 1 : pts) * 2.0 * m.size();
  if (kept > 2e8)
    throw InputError("simulation_parameters: the output would keep " + std::to_string(static_cast<long long>(kept)) +
                     " values (more than 2e8: 1.6 GB); use fewer cycles or points, output_interval, or "
                     "output_all_cycles = false");
  State state = steady_start(m, p, initial, out);
  const std::unique_ptr<Integrator> integ =
      make_integrator(p.method, m, dt, p.rho_infty, p.absolute_tolerance, p.max_nonlinear_iterations);
  Integrator& ga = *integ;
  const long start_last = N - pts;
  auto keep = [&](double t, const State& s) {
    out.times.push_back(t);
    out.states.push_back(s);
  };
  if (p.output_all_cycles || start_last <= 0) keep(0.0, state);
  const bool track = p.use_cycle_to_cycle_error && !m.has_windkessel();
  std::deque<State> last_two;  // the last 2 (pts - 1) + 1 states (no-RCR cycle-to-cycle test)
  if (track) last_two.push_back(state);
  long interval = 0, i = 1;
  double time = 0.0;
  auto advance = [&](bool output) {
    throw_if_interrupted("network step");  // Ctrl-C in the Python module (common/interrupt.h)
    state = ga.advance(state, time);
    time = dt * static_cast<double>(i);
    if (track) {
      last_two.push_back(state);
      if (static_cast<long>(last_two.size()) > 2L * (pts - 1) + 1) last_two.pop_front();
    }
    ++interval;
    if (output && (interval == p.output_interval || (!p.output_all_cycles && i == start_last))) {
      if (p.output_all_cycles || i >= start_last) keep(time, state);
      interval = 0;
    }
    ++i;
  };
  for (; i < N;) advance(true);
  out.cycles = cycles;
  if (track) {
    const auto caps = cap_dofs(m);
    auto change = [&] {
      std::vector<State> a(last_two.begin(), last_two.begin() + pts), b(last_two.end() - pts, last_two.end());
      return cycle_change(a, b, caps);
    };
    for (int extra = 0; change() > eps; ++extra) {
      if (extra >= 1000)
        throw SolverError("network: the cycle-to-cycle error stayed above " +
                          std::to_string(p.cycle_to_cycle_percent_error) + " % after 1000 extra cycles");
      if (!p.output_all_cycles) {  // the output is the last cycle: start it again
        out.times.assign(1, time);
        out.states.assign(1, state);
      }
      for (int j = 1; j < pts; ++j) {  // every state of an extra cycle is output (output_interval not applied)
        advance(false);
        keep(time, state);
      }
      ++out.cycles;
    }
  }
  if (!p.output_all_cycles && !out.times.empty()) {
    const double t0 = out.times[0];
    for (double& t : out.times) t -= t0;
  }
  out.steps += ga.steps();
  out.newton_iterations += ga.newton_iterations();
  return out;
}

}  // namespace vasotone::network
