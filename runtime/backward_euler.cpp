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
    Eigen::VectorXd f(m), r(m), yn(m);
    Eigen::MatrixXd J(m, m), K(m, m);
    for (long k = 0; k < n; ++k) {
      const double t1 = (k + 1 == n) ? t_end : t_ + dt;
      const double q = inflow_.flow(t1);
      yn = y_;  // previous step as the predictor
      bool converged = false;
      for (int it = 0; it < 30; ++it) {
        net_.rhs(q, yn, f);
        r = yn - y_ - dt * f;
        net_.jacobian(q, yn, J);
        K = Eigen::MatrixXd::Identity(m, m) - dt * J;
        const Eigen::VectorXd dy = K.partialPivLu().solve(-r);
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
};
}  // namespace

std::unique_ptr<TimeStepper> make_backward_euler(const Network& net, const Inflow& inflow, int steps_per_beat) {
  return std::make_unique<BackwardEuler>(net, inflow, steps_per_beat);
}

std::unique_ptr<TimeStepper> make_time_stepper(const Network& net, const Inflow& inflow, const IntegrationParams& ip) {
  if (ip.method == "backward-euler") return make_backward_euler(net, inflow, ip.steps_per_beat);
  return make_cvode(net, inflow, ip.relative_tolerance, ip.absolute_tolerance);
}

}  // namespace vasotone
