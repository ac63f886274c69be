#pragma once
// Generalized-alpha on the network DAE (Jansen, Whiting & Hulbert 2000; svZeroDSolver Integrator,
// docs/network.md "Integration"), with rho = rho_infinity:
//   alpha_m = (3 - rho) / (2 (1 + rho)),  alpha_f = 1 / (1 + rho),  gamma = 1/2 + alpha_m - alpha_f.
// Predictor y = y_n, y' = (1 - 1/gamma) y'_n; the residual is taken at y_n + alpha_f (y_{n+1} - y_n),
// y'_n + alpha_m (y'_{n+1} - y'_n) and t_n + alpha_f dt; Newton on y'_{n+1} with
//   J = alpha_m (E + D_yd) + alpha_f gamma dt (F + D_y),   y_{n+1} = y_pred + gamma dt (y'_{n+1} - y'_pred),
// stopped when max |r| <= atol (the peer's test, common/newton.h ResidualTest), at most max_iterations solves.
#include "runtime/network/integrator.h"
#include "runtime/network/model.h"

#include "common/sparse_direct.h"
#include "runtime/network/klu_solver.h"

namespace vasotone::network {

class GeneralizedAlpha : public Integrator {
 public:
  // Puts the model in the given mode (steady start or unsteady run); dt > 0, rho in [0, 1].
  GeneralizedAlpha(NetworkModel& model, double dt, double rho, double atol, int max_iterations, bool steady);
  // One step from `old` at time t to t + dt. SolverError naming t and the residual if Newton fails.
  State step(const State& old, double t);
  State advance(const State& old, double t) override { return step(old, t); }
  double dt() const override { return dt_; }
  long steps() const override { return steps_; }
  long newton_iterations() const override { return iterations_; }

 private:
  struct StepProblem;
  NetworkModel& model_;
  double dt_, alpha_m_, alpha_f_, gamma_, atol_;
  int max_iterations_;
  // KLU with refactorisation (runtime/network/klu_solver.h): the circuit matrices of 0D networks factorise
  // several times faster than with Eigen's SparseLU (docs/network.md, "Integration"); the pattern analysed once.
  nonlinear::SparseDirect<KluSolver> lu_;
  DaeSystem::Matrix J_;
  long steps_ = 0, iterations_ = 0;
};

}  // namespace vasotone::network
