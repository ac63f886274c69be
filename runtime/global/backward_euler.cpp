// Backward Euler: y_{n+1} - y_n = dt f(t_{n+1}, y_{n+1}), i.e. the paper's discretisation of
// B1(y) dy/dt + B2(y) y = b (Eq. 30) with B1 diagonal. Simplified Newton (common/newton.h) with the analytic
// Jacobian per step.
#include <cmath>

#include "common/errors.h"
#include "common/newton.h"
#include "runtime/global/time_stepper.h"

namespace vasotone {

namespace {
namespace nl = nonlinear;

// One step's equations r(y) = y - y_n - dt f(t_{n+1}, y) = 0; the iteration matrix is I - dt J.
struct BackwardEulerStep {
  explicit BackwardEulerStep(const Network& n) : net(n) {}
  const Network& net;
  double q = 0, dt = 0;                 // inflow at t_{n+1}, step
  const Eigen::VectorXd* y_n = nullptr;  // the previous step
  Eigen::VectorXd f;
  Eigen::MatrixXd J, K;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  bool residual(const Eigen::VectorXd& y, Eigen::VectorXd& r) {
    net.rhs(q, y, f);
    r = y - *y_n - dt * f;
    return true;
  }
  bool update_jacobian(const Eigen::VectorXd& y) {
    net.jacobian(q, y, J);
    K = -dt * J;
    K.diagonal().array() += 1.0;
    lu.compute(K);
    return true;
  }
  void solve(const Eigen::VectorXd& r, Eigen::VectorXd& dy) { dy = lu.solve(-r); }
  double norm(const Eigen::VectorXd& v) const { return v.lpNorm<Eigen::Infinity>(); }
};

class BackwardEuler : public TimeStepper {
 public:
  BackwardEuler(const Network& net, const Inflow& inflow, int steps_per_beat)
      : inflow_(inflow), dt_nominal_(inflow.period() / steps_per_beat), step_(net) {}

  void start(double t0, const Eigen::VectorXd& y0) override {
    t_ = t0;
    y_ = y0;
    steps_ = 0;
  }

  void advance(double t_end, Eigen::VectorXd& y) override {
    const long n = std::max(1L, std::lround((t_end - t_) / dt_nominal_));
    const double dt = (t_end - t_) / static_cast<double>(n);
    for (long k = 0; k < n; ++k) {
      const double t1 = (k + 1 == n) ? t_end : t_ + dt;
      step_.q = inflow_.flow(t1);
      step_.dt = dt;
      step_.y_n = &y_;
      yn_ = y_;  // previous step as the predictor
      const nl::Result r = newton_.solve(step_, yn_);
      if (!r.converged() || !yn_.allFinite())
        throw SolverError("backward Euler: Newton did not converge at t = " + std::to_string(t1) + " s");
      y_.swap(yn_);
      t_ = t1;
      ++steps_;
    }
    y = y_;
  }
  long steps() const override { return steps_; }

 private:
  const Inflow& inflow_;
  double dt_nominal_;
  double t_ = 0;
  Eigen::VectorXd y_;
  long steps_ = 0;
  // Simplified Newton: the iteration matrix I - dt J is refreshed on the first iteration of each step and at
  // iterations 3, 7, ... (when convergence is slow), then reused; converged at |dy| <= 1e-12 (1 + |y|).
  // The problem and the solver keep their scratch between calls so that the inner loop does not allocate.
  BackwardEulerStep step_;
  Eigen::VectorXd yn_;
  nl::NewtonSolver<nl::FullStep, nl::PeriodicRefresh, nl::RelativeIncrement> newton_{{30}, {}, {4}, {1e-12}};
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
  switch (ip.method) {
    case IntegrationMethod::BackwardEuler: return make_backward_euler(net, inflow, ip.steps_per_beat);
    case IntegrationMethod::Sdirk3: return make_sdirk3(net, inflow, ip.sdirk_steps_per_beat);
    case IntegrationMethod::Cvode: return make_cvode(net, inflow, ip.relative_tolerance, ip.absolute_tolerance);
    case IntegrationMethod::RadauIIA:
      throw InputError("integration.method \"radau-iia\" runs only on a network file (network.file, the element "
                       "engine); the TOML networks take cvode, backward-euler or sdirk3");
  }
  throw InternalError("make_time_stepper: integration.method " + std::to_string(static_cast<int>(ip.method)));
}

}  // namespace vasotone
