// The periodic steady state of a network (runtime/network/simulation.h): Anderson mixing on the beat-start map.
#include <cmath>
#include <deque>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "common/errors.h"
#include "common/interrupt.h"
#include "runtime/network/frequency_start.h"
#include "runtime/network/generalized_alpha.h"
#include "runtime/network/simulation.h"

namespace vasotone::network {

namespace {

Eigen::VectorXd stack(const State& s) {
  Eigen::VectorXd x(s.y.size() * 2);
  x << s.y, s.yd;
  return x;
}

State unstack(const Eigen::VectorXd& x) {
  const Eigen::Index n = x.size() / 2;
  return State{x.head(n), x.tail(n)};
}

// One beat of pts - 1 steps from x at t = 0 (the inputs are T-periodic); the states when `keep` is given.
Eigen::VectorXd beat(Integrator& ga, const Eigen::VectorXd& x, int pts, Trajectory* keep) {
  State s = unstack(x);
  if (keep) {
    keep->times.assign(1, 0.0);
    keep->states.assign(1, s);
  }
  for (int j = 1; j < pts; ++j) {
    throw_if_interrupted("network periodic beat");  // Ctrl-C in the Python module (common/interrupt.h)
    s = ga.advance(s, ga.dt() * (j - 1));
    if (keep) {
      keep->times.push_back(ga.dt() * j);
      keep->states.push_back(s);
    }
  }
  return stack(s);
}

// Anderson mixing (type II, depth m) of the fixed-point iteration x = G(x), in the scaled norm w.
class Anderson {
 public:
  Anderson(int depth, Eigen::VectorXd w) : depth_(depth), w_(std::move(w)) {}
  Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& g) {
    const Eigen::VectorXd f = (g - x).cwiseProduct(w_);
    if (have_) {
      dX_.push_back(x - x_last_);
      dF_.push_back(f - f_last_);
      if (static_cast<int>(dX_.size()) > depth_) {
        dX_.pop_front();
        dF_.pop_front();
      }
    }
    x_last_ = x;
    f_last_ = f;
    have_ = true;
    if (dF_.empty()) return g;
    Eigen::MatrixXd DF(f.size(), dF_.size()), DX(x.size(), dX_.size());
    for (std::size_t k = 0; k < dF_.size(); ++k) {
      DF.col(k) = dF_[k];
      DX.col(k) = dX_[k];
    }
    const Eigen::VectorXd gamma = DF.colPivHouseholderQr().solve(f);
    if (!gamma.allFinite()) return g;
    // x + f - (dX + dF) gamma, with f and dF scaled back by 1/w.
    return g - DX * gamma - (DF * gamma).cwiseQuotient(w_);
  }
  void reset() {
    dX_.clear();
    dF_.clear();
    have_ = false;
  }

 private:
  int depth_;
  Eigen::VectorXd w_, x_last_, f_last_;
  std::deque<Eigen::VectorXd> dX_, dF_;
  bool have_ = false;
};

}  // namespace

Trajectory periodic_state(NetworkModel& m, const SimulationParameters& p, const State& initial, double tolerance,
                          int max_beats) {
  // A part without a pressure reference has a family of periodic states, one per pressure level (and none if its
  // inflows do not balance): whichever the beats reach would be reported as "the" periodic state. Refused before
  // any beat (probe 2026-12-25, D7); a run of the file's cycles (simulate) takes the level from the initial condition.
  if (const std::string why = unreferenced_pressure_level(m); !why.empty())
    throw InputError("network: no periodic state to find: " + why +
                     ", which its periodic states do not determine (they would follow the initial condition); give "
                     "it a boundary condition to a pressure, or run the file's cycles without --periodic");
  Trajectory out;
  const int pts = p.points_per_cycle;
  Eigen::VectorXd x = stack(steady_start(m, p, initial, out));
  const std::unique_ptr<Integrator> integ = make_integrator(p.method, m, m.period() / (pts - 1.0), p.rho_infty,
                                                            p.absolute_tolerance, p.max_nonlinear_iterations);
  Integrator& ga = *integ;
  // The periodic state of the model linearised at the steady start, by harmonics up to the output grid's Nyquist
  // frequency (runtime/network/frequency_start.h): the beats then only remove what the linearisation, the
  // truncation and the integrator's own step error leave (systemic-77: a change of 7.7e-6 after the second beat instead
  // of 0.6).
  if (const auto start = frequency_start(m, unstack(x), std::max(1, (pts - 1) / 2))) x = stack(*start);
  const Eigen::Index n = x.size() / 2;
  Eigen::VectorXd g = beat(ga, x, pts, nullptr);
  // Scale: 1 / (1 + |value|) of the first beat's end, so flows and pressures weigh alike.
  Eigen::VectorXd w = (1.0 + g.array().abs()).inverse().matrix();
  Anderson mix(5, w);
  double change = (g - x).head(n).cwiseProduct(w.head(n)).lpNorm<Eigen::Infinity>(), last = change;
  int beats = 1;
  // A network without a periodic state (a net inflow into a closed compliance: the state drifts by the same amount
  // every beat) sends the extrapolation off to values where the drift is below their round-off, and the change test
  // would pass there: a beat start far beyond the first beat's values is refused instead.
  const double first_size = 1.0 + g.cwiseAbs().maxCoeff(), limit = 1e6 * first_size;
  const auto check_bounded = [&](const Eigen::VectorXd& v) {
    const double size = v.cwiseAbs().maxCoeff();
    if (!(size <= limit))
      throw SolverError(fmt::format("network: no periodic state: after {} beats the beat start reaches |y| = {:.3g}, "
                                    "{:.0e} times the first beat's (the network drifts every beat, e.g. a net inflow "
                                    "into a closed compliance); run it without --periodic",
                                    beats, size, size / first_size));
  };
  while (change > tolerance) {
    if (beats >= max_beats)
      throw SolverError("network: no periodic state after " + std::to_string(beats) + " beats (cycle-to-cycle change " +
                        std::to_string(change) + ")");
    if (change > 10 * last) mix.reset();  // the extrapolation overshot: plain beats again
    last = change;
    x = mix.next(x, g);
    check_bounded(x);
    g = beat(ga, x, pts, nullptr);
    ++beats;
    check_bounded(g);
    change = (g - x).head(n).cwiseProduct(w.head(n)).lpNorm<Eigen::Infinity>();
  }
  beat(ga, g, pts, &out);
  out.cycles = beats + 1;
  out.periodic = true;
  out.cycle_change = change;
  out.steps += ga.steps();
  out.newton_iterations += ga.newton_iterations();
  return out;
}

}  // namespace vasotone::network
