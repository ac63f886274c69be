// Three-stage, third-order, L-stable, stiffly accurate SDIRK (Alexander 1977) with a fixed step of
// period/steps_per_beat, rounded so that every half beat (the switching times of Eq. 31) is a step
// boundary. Simplified Newton: one Jacobian and one LU of (I - h gamma J) per step, shared by the stages.
// L-stability damps the network's very fast modes (e.g. the downstream node, tau ~ 1e-5 s) in one step.
#include <algorithm>
#include <cmath>
#include <vector>

#include "common/errors.h"
#include "common/newton.h"
#include "runtime/global/time_stepper.h"

namespace vasotone {

namespace {
constexpr double kGamma = 0.43586652150845899941;  // root of x^3 - 3x^2 + 3x/2 - 1/6 in (1/6, 1/2)
constexpr double kB1 = -(6 * kGamma * kGamma - 16 * kGamma + 1) / 4;
constexpr double kB2 = (6 * kGamma * kGamma - 20 * kGamma + 5) / 4;
constexpr double kA[3][3] = {{kGamma, 0, 0}, {(1 - kGamma) / 2, kGamma, 0}, {kB1, kB2, kGamma}};
constexpr double kC[3] = {kGamma, (1 + kGamma) / 2, 1.0};

namespace nl = nonlinear;

// One stage's equations F(Y) = Y - base - h gamma f(t_i, Y) = 0 (base: y_n plus the explicit part of the stage).
struct StageEquations {
  StageEquations(const Network& n, const Eigen::VectorXd& b) : net(n), base(b) {}
  const Network& net;
  const Eigen::VectorXd& base;
  double q = 0, h_gamma = 0;
  Eigen::VectorXd f;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;  // of I - h gamma J, factorised by the stepper once per step
  bool residual(const Eigen::VectorXd& Y, Eigen::VectorXd& F) {
    net.rhs(q, Y, f);
    F = Y - base;
    F.noalias() -= h_gamma * f;
    return true;
  }
  bool update_jacobian(const Eigen::VectorXd&) { return false; }  // never called (CallerFactored)
  void solve(const Eigen::VectorXd& F, Eigen::VectorXd& dY) { dY = lu.solve(-F); }
  double norm(const Eigen::VectorXd& v) const { return v.lpNorm<Eigen::Infinity>(); }
};

class Sdirk3 : public TimeStepper {
 public:
  Sdirk3(const Network& net, const Inflow& inflow, int steps_per_beat)
      : net_(net), inflow_(inflow), steps_per_half_(std::max(1, (steps_per_beat + 1) / 2)) {}

  void start(double t0, const Eigen::VectorXd& y0) override {
    t_ = t0;
    y_ = y0;
    steps_ = 0;
    const int m = net_.num_states();
    for (auto& k : K_) k.resize(m);
    Y_.resize(m);
    f_.resize(m);
    base_.resize(m);
  }

  void advance(double t_end, Eigen::VectorXd& y) override {
    march(t_end, [] {});
    y = y_;
  }

  // Dense output: the cubic Hermite interpolant of each step's end states and slopes (local error O(h^4),
  // the order of the method's local error); sampling leaves the steps as advance() takes them. The first step
  // uses the quadratic through its start state and its end state and slope instead: the start state (e.g. an
  // Anderson mix of beats) need not have its fast nodes relaxed, and f there would be off by their deviation
  // times their rate (~1e5 /s), which a Hermite interpolant would carry into the samples (measured: a 2-cycle
  // in the slow steps of a heart-rate study at 50 steps and 100 samples a beat).
  void advance_sampled(double t_end, const std::vector<double>& at, std::vector<Eigen::VectorXd>& samples,
                       Eigen::VectorXd& y) override {
    samples.resize(at.size());
    y_start_ = y_;
    f_start_.resize(0);  // no start slope: the first step is quadratic
    std::size_t next = 0;
    const double eps = 1e-12 * inflow_.period();
    for (; next < at.size() && at[next] <= t_ + eps; ++next) samples[next] = y_;
    march(t_end, [&] {
      // after a step from (t_ - h_, y_start_, f_start_) to (t_, y_, K_[2] = f(t_, y_)): stiffly accurate
      for (; next < at.size() && at[next] <= t_ + eps; ++next)
        samples[next] = interpolate(std::clamp((at[next] - (t_ - h_)) / h_, 0.0, 1.0));
      y_start_ = y_;
      f_start_ = K_[2];
    });
    for (; next < at.size(); ++next) samples[next] = y_;  // at t_end up to round-off
    y = y_;
  }
  long steps() const override { return steps_; }

 private:
  // The state at t_ - h_ + s h_ within the last step (see advance_sampled).
  Eigen::VectorXd interpolate(double s) const {
    if (f_start_.size() == 0) {  // y_ + h f1 (s - 1) + (y_start_ - y_ + h f1) (s - 1)^2
      const double u = s - 1;
      return y_ + (h_ * u) * K_[2] + (u * u) * (y_start_ - y_ + h_ * K_[2]);
    }
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * y_start_ + (-2 * s3 + 3 * s2) * y_ + (h_ * (s3 - 2 * s2 + s)) * f_start_ +
           (h_ * (s3 - s2)) * K_[2];
  }

  // Steps to t_end within each half beat so that no step straddles a switching time; after_step() runs after
  // every step.
  template <class AfterStep>
  void march(double t_end, AfterStep after_step) {
    const double half = 0.5 * inflow_.period();
    while (t_ < t_end - 1e-12 * half) {
      const double kink = (std::floor(t_ / half + 1e-9) + 1.0) * half;
      const double stop = std::min(t_end, kink);
      const double h_nominal = half / steps_per_half_;
      const long n = std::max(1L, std::lround((stop - t_) / h_nominal));
      const double h = (stop - t_) / static_cast<double>(n);
      for (long k = 0; k < n; ++k) {
        step(k + 1 == n ? stop - t_ : h);
        after_step();
      }
    }
  }

  void step(double h) {
    h_ = h;
    net_.jacobian(inflow_.flow(t_ + h), y_, J_);
    M_ = -h * kGamma * J_;
    M_.diagonal().array() += 1.0;
    stage_.lu.compute(M_);
    for (int i = 0; i < 3; ++i) {
      const double ti = t_ + kC[i] * h, q = inflow_.flow(ti);
      base_ = y_;
      for (int j = 0; j < i; ++j) base_.noalias() += (h * kA[i][j]) * K_[j];
      Y_ = base_;  // predictor: the previous stage's slope over this stage's implicit part
      if (i > 0) Y_.noalias() += (h * kGamma) * K_[i - 1];
      stage_.q = q;
      stage_.h_gamma = h * kGamma;
      const nl::Result r = newton_.solve(stage_, Y_);
      if (!r.converged() || !Y_.allFinite())
        throw SolverError("SDIRK3: stage Newton did not converge at t = " + std::to_string(ti) + " s");
      net_.rhs(q, Y_, f_);
      K_[i] = f_;
    }
    y_ = Y_;  // stiffly accurate: the last stage is the new state
    t_ += h;
    ++steps_;
  }

  const Network& net_;
  const Inflow& inflow_;
  int steps_per_half_;
  double t_ = 0, h_ = 0;  // time, last step
  long steps_ = 0;
  Eigen::VectorXd y_, Y_, f_, base_;
  Eigen::VectorXd y_start_, f_start_;  // state and slope (empty: not used) at the last step's start (dense output)
  Eigen::VectorXd K_[3];
  Eigen::MatrixXd J_, M_;
  // Stage equations and their simplified Newton: the LU of I - h gamma J, factorised in step(), is shared by the
  // three stages (CallerFactored); converged at |dY| <= 1e-9 (1 + |Y|), far below the step's local error.
  StageEquations stage_{net_, base_};
  nl::NewtonSolver<nl::FullStep, nl::CallerFactored, nl::RelativeIncrement> newton_{{25}, {}, {}, {1e-9}};
};
}  // namespace

std::unique_ptr<TimeStepper> make_sdirk3(const Network& net, const Inflow& inflow, int steps_per_beat) {
  return std::make_unique<Sdirk3>(net, inflow, steps_per_beat);
}

}  // namespace vasotone
