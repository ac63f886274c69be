// Backward Euler: y_{n+1} - y_n = dt f(t_{n+1}, y_{n+1}), i.e. the paper's discretisation of
// B1(y) dy/dt + B2(y) y = b (Eq. 30) with B1 diagonal. Newton with the analytic Jacobian per step.
#include <cmath>

#include "common/errors.h"
#include "runtime/time_stepper.h"

namespace vasotone {

namespace {
class BackwardEuler : public TimeStepper {
 public:
  BackwardEuler(const Network& net, const Inflow& inflow, int steps_per_beat)
      : net_(net), inflow_(inflow), dt_nominal_(inflow.period() / steps_per_beat) {}

  void start(double t0, const Eigen::VectorXd& y0) override {
    t_ = t0;
    y_ = y0;
    steps_ = 0;
  }

  void advance(double t_end, Eigen::VectorXd& y) override {
    const long n = std::max(1L, std::lround((t_end - t_) / dt_nominal_));
    const double dt = (t_end - t_) / static_cast<double>(n);
    const int m = net_.num_states();
    f_.resize(m);
    r_.resize(m);
    yn_.resize(m);
    dy_.resize(m);
    for (long k = 0; k < n; ++k) {
      const double t1 = (k + 1 == n) ? t_end : t_ + dt;
      const double q = inflow_.flow(t1);
      Eigen::VectorXd& yn = yn_;
      yn = y_;  // previous step as the predictor
      bool converged = false;
      for (int it = 0; it < 30; ++it) {
        net_.rhs(q, yn, f_);
        r_ = yn - y_ - dt * f_;
        // Simplified Newton: the iteration matrix I - dt J is refreshed on the first iteration of each
        // step (and when convergence is slow), then reused.
        if (it == 0 || it % 4 == 3) {
          net_.jacobian(q, yn, J_);
          K_ = -dt * J_;
          K_.diagonal().array() += 1.0;
          lu_.compute(K_);
        }
        dy_ = lu_.solve(-r_);
        const Eigen::VectorXd& dy = dy_;
        yn += dy;
        if (dy.lpNorm<Eigen::Infinity>() <= 1e-12 * (1.0 + yn.lpNorm<Eigen::Infinity>())) {
          converged = true;
          break;
        }
      }
      if (!converged || !yn.allFinite())
        throw SolverError("backward Euler: Newton did not converge at t = " + std::to_string(t1) + " s");
      y_ = yn;
      t_ = t1;
      ++steps_;
    }
    y = y_;
  }
  long steps() const override { return steps_; }

 private:
  const Network& net_;
  const Inflow& inflow_;
  double dt_nominal_;
  double t_ = 0;
  Eigen::VectorXd y_;
  long steps_ = 0;
  // Scratch, kept between calls so the inner loop does not allocate.
  Eigen::VectorXd f_, r_, yn_, dy_;
  Eigen::MatrixXd J_, K_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};
}  // namespace

std::unique_ptr<TimeStepper> make_backward_euler(const Network& net, const Inflow& inflow, int steps_per_beat) {
  return std::make_unique<BackwardEuler>(net, inflow, steps_per_beat);
}

void TimeStepper::advance_sampled(double t_end, const std::vector<double>& at, std::vector<Eigen::VectorXd>& samples,
                                  Eigen::VectorXd& y) {
  samples.resize(at.size());
  for (std::size_t k = 0; k < at.size(); ++k) advance(at[k], samples[k]);
  if (!at.empty() && at.back() >= t_end)
    y = samples.back();
  else
    advance(t_end, y);
}

std::unique_ptr<TimeStepper> make_time_stepper(const Network& net, const Inflow& inflow, const IntegrationParams& ip) {
  if (ip.method == "backward-euler") return make_backward_euler(net, inflow, ip.steps_per_beat);
  if (ip.method == "sdirk3") return make_sdirk3(net, inflow, ip.sdirk_steps_per_beat);
  return make_cvode(net, inflow, ip.relative_tolerance, ip.absolute_tolerance);
}

}  // namespace vasotone
