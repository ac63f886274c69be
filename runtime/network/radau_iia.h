#pragma once
// 3-stage Radau IIA on the network DAE  r(y, y', t) = E y' + F y + c(t) + c_y(y, y') = 0  (Hairer & Wanner,
// Solving ODEs II, IV.5 and VI.1: order 5 at the step ends for index-1 DAEs, stage order 3, L-stable and stiffly
// accurate, so y_{n+1} is the last stage and satisfies the algebraic equations at t_{n+1}). The stage derivatives
// Y'_i are the unknowns:  Y_i = y_n + h sum_j a_ij Y'_j,  r(Y_i, Y'_i, t_n + c_i h) = 0,  i = 1..3, solved together
// by Newton on the 3n x 3n system with the exact Jacobian blocks
//   dr_i/dY'_j = delta_ij (E + D_yd)(stage i) + h a_ij (F + D_y)(stage i),
// factorised by KLU (runtime/network/klu_solver.h). Simplified Newton: a factorisation is kept across steps of
// the same h (a cache of them, least recently used out: the output step and the pieces of the intervals split at
// a kink, which recur every beat; up to 64, fewer for large systems: 5e6 / nnz(K), at least 2) and refreshed with the
// exact Jacobian at the current iterate when an iteration reduces the residual by less than a factor 10; a linear
// network with constant matrices therefore costs one solve and two residuals per step. Converged when max |r| <= atol
// over the three stages (the peer's test), at most max_iterations solves.
//
// Stepping: advance() covers one output interval [t, t + dt] and splits it at every sample time of the model's
// time series that falls inside it (the kinks of the piecewise-linear inputs, mapped periodically with the
// series' span), so the forcing is smooth within every step and the order is not lost to the kinks; a series
// sampled more densely than the output step (paper.json: 8000 samples per beat at 1000 steps) is not split at.
#include <memory>
#include <vector>

#include "common/sparse_direct.h"
#include "runtime/network/integrator.h"
#include "runtime/network/klu_solver.h"

namespace vasotone::network {

// Every sample time of the model's time series mapped into [0, span), with its span (sorted): the inputs' kinks.
// With min_spacing > 0, a series whose samples are on average closer than min_spacing is left out (its samples are
// read as a resolved curve: at the output step its kinks are weak, and stepping on all of them would multiply the
// steps; docs/network.md "Integration").
std::vector<std::pair<double, double>> series_kinks(const NetworkModel& model, double min_spacing = 0.0);

class RadauIIA : public Integrator {
 public:
  // Puts the model in the unsteady mode; dt > 0 the output step.
  RadauIIA(NetworkModel& model, double dt, double atol, int max_iterations);
  State advance(const State& old, double t) override;
  // One step of size h from `old` at t.
  State step(const State& old, double t, double h);
  double dt() const override { return dt_; }
  long steps() const override { return steps_; }
  long newton_iterations() const override { return iterations_; }
  long factorizations() const { return factorizations_; }
  // The stacked stage residuals r(Y_i, Y'_i, t + c_i h) at the stacked stage derivatives x, and the Newton matrix
  // there (the tests check it against central differences of the residual).
  Eigen::VectorXd stage_residual(const State& old, double t, double h, const Eigen::VectorXd& x);
  const DaeSystem::Matrix& newton_matrix(const State& old, double t, double h, const Eigen::VectorXd& x);
  // The kinks (sample times mapped into [0, span) with their span), sorted.
  const std::vector<std::pair<double, double>>& kinks() const { return kinks_; }

 private:
  struct Factor {
    nonlinear::SparseDirect<KluSolver> lu;
    double h = -1.0;  // the step the factorisation is for (-1: none)
    long used = 0;
  };
  Factor& factor_for(double h);
  void stage_residuals(const State& old, double t, double h, const Eigen::VectorXd& x, Eigen::VectorXd& r);
  bool factorize(const State& old, double t, double h, const Eigen::VectorXd& x, Factor& f);
  void build_matrix(const State& old, double t, double h, const Eigen::VectorXd& x);
  void assemble_blocks();
  NetworkModel& model_;
  double dt_, atol_;
  int max_iterations_;
  std::vector<std::pair<double, double>> kinks_;
  std::vector<std::unique_ptr<Factor>> cache_;
  long clock_ = 0;
  DaeSystem::Matrix J_[3][3], K_;
  Eigen::VectorXd Yi_, r_i_, rhs_, dx_;
  long steps_ = 0, iterations_ = 0, factorizations_ = 0;
};

}  // namespace vasotone::network
