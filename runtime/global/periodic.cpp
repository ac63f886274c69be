#include "runtime/global/periodic.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "common/errors.h"
#include "common/interrupt.h"
#include "common/units.h"
#include "runtime/global/anderson_mixer.h"
#include "runtime/global/file_network.h"
#include "runtime/global/time_stepper.h"

namespace vasotone {

namespace {

// The sample times of one beat after its start: T k / samples_per_beat, k = 1 .. samples_per_beat.
std::vector<double> beat_sample_times(double T, int samples_per_beat) {
  std::vector<double> at(static_cast<std::size_t>(samples_per_beat));
  for (int k = 1; k <= samples_per_beat; ++k) at[static_cast<std::size_t>(k - 1)] = T * k / samples_per_beat;
  at.back() = T;  // T k / n rounds above T for some periods (72 bpm): the last sample is the beat's end
  return at;
}

// One beat from x, sampled: beat.y[0] = x, beat.y[k] the state at T k / samples_per_beat (the last one is the
// beat's end). beat.f (f(t_k, y_k), so that the flow balance holds at every sample) is filled by
// fill_slopes, only for the beats that are kept.
struct SampledBeat {
  std::vector<Eigen::VectorXd> y, f;
};

void sampled_beat(const Inflow& inflow, TimeStepper& stepper, const std::vector<double>& at, const Eigen::VectorXd& x,
                  SampledBeat& beat, Eigen::VectorXd& phi) {
  std::vector<Eigen::VectorXd> inner;
  stepper.start(0.0, x);
  stepper.advance_sampled(inflow.period(), at, inner, phi);
  beat.y.resize(inner.size() + 1);
  beat.y[0] = x;
  for (std::size_t k = 0; k < inner.size(); ++k) beat.y[k + 1] = std::move(inner[k]);
}

void fill_slopes(const Network& net, const Inflow& inflow, const std::vector<double>& at, SampledBeat& beat) {
  beat.f.resize(beat.y.size());
  net.rhs(inflow.flow(0.0), beat.y[0], beat.f[0]);
  for (std::size_t k = 1; k < beat.y.size(); ++k) net.rhs(inflow.flow(at[k - 1]), beat.y[k], beat.f[k]);
}

// Preliminary beats until periodic: each beat maps its start state x to its end state Phi(x); we stop when
// |Phi(x) - x| is below tolerance. With acceleration, the start of the next beat is chosen by Anderson
// mixing of the previous beats (for a linear network the beat map is affine and this converges in about
// as many beats as there are slow modes); without it, x_{k+1} = Phi(x_k) as in the paper. Every beat is
// sampled (the steppers' dense output: no extra steps), and the beat that passes the test is the first
// physical beat: it is periodic to the tolerance, so integrating it once more from Phi(x) would repeat it.
// Returns the periodic state Phi(x); fills sol.y and sol.f with the last beat's samples, sol.steps,
// sol.periodic_change and sol.beats_to_periodic.
Eigen::VectorXd run_preliminary_beats(const Network& net, const Inflow& inflow, TimeStepper& stepper,
                                      const IntegrationParams& ip, const Eigen::VectorXd& y, PeriodicSolution& sol) {
  const double T = inflow.period();
  const bool anderson = ip.periodic_acceleration == PeriodicAcceleration::Anderson;
  AndersonMixer mixer(std::max(1, std::min(net.num_states(), 6)));
  const std::vector<double> at = beat_sample_times(T, ip.samples_per_beat);
  Eigen::VectorXd x = y, phi;
  SampledBeat beat;
  int beats = 0;
  for (;;) {
    throw_if_interrupted("periodic solve");
    sampled_beat(inflow, stepper, at, x, beat, phi);
    sol.steps += stepper.steps();
    ++beats;
    const Eigen::VectorXd g = phi - x;
    const double scale = std::max(phi.lpNorm<Eigen::Infinity>(), units::mmHg);
    sol.periodic_change = g.lpNorm<Eigen::Infinity>() / scale;
    if (!phi.allFinite()) throw SolverError("periodic steady state: non-finite pressures after beat " + std::to_string(beats));
    if (sol.periodic_change < ip.periodic_tolerance) break;
    if (beats >= ip.max_beats) {
      throw SolverError(
          fmt::format("periodic steady state not reached after {} beats (cycle-to-cycle change {:.3g} > "
                      "integration.periodic_tolerance {:.3g})",
                      beats, sol.periodic_change, ip.periodic_tolerance));
    }
    x = anderson ? mixer.next(x, phi, g) : phi;
  }
  sol.beats_to_periodic = beats;
  fill_slopes(net, inflow, at, beat);
  sol.y = std::move(beat.y);
  sol.f = std::move(beat.f);
  // The beat's start x is an Anderson mix whose fast nodes (rates ~1e5 /s) need not have relaxed, so f(0, x)
  // is off by their deviation times their rate; the periodic orbit's state at t = 0 is its end state (to the
  // tolerance), with the end step's slope.
  sol.y.front() = sol.y.back();
  sol.f.front() = sol.f.back();
  return phi;
}

// The physical beats (time restarts at 0 each beat: the inflow is T-periodic): the first is the last
// preliminary beat, already in sol.y and sol.f; the others follow from its end y. Fills sol.t.
void sample_physical_beats(const Network& net, const Inflow& inflow, TimeStepper& stepper, const IntegrationParams& ip,
                           Eigen::VectorXd y, PeriodicSolution& sol) {
  const double T = inflow.period();
  const std::vector<double> at = beat_sample_times(T, ip.samples_per_beat);
  SampledBeat beat;
  for (int b = 1; b < ip.physical_beats; ++b) {
    Eigen::VectorXd end;
    sampled_beat(inflow, stepper, at, y, beat, end);
    fill_slopes(net, inflow, at, beat);
    sol.steps += stepper.steps();
    for (std::size_t k = 1; k < beat.y.size(); ++k) {
      sol.y.push_back(std::move(beat.y[k]));
      sol.f.push_back(std::move(beat.f[k]));
    }
    y = end;
  }
  const int n = ip.physical_beats * ip.samples_per_beat;
  sol.t.resize(n + 1);
  for (int k = 0; k <= n; ++k) sol.t[k] = T * k / ip.samples_per_beat;
}

// Time averages of segment s over the samples by the trapezoidal rule (periodic integrands: spectrally accurate
// where smooth).
SegmentSummary segment_summary(const Network& net, int s, const PeriodicSolution& sol) {
  SegmentSummary m;
  const int n = static_cast<int>(sol.y.size()) - 1;
  m.p_min = m.r_min = std::numeric_limits<double>::infinity();
  m.p_max = m.r_max = -std::numeric_limits<double>::infinity();
  double wsum = 0;
  for (int k = 0; k <= n; ++k) {
    const SegmentState st = net.segment_state(s, sol.y[k], sol.f[k]);
    const double w = (k == 0 || k == n) ? 0.5 : 1.0;
    wsum += w;
    m.tawss += w * st.tau;
    m.p_mean += w * st.p;
    m.q_mean += w * st.q;
    m.r_mean += w * st.radius;
    m.R_mean += w * st.resistance;
    m.C_mean += w * st.compliance;
    m.p_min = std::min(m.p_min, st.p);
    m.p_max = std::max(m.p_max, st.p);
    m.r_min = std::min(m.r_min, st.radius);
    m.r_max = std::max(m.r_max, st.radius);
  }
  m.tawss /= wsum;
  m.p_mean /= wsum;
  m.q_mean /= wsum;
  m.r_mean /= wsum;
  m.R_mean /= wsum;
  m.C_mean /= wsum;
  return m;
}

}  // namespace

PeriodicSolution solve_periodic(const Network& net, const Inflow& inflow, const IntegrationParams& ip,
                                const Eigen::VectorXd& y0) {
  PeriodicSolution sol;
  if (net.from_file()) {  // the element engine (runtime/global/file_network.h)
    sol = net.file_network().solve_periodic(net, inflow, ip, y0);
  } else {
    const double T = inflow.period();
    sol.period = T;
    const Eigen::VectorXd y = y0.size() == net.num_states() ? y0 : net.steady_state(inflow.mean_flow());
    auto stepper = make_time_stepper(net, inflow, ip);
    sol.y_start = run_preliminary_beats(net, inflow, *stepper, ip, y, sol);
    sample_physical_beats(net, inflow, *stepper, ip, sol.y_start, sol);
  }
  const int ns = static_cast<int>(net.segment_names().size());
  sol.segments.resize(ns);
  for (int s = 0; s < ns; ++s) sol.segments[s] = segment_summary(net, s, sol);
  return sol;
}

}  // namespace vasotone
