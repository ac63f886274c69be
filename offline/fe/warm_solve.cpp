// The warm starts of CrossSectionSolver (solve_warm / store_warm_start): chord iterations on a stored
// factorization, then full Newton from the guess. Nothing here is called by solve().
#include <chrono>
#include <string>

#include "common/errors.h"
#include "common/newton.h"
#include "common/stopwatch.h"
#include "offline/fe/cross_section_solver.h"
#include "offline/fe/newton_policies.h"

namespace vasotone::offline {

namespace {
constexpr int chord_max_iterations = 8;
constexpr double chord_max_rate = 0.5;  // merit ratio per chord iteration above which it stalls
// Refactorize at the solution of a chord solve that took more than 4 iterations or a merit ratio above 0.2.
constexpr nonlinear::ChordRefreshRule chord_refresh{4, 0.2};
}  // namespace

// Tangent at (uv, pv, p, s) factorized into w. False (w.factored = false) if it cannot be.
bool CrossSectionSolver::factor_into(WarmPoint& w, const Eigen::VectorXd& uv, const Eigen::VectorXd& pv, double p,
                                     const std::vector<InelasticState>& s) {
  w.factored = false;
  ++stats_.residual_evaluations;
  const bool assembled = sys_->assemble({uv, pv.data(), p, sys_->lambda_z(), s}, scratch_, true);
  stats_.assembly_seconds += scratch_.seconds;
  if (!assembled) return false;
  const auto t0 = std::chrono::steady_clock::now();
  bool lu_fallback = false;
  w.factored = w.factor.factorize(scratch_.K, options_.cholesky, lu_fallback);
  if (lu_fallback) ++stats_.lu_fallbacks;
  ++stats_.factorizations;
  ++warm_.refactorizations;
  stats_.factor_seconds += seconds_since(t0);
  return w.factored;
}

// Chord iterations for (p, lambda_z, s) from (uv, pv) with w's factorization: the Newton step of newton() with
// the stored matrix in place of the current tangent, full steps, stopping when a step lowers the merit by less
// than chord_max_rate (nonlinear::MeritRatioStep, CallerFactored, the two-block ResidualTest without plateau).
// (uv, pv) end at the last accepted iterate. True when the residual test of newton() is met; `iterations` counts
// the trial steps, `rate` is the largest merit ratio of an accepted step.
bool CrossSectionSolver::chord(WarmPoint& w, Eigen::VectorXd& uv, Eigen::VectorXd& pv, double p,
                               const std::vector<InelasticState>& s, int& iterations, double& rate) {
  using Solver = nonlinear::NewtonSolver<nonlinear::MeritRatioStep, nonlinear::CallerFactored, nonlinear::ResidualTest>;
  MixedProblem prob = problem(p, sys_->lambda_z(), s, w.factor);
  prob.with_tangent = false;
  prob.record_history = false;
  Solver solver({chord_max_iterations}, nonlinear::MeritRatioStep(chord_max_rate), {}, {residual_tolerance(p)});
  Eigen::VectorXd x = MixedProblem::stacked(uv, pv);
  const nonlinear::Result res = solver.solve(prob, x);
  prob.unstack(x, uv, pv);
  if (res.status == nonlinear::Status::NotAdmissible) return false;  // at the start point: nothing counted
  iterations = solver.line_search().trials;
  rate = solver.line_search().worst;
  warm_.chord_iterations += iterations;
  return res.converged();
}

bool CrossSectionSolver::solve_warm(double p1, const std::vector<InelasticState>& s1, WarmPoint* w,
                                    bool newton_fallback) {
  const int ne = sys_->dofs().num_elements();
  if (static_cast<int>(s1.size()) != ne)
    throw InputError("CrossSectionModel::solve_warm: state has " + std::to_string(s1.size()) + " entries for " +
                     std::to_string(ne) + " elements");
  if (!w || w->owner != this || !solved_ || lz_current_ != sys_->lambda_z()) return false;
  Eigen::VectorXd uv = w->u, pv = w->pe;
  int iterations = 0;
  double rate = 0.0;
  const bool ok = w->factored && chord(*w, uv, pv, p1, s1, iterations, rate);
  const bool refresh = !ok || chord_refresh.refresh(iterations, rate);
  if (ok) {
    ++warm_.chord_solves;
  } else if (!newton_fallback) {
    ++warm_.failures;
    return false;
  } else {
    // Full Newton (with line search) from where the chord iterations stopped, without continuation.
    std::string why;
    double res = 0.0;
    // Its last factorization (one iterate before the solution) becomes the stored chord matrix.
    const int factorizations = stats_.factorizations;
    const bool converged = newton(uv, pv, p1, sys_->lambda_z(), s1, why, res, &w->factor);
    w->factored = converged && stats_.factorizations > factorizations;  // else w->factor may be a failed one
    if (!converged) {
      ++warm_.failures;
      return false;
    }
    ++warm_.newton_solves;
  }
  accept_warm(p1, s1, uv, pv);
  keep_in(*w);
  if ((ok && refresh) || !w->factored) factor_into(*w, u_, pe_, pressure_, state_);
  return true;
}

// A converged warm solve becomes the solution.
void CrossSectionSolver::accept_warm(double p1, const std::vector<InelasticState>& s1, const Eigen::VectorXd& uv,
                                     const Eigen::VectorXd& pv) {
  u_ = uv;
  pe_ = pv;
  pressure_ = p1;
  lz_current_ = sys_->lambda_z();
  state_ = s1;
  stale_ = false;
  secant_.valid = false;
  reactions_stale_ = true;
}

void CrossSectionSolver::store_warm_start(WarmPoint& w) {
  if (!solved_) throw InputError("CrossSectionModel::store_warm_start: the model has not been solved yet");
  w.owner = this;
  keep_in(w);
  factor_into(w, u_, pe_, pressure_, state_);
}

void CrossSectionSolver::keep_in(WarmPoint& w) const {
  w.u = u_;
  w.pe = pe_;
  w.pressure = pressure_;
  w.state = state_;
}

// The homotopy of solve() started from the warm start's equilibrium (its pressure and state) instead of the last
// solution: on a sweep point, pressure fixed and the field alone moving from the previous evaluation's to this one.
// Where the pressure path from the last solution ends at a limit point short of p1 (a fold of the pressure path), the
// field path from an equilibrium past the fold can still reach it. On failure the model is left as it was.
bool CrossSectionSolver::solve_from_warm(double p1, const std::vector<InelasticState>& s1, const WarmPoint* w,
                                         std::string& why) {
  if (!w || w->owner != this || !solved_ || stale_ || w->state.size() != s1.size() || lz_current_ != sys_->lambda_z()) {
    why = "no warm start of this model at these parameters";
    return false;
  }
  const Eigen::VectorXd u_keep = u_, pe_keep = pe_;
  const double p_keep = pressure_;
  const std::vector<InelasticState> s_keep = state_;
  const Secant secant_keep = secant_;
  u_ = w->u;
  pe_ = w->pe;
  pressure_ = w->pressure;
  state_ = w->state;
  secant_.valid = false;
  try {
    homotopy(p1, s1);
  } catch (const SolverError& e) {
    why = e.what();
    u_ = u_keep;
    pe_ = pe_keep;
    pressure_ = p_keep;
    state_ = s_keep;
    secant_ = secant_keep;
    return false;
  }
  ++warm_.field_paths;
  reactions_stale_ = true;
  return true;
}

}  // namespace vasotone::offline
