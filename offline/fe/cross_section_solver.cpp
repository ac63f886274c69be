#include "offline/fe/cross_section_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>

#include "common/errors.h"
#include "common/newton.h"
#include "common/tone_maps.h"
#include "offline/fe/newton_policies.h"

namespace vasotone::offline {

CrossSectionSolver::CrossSectionSolver(std::shared_ptr<const CrossSectionSystem> system) : sys_(std::move(system)) {
  const Discretization& d = sys_->dofs();
  scratch_ = sys_->make_scratch();
  u_ = Eigen::VectorXd::Zero(d.n_dofs);
  pe_ = Eigen::VectorXd::Zero(d.num_elements());
  state_.assign(d.num_elements(), InelasticState{});
}

void CrossSectionSolver::set_system(std::shared_ptr<const CrossSectionSystem> system) {
  sys_ = std::move(system);  // the same Discretization: scratch_ keeps its pattern
  stale_ = true;
  secant_.valid = false;
  reactions_stale_ = true;
}

double CrossSectionSolver::residual_tolerance(double p) const {
  // Scale: the external force at this pressure, but at least that of 1 kPa (p = 0 is a valid target).
  return options_.residual_tolerance * sys_->force_scale() * std::max(1.0, std::abs(p) / 1e3);
}

MixedProblem CrossSectionSolver::problem(double p, double lz, const std::vector<InelasticState>& s, TangentFactor& f) {
  MixedProblem prob{*sys_, p, lz, s, f, scratch_, stats_};
  prob.cholesky = options_.cholesky;
  return prob;
}

// Mixed Newton (u and the element pressures) with the strict-decrease line search on the weighted merit, for
// the target (p, lz, s), starting from (uv, pv), updated in place (to the last accepted iterate). Returns true on
// convergence; `why` and `last_residual` describe a failure. Factorizes into `tf` (default: the solver's own).
// Policies: nonlinear::WeightedMerit (max_line_search halvings), EveryIteration, PlateauResidualTest on both blocks
// with the round-off plateau (PlateauRule: 1e3 tol, increment floor increment_tolerance * length_scale; the floor grows
// with kappa and the number of dofs, on fine meshes it can exceed tol).
bool CrossSectionSolver::newton(Eigen::VectorXd& uv, Eigen::VectorXd& pv, double p, double lz,
                                const std::vector<InelasticState>& s, std::string& why, double& last_residual,
                                TangentFactor* tf) {
  using Solver =
      nonlinear::NewtonSolver<nonlinear::WeightedMerit, nonlinear::EveryIteration, nonlinear::PlateauResidualTest>;
  MixedProblem prob = problem(p, lz, s, tf ? *tf : factor_);
  Solver solver({options_.max_iterations}, nonlinear::WeightedMerit(options_.max_line_search), {},
                {residual_tolerance(p), {1e3, options_.increment_tolerance * sys_->dofs().length_scale}});
  Eigen::VectorXd x = MixedProblem::stacked(uv, pv);
  stats_.last_residual_history.clear();
  const nonlinear::Result res = solver.solve(prob, x);
  prob.unstack(x, uv, pv);
  last_residual = res.residual;
  switch (res.status) {
    case nonlinear::Status::Converged:
      return true;
    case nonlinear::Status::NotAdmissible:
      why = "inverted element at the start point";
      break;
    case nonlinear::Status::Singular:
      why = prob.factor_failed ? "singular tangent (UMFPACK factorization failed)" : "non-finite Newton increment";
      break;
    case nonlinear::Status::LineSearchFailed:
      why = "line search found no decrease";
      break;
    case nonlinear::Status::MaxIterations:
      why = "no convergence in " + std::to_string(options_.max_iterations) + " iterations";
      break;
  }
  return false;
}

void CrossSectionSolver::solve(double p1, const std::vector<InelasticState>& s1) {
  const int ne = sys_->dofs().num_elements();
  if (static_cast<int>(s1.size()) != ne)
    throw InputError("CrossSectionModel::solve: state has " + std::to_string(s1.size()) + " entries for " +
                     std::to_string(ne) + " elements");
  if (!solved_) first_solve(s1);
  homotopy(p1, s1);
  reactions_stale_ = true;
}

// First solve: the reference is stress-free only at lambda_z = 1. Newton from the homogeneous isochoric guess
// u = (lambda_z^{-1/2} - 1) X at p = 0, first with the target state directly, then with the state (1, 1); if
// neither converges, the homotopy starts from the exact equilibrium u = 0 at lambda_z = 1, p = 0, state (1, 1).
void CrossSectionSolver::first_solve(const std::vector<InelasticState>& s1) {
  const Discretization& d = sys_->dofs();
  const double lambda_z = sys_->lambda_z();
  const int ne = d.num_elements();
  Eigen::VectorXd u0(d.n_dofs);
  const double c = 1.0 / std::sqrt(lambda_z) - 1.0;
  for (int n = 0; n < d.mesh.num_nodes(); ++n) u0.segment<2>(2 * n) = c * d.mesh.nodes.col(n);
  pressure_ = 0.0;
  lz_current_ = 1.0;
  u_.setZero(d.n_dofs);
  pe_.setZero(ne);
  state_.assign(ne, InelasticState{});
  const std::vector<InelasticState> unit(ne);
  for (const std::vector<InelasticState>* s_try : {&s1, &unit}) {
    Eigen::VectorXd u_try = u0, p_try = sys_->condensed_pressures(u0, lambda_z);
    std::string why;
    double res;
    if (newton(u_try, p_try, 0.0, lambda_z, *s_try, why, res)) {
      u_ = u_try;
      pe_ = p_try;
      lz_current_ = lambda_z;
      state_ = *s_try;
      break;
    }
  }
  solved_ = true;
}

// Same problem at new parameters (set_system): one Newton from the old solution, no homotopy (every load step
// would be the same problem).
void CrossSectionSolver::resolve_at_new_parameters(double p1, const std::vector<InelasticState>& s1) {
  std::string why;
  double res = 0.0;
  Eigen::VectorXd u_try = u_, p_try = pe_;
  if (!newton(u_try, p_try, p1, sys_->lambda_z(), s1, why, res))
    throw SolverError("CrossSectionModel: Newton from the solution at the previous parameters failed (" + why +
                      ") at lumen pressure " + fmt::format("{:.4g}", p1 / units::mmHg) + " mmHg, residual " +
                      fmt::format("{:.3e}", res) + " N/m");
  u_ = u_try;
  pe_ = p_try;
  stale_ = false;
  ++stats_.load_steps;
}

// Homotopy from the current (pressure, lz_current, state; u, pe) to the target: t in [0, 1], pressure, lambda_z and
// the state linear in t, on nonlinear::continuation (step doubling after success, halving after failure).
void CrossSectionSolver::homotopy(double p1, const std::vector<InelasticState>& s1) {
  const double lambda_z = sys_->lambda_z();
  const double p0 = pressure_, lz0 = lz_current_;
  const std::vector<InelasticState> s0 = state_;
  const Eigen::VectorXd u_start = u_, p_start = pe_;
  std::vector<InelasticState> st(s1.size());
  auto at = [&](double t, double& p, double& lz) {
    p = p0 + t * (p1 - p0);
    lz = lz0 + t * (lambda_z - lz0);
    for (std::size_t e = 0; e < s1.size(); ++e) {
      st[e].lambda_a = s0[e].lambda_a + t * (s1[e].lambda_a - s0[e].lambda_a);
      st[e].lambda_s = s0[e].lambda_s + t * (s1[e].lambda_s - s0[e].lambda_s);
    }
  };
  double dt_prev = 0.0;
  Eigen::VectorXd u_prev = u_, p_prev = pe_, u_trial, p_trial;
  // Pressure continuation at a fixed state (a sweep): the secant through the previous call's start and end
  // predicts the first step of this one.
  const bool same_state =
      std::equal(s0.begin(), s0.end(), s1.begin(), [](const InelasticState& a, const InelasticState& b) {
        return a.lambda_a == b.lambda_a && a.lambda_s == b.lambda_s;
      });
  if (!stale_ && same_state && lz0 == lambda_z && p1 == p0) return;  // already there
  if (stale_ && same_state && lz0 == lambda_z && p1 == p0) return resolve_at_new_parameters(p1, s1);
  if (same_state && secant_.valid && lz0 == lambda_z && p1 != p0) {
    const double ratio = (p0 - secant_.pressure) / (p1 - p0);  // previous increment in this call's t units
    if (ratio > 0.2 && ratio < 5.0) {
      u_prev = secant_.u;
      p_prev = secant_.pe;
      dt_prev = ratio;
    }
  }
  // One load step t -> t_new: Newton from the secant prediction, then from the last solution.
  std::string why;
  double res = 0.0, p_failed = 0.0;
  auto load_step = [&](double t, double t_new) {
    double p, lz;
    at(t_new, p, lz);
    // Secant predictor from the previous accepted step of this homotopy.
    u_trial = u_;
    p_trial = pe_;
    if (dt_prev > 0.0) {
      u_trial += (u_ - u_prev) * ((t_new - t) / dt_prev);
      p_trial += (pe_ - p_prev) * ((t_new - t) / dt_prev);
    }
    bool ok = newton(u_trial, p_trial, p, lz, st, why, res);
    if (!ok && dt_prev > 0.0) {  // retry without the predictor before cutting
      u_trial = u_;
      p_trial = pe_;
      ok = newton(u_trial, p_trial, p, lz, st, why, res);
    }
    if (!ok) {
      ++stats_.step_cuts;
      p_failed = p;
      return false;
    }
    u_prev = u_;
    p_prev = pe_;
    u_ = u_trial;
    pe_ = p_trial;
    dt_prev = t_new - t;
    ++stats_.load_steps;
    return true;
  };
  // Step doubling after success (up to the whole homotopy), halving after failure, max_step_cuts cuts. A stall (a
  // limit point of the path: every cut fails) is passed by a snap-through to the target of the last failed step,
  // and the continuation resumes from there over the rest of [0, 1] (its t rescaled), at most max_snap_throughs times.
  double t_base = 0.0;
  auto rest = [&](double a, double b) { return load_step(t_base + a * (1.0 - t_base), t_base + b * (1.0 - t_base)); };
  nonlinear::ContinuationResult c = nonlinear::continuation(rest, {1.0, 1.0, options_.max_step_cuts});
  std::string why_snap;
  for (int snap = 0; !c.converged && snap < options_.max_snap_throughs; ++snap) {
    const double t_past = t_base + c.t_failed * (1.0 - t_base);
    double p, lz;
    at(t_past, p, lz);
    if (!snap_to(p, lz, st, why_snap)) break;
    dt_prev = 0.0;  // no secant predictor across the jump
    t_base = t_past;
    c = nonlinear::continuation(rest, {1.0, 1.0, options_.max_step_cuts});
  }
  if (!c.converged) {
    u_ = u_start;  // leave the model at its last converged solution
    pe_ = p_start;
    const double t = t_base + c.t * (1.0 - t_base), t_failed = t_base + c.t_failed * (1.0 - t_base);
    throw SolverError(fmt::format(
        "CrossSectionModel: Newton failed ({}) at load step {} (homotopy t = {:.4g} -> {:.4g}, lumen pressure {:.4g} "
        "mmHg, target {:.4g} mmHg), residual {:.3e} N/m (tolerance {:.3e}), after {} step cuts{}",
        why, c.steps + 1, t, t_failed, p_failed / units::mmHg, p1 / units::mmHg, res, residual_tolerance(p_failed),
        c.cuts - 1, why_snap.empty() ? "" : "; then " + why_snap));
  }
  secant_.valid = same_state && lz0 == lambda_z && !stale_;
  stale_ = false;
  secant_.u = u_start;
  secant_.pe = p_start;
  secant_.pressure = p0;
  pressure_ = p1;
  lz_current_ = lambda_z;
  state_ = s1;
}

bool CrossSectionSolver::snap_to(double p, double lz, const std::vector<InelasticState>& s, std::string& why) {
  Eigen::VectorXd uv = u_, pv = pe_;
  double res = 0.0;
  if (!snap_through(uv, pv, p, lz, s, why, res)) return false;
  u_.swap(uv);
  pe_.swap(pv);
  ++stats_.load_steps;
  ++stats_.snap_throughs;
  return true;
}

void CrossSectionSolver::restore(const Eigen::VectorXd& u, double pressure, const std::vector<InelasticState>& state) {
  u_ = u;
  pressure_ = pressure;
  state_ = state;
  lz_current_ = sys_->lambda_z();
  pe_ = sys_->condensed_pressures(u_, sys_->lambda_z());
  secant_.valid = false;
  solved_ = true;
  reactions_stale_ = true;
}

Eigen::Vector3d CrossSectionSolver::reactions() {
  if (!reactions_stale_) return reactions_;
  reactions_stale_ = false;
  ++stats_.residual_evaluations;
  sys_->assemble({u_, nullptr, pressure_, lz_current_, state_}, scratch_, false);
  stats_.assembly_seconds += scratch_.seconds;
  for (int k = 0; k < 3; ++k) reactions_[k] = -scratch_.r[sys_->dofs().fixed[k]];
  return reactions_;
}

}  // namespace vasotone::offline
