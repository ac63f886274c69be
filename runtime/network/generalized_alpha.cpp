#include "runtime/network/generalized_alpha.h"

#include <fmt/format.h>

#include "common/errors.h"
#include "common/newton.h"

namespace vasotone::network {

// The Newton problem of one step: x = y'_{n+1}.
struct GeneralizedAlpha::StepProblem {
  GeneralizedAlpha& ga;
  const State& old;
  Eigen::VectorXd yd_pred, y_af, yd_am, r;
  bool residual(const Eigen::VectorXd& x, Eigen::VectorXd& F) {
    const double gdt = ga.gamma_ * ga.dt_;
    // y_{n+1} = y_n + gamma dt (x - y'_pred);  y_af = y_n + alpha_f (y_{n+1} - y_n)
    y_af = old.y + (ga.alpha_f_ * gdt) * (x - yd_pred);
    yd_am = old.yd + ga.alpha_m_ * (x - old.yd);
    ga.model_.update_solution(y_af, yd_am);
    ga.model_.system().residual(y_af, yd_am, F);
    return true;
  }
  bool update_jacobian(const Eigen::VectorXd&) {
    ga.model_.system().jacobian(ga.alpha_m_, ga.alpha_f_ * ga.gamma_ * ga.dt_, ga.J_);
    return ga.lu_.factorize(ga.J_);
  }
  void solve(const Eigen::VectorXd& F, Eigen::VectorXd& dx) {
    r = -F;
    if (!ga.lu_.solve(r, dx)) dx.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  double norm(const Eigen::VectorXd& v) const { return v.lpNorm<Eigen::Infinity>(); }
};

GeneralizedAlpha::GeneralizedAlpha(NetworkModel& model, double dt, double rho, double atol, int max_iterations,
                                   bool steady)
    : model_(model), dt_(dt), alpha_m_(0.5 * (3.0 - rho) / (1.0 + rho)), alpha_f_(1.0 / (1.0 + rho)),
      gamma_(0.5 + alpha_m_ - alpha_f_), atol_(atol), max_iterations_(max_iterations) {
  model_.set_mode(steady);
}

State GeneralizedAlpha::step(const State& old, double t) {
  StepProblem p{*this, old, (1.0 - 1.0 / gamma_) * old.yd, {}, {}, {}};
  model_.update_time(t + alpha_f_ * dt_);
  nonlinear::NewtonSolver<nonlinear::FullStep, nonlinear::EveryIteration, nonlinear::ResidualTest> newton(
      nonlinear::Control{max_iterations_}, {}, {}, nonlinear::ResidualTest{atol_});
  Eigen::VectorXd x = p.yd_pred;
  const nonlinear::Result res = newton.solve(p, x);
  ++steps_;
  iterations_ += res.iterations;
  if (!res.converged()) {
    throw SolverError(fmt::format("network: generalized-alpha step from t = {:.9g} did not converge: ", t) +
                      res.message() +
                      (res.status == nonlinear::Status::Singular
                           ? " (singular system: check the connections, boundary conditions and parameters)"
                           : ""));
  }
  State s;
  s.yd = x;
  s.y = old.y + (gamma_ * dt_) * (x - p.yd_pred);
  return s;
}

}  // namespace vasotone::network
