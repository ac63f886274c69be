#pragma once
// A run of a network file's own simulation_parameters, as svZeroDSolver's Solver does it (Solver;
// docs/network.md "Runs"): the optional steady start (31 generalized-alpha steps at dt = T/10 with time series at
// their means, RCR C = 0, CORONARY's steady rows), then cycles x (pts - 1) steps at dt = T/(pts - 1), the states
// kept for the output. And the periodic steady state of any network (periodic_state).
#include <string>
#include <vector>

#include "runtime/network/integrator.h"
#include "runtime/network/model.h"

namespace vasotone::network {

// The keys of `simulation_parameters` (defaults as the peer's).
struct SimulationParameters {
  int cycles = 1;                    // number_of_cardiac_cycles
  int points_per_cycle = 2;          // number_of_time_pts_per_cardiac_cycle
  double absolute_tolerance = 1e-8;  // Newton: max |residual| <= it
  int max_nonlinear_iterations = 30;
  bool steady_initial = true;
  double rho_infty = 0.5;
  // The unsteady run's integrator (not a key of the file: `vasotone network --method`, docs/network.md
  // "Integration"); the steady start is always the peer's generalized-alpha.
  Method method = Method::RadauIIA;
  bool output_all_cycles = false, output_mean_only = false, output_variable_based = false, output_derivative = false;
  int output_interval = 1;
  double cardiac_period = -1.0;  // < 0: from the time series (1 without any)
  bool use_cycle_to_cycle_error = false;
  double cycle_to_cycle_percent_error = 1.0;
};

struct Trajectory {
  std::vector<double> times;
  std::vector<State> states;
  int cycles = 0;  // cycles integrated (after the steady start)
  long steps = 0;  // time steps, the steady start's included
  long newton_iterations = 0;
  bool periodic = false;    // the last beat of the periodic steady state
  double cycle_change = 0;  // periodic: the last cycle-to-cycle change, relative
};

// The peer's steady start (31 steps at T/10 in the steady mode, when p.steady_initial), then the elements'
// initialise() at the state reached; steps and iterations are added to `out`.
State steady_start(NetworkModel& model, const SimulationParameters& p, const State& initial, Trajectory& out);

// The peer's run (its output selection: every output_interval-th state of all cycles, or the last cycle with its
// times shifted to start at 0). With use_cycle_to_cycle_error and RCR outlets the cycle count is
// ceil(-max(Rd C)/T ln(eps)); without RCR, cycles are added until every vessel cap's mean flow and pressure change
// by less than eps from cycle to cycle. SolverError if a step fails.
Trajectory simulate(NetworkModel& model, const SimulationParameters& p, const State& initial);

// The cycles simulate() runs: the file's, or with use_cycle_to_cycle_error and RCR outlets the count from the
// slowest Windkessel time constant; InputError when that count exceeds the 1e8-step limit.
double cycles_to_run(const NetworkModel& model, const SimulationParameters& p);

// Periodic steady state: from the steady start, the model's periodic state in the frequency domain
// (runtime/network/frequency_start.h; the steady start's state if that fails), then beats of the file's output step
// with the method of `p` until the relative change of the state at the beat start,
// max|y_k+1 - y_k| / (1 + max|y|), is below `tolerance`; the beat-start map is accelerated by Anderson mixing
// (depth 5), so slow outlets (Rd C of many beats) converge in tens of beats, not hundreds. Returns the last beat
// (pts points, times from 0), with the beats it took in `cycles`.
Trajectory periodic_state(NetworkModel& model, const SimulationParameters& p, const State& initial,
                          double tolerance = 1e-6, int max_beats = 500);

}  // namespace vasotone::network
