// The optimiser of calibration.h: NLopt global stage (seeded), LN_BOBYQA polish, identifiability.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>

#include <nlopt.hpp>

#include "common/config.h"
#include "common/errors.h"
#include "common/stopwatch.h"
#include "offline/calibration/calibration.h"

namespace vasotone::offline {

namespace {
using Clock = std::chrono::steady_clock;

std::string result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached";
    case nlopt::XTOL_REACHED: return "xtol reached";
    case nlopt::MAXEVAL_REACHED: return "maxeval reached";
    case nlopt::MAXTIME_REACHED: return "maxtime reached";
    default: return "nlopt code " + std::to_string(static_cast<int>(r));
  }
}

// One NLopt stage over the unit cube; tracks the best point itself (NLopt's own may be lost on a throw).
struct Stage {
  CalibrationProblem& problem;
  const ProgressCallback& progress;
  ProgressInfo info;
  Clock::time_point t0;
  double* total_seconds_of_evaluations;
  int* evaluations_done;
  std::vector<double> best_x;
  double best = std::numeric_limits<double>::infinity();
  Evaluation best_eval;
  std::exception_ptr error;

  double operator()(const std::vector<double>& x) {
    std::vector<double> v(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) v[i] = problem.from_unit(static_cast<int>(i), x[i]);
    Evaluation e = problem.evaluate(v);
    *total_seconds_of_evaluations += e.seconds;
    ++*evaluations_done;
    if (e.objective < best) {
      best = e.objective;
      best_x = x;
      best_eval = e;
    }
    ++info.stage_evaluation;
    info.evaluation = *evaluations_done;
    info.best_objective = std::min(info.best_objective, e.objective);
    info.last_objective = e.objective;
    info.elapsed = seconds_since(t0);
    const double mean = *total_seconds_of_evaluations / *evaluations_done;
    info.eta = mean * std::max(0, info.total_budget - info.evaluation);
    if (progress) progress(info);
    return e.objective;
  }
  static double call(unsigned n, const double* x, double*, void* data) {
    Stage& s = *static_cast<Stage*>(data);
    try {
      return s(std::vector<double>(x, x + n));
    } catch (...) {
      s.error = std::current_exception();
      throw nlopt::forced_stop();
    }
  }
  std::string run(nlopt::opt& opt, std::vector<double>& x) {
    const int n = static_cast<int>(x.size());
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    opt.set_min_objective(&Stage::call, this);
    double f = 0.0;
    std::string status;
    try {
      status = result_name(opt.optimize(x, f));
    } catch (const nlopt::roundoff_limited&) {
      status = "roundoff limited";
    } catch (const nlopt::forced_stop&) {
      status = "forced stop";
    } catch (const std::exception& ex) {
      if (!error) throw SolverError(std::string("calibrate: NLopt failed: ") + ex.what());
    }
    if (error) std::rethrow_exception(error);
    return status;
  }
};

std::vector<double> unit_of(const CalibrationProblem& p, const std::vector<double>& v) {
  std::vector<double> x;
  for (std::size_t i = 0; i < v.size(); ++i) x.push_back(p.to_unit(static_cast<int>(i), v[i]));
  return x;
}
std::vector<double> value_of(const CalibrationProblem& p, const std::vector<double>& x) {
  std::vector<double> v;
  for (std::size_t i = 0; i < x.size(); ++i) v.push_back(p.from_unit(static_cast<int>(i), x[i]));
  return v;
}

nlopt::algorithm global_algorithm(GlobalOptimizer name) {
  if (name == GlobalOptimizer::DirectL) return nlopt::GN_DIRECT_L;
  if (name == GlobalOptimizer::Isres) return nlopt::GN_ISRES;
  return nlopt::GN_CRS2_LM;
}
}  // namespace

Identifiability identifiability_at(CalibrationProblem& problem, const std::vector<double>& v, double J0,
                                   const std::function<void(double)>& on_evaluation) {
  const auto t0 = Clock::now();
  const int n = problem.dimension();
  const double h = problem.spec().optimizer.hessian_step;
  Identifiability id;
  id.note = "coordinates: ln(value) for log parameters, value / (upper - lower) otherwise; step " + std::to_string(h);
  std::vector<double> theta(n);
  for (int i = 0; i < n; ++i) theta[i] = problem.to_theta(i, v[i]);
  // J at theta + h (a e_i + b e_j).
  auto J = [&](int i, int a, int j, int b) {
    std::vector<double> t = theta, w(n);
    t[i] += a * h;
    if (j >= 0) t[j] += b * h;
    for (int k = 0; k < n; ++k) w[k] = problem.from_theta(k, t[k]);
    const Evaluation e = problem.evaluate(w);
    ++id.evaluations;
    if (on_evaluation) on_evaluation(e.objective);
    if (e.failed) throw SolverError("the sweep failed at a Hessian stencil point: " + e.failure);
    return e.objective;
  };
  Eigen::MatrixXd H(n, n);
  try {
    for (int i = 0; i < n; ++i) {
      H(i, i) = (J(i, 1, -1, 0) - 2.0 * J0 + J(i, -1, -1, 0)) / (h * h);
      for (int j = 0; j < i; ++j) {
        H(i, j) = H(j, i) = (J(i, 1, j, 1) - J(i, 1, j, -1) - J(i, -1, j, 1) + J(i, -1, j, -1)) / (4.0 * h * h);
      }
    }
  } catch (const std::exception& ex) {  // a stencil point outside a key's range, or a failed sweep
    id.note = std::string("not available: ") + ex.what();
    id.seconds = seconds_since(t0);
    return id;
  }
  id.available = true;
  id.hessian = H;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
  id.eigenvalues = eig.eigenvalues();
  id.eigenvectors = eig.eigenvectors();
  const double lo = id.eigenvalues(0), hi = id.eigenvalues(n - 1);
  id.condition = lo > 0 ? hi / lo : std::numeric_limits<double>::infinity();
  if (lo > 0) {
    const Eigen::MatrixXd C = H.inverse();
    id.correlation.resize(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) id.correlation(i, j) = C(i, j) / std::sqrt(C(i, i) * C(j, j));
    // S = W J (W = sum of weights), H_S = W H; s^2 = S / (N - n); cov = 2 s^2 H_S^-1 = 2 J / (N - n) H^-1.
    const int N = problem.data().num_points();
    if (N > n)
      for (int i = 0; i < n; ++i) id.standard_error.push_back(std::sqrt(2.0 * J0 / (N - n) * C(i, i)));
  } else {
    id.note += "; the Hessian is not positive definite: the optimum is not a strict minimum in every direction";
  }
  id.seconds = seconds_since(t0);
  return id;
}

// The global stage (on the spec's global_set parameters when given); updates the best point so far.
void run_global(CalibrationProblem& problem, const ProgressCallback& progress, ProgressInfo& info,
                Clock::time_point t0, double& eval_seconds, int& done, int global_budget, std::vector<double>& best_x,
                double& best, Evaluation& best_eval, CalibrationResult& res) {
  const OptimizerSpec& o = problem.spec().optimizer;
  const int n = problem.dimension();
  const auto tg = Clock::now();
  nlopt::srand(o.seed);  // CRS2 / ISRES draw random points: fixed seed, deterministic result
  nlopt::opt opt(global_algorithm(o.global), static_cast<unsigned>(n));
  opt.set_maxeval(global_budget);
  // The global stage on its own parameters when the spec has global_set (e.g. a coarser mesh).
  std::unique_ptr<CalibrationProblem> coarse;
  if (!o.global_set.empty()) {
    Parameters pg = problem.base();
    for (const auto& a : o.global_set) apply_override(pg, a);
    coarse = std::make_unique<CalibrationProblem>(pg, problem.spec(), problem.data());
  }
  CalibrationProblem& gp = coarse ? *coarse : problem;
  Stage g{gp, progress, info, t0, &eval_seconds, &done, {}, std::numeric_limits<double>::infinity(), {}, {}};
  g.info.stage = "global";
  g.info.stage_evaluation = 0;
  g.info.stage_budget = global_budget;
  std::vector<double> xg = best_x;
  res.global_status = g.run(opt, xg);
  res.global_evaluations = g.info.stage_evaluation;
  res.global_seconds = seconds_since(tg);
  info = g.info;
  if (coarse) {  // its optimum, evaluated on the spec's own parameters
    res.global_coarse_objective = g.best;
    const Evaluation e = problem.evaluate(value_of(problem, g.best_x));
    ++done;
    if (e.objective < best) {
      best = e.objective;
      best_x = g.best_x;
      best_eval = e;
    }
  } else if (g.best < best) {
    best = g.best;
    best_x = g.best_x;
    best_eval = g.best_eval;
  }
}

CalibrationResult calibrate(CalibrationProblem& problem, const ProgressCallback& progress) {
  const auto t0 = Clock::now();
  const int n = problem.dimension();
  const OptimizerSpec& o = problem.spec().optimizer;
  const bool global = o.global != GlobalOptimizer::None;
  const int global_budget = global ? (o.global_evaluations > 0 ? o.global_evaluations : 20 * (n + 1)) : 0;
  const int local_budget = o.local_evaluations > 0 ? o.local_evaluations : 30 * (n + 1);
  const int hessian_budget = 2 * n * n;
  double eval_seconds = 0.0;
  int done = 0;
  CalibrationResult res;
  res.start = problem.start();
  std::vector<double> x = unit_of(problem, res.start);

  ProgressInfo info;
  info.total_budget = 1 + global_budget + local_budget + hessian_budget;
  info.best_objective = std::numeric_limits<double>::infinity();
  Stage start{problem, progress, info, t0, &eval_seconds, &done, {}, std::numeric_limits<double>::infinity(), {}, {}};
  start.info.stage = "start";
  start.info.stage_budget = 1;
  res.start_objective = start(x);
  info = start.info;

  std::vector<double> best_x = x;
  double best = res.start_objective;
  Evaluation best_eval = start.best_eval;
  if (global) run_global(problem, progress, info, t0, eval_seconds, done, global_budget, best_x, best, best_eval, res);
  res.global_best = value_of(problem, best_x);
  res.global_objective = best;
  {
    const auto tl = Clock::now();
    nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(n));
    opt.set_maxeval(local_budget);
    opt.set_xtol_abs(o.x_tolerance);
    opt.set_ftol_rel(1e-12);
    std::vector<double> step(n);
    for (int i = 0; i < n; ++i) step[i] = std::min(0.05, std::max(0.5 * std::max(best_x[i], 1.0 - best_x[i]), 1e-3));
    opt.set_initial_step(step);
    Stage l{problem, progress, info, t0, &eval_seconds, &done, {}, std::numeric_limits<double>::infinity(), {}, {}};
    l.info.stage = "local";
    l.info.stage_evaluation = 0;
    l.info.stage_budget = local_budget;
    l.info.total_budget = done + local_budget + hessian_budget;
    std::vector<double> xl = best_x;
    res.local_status = l.run(opt, xl);
    res.local_evaluations = l.info.stage_evaluation;
    res.local_seconds = seconds_since(tl);
    info = l.info;
    if (l.best < best) {
      best = l.best;
      best_x = l.best_x;
      best_eval = l.best_eval;
    }
  }
  res.best = value_of(problem, best_x);
  res.at_best = best_eval;
  info.stage = "hessian";
  info.stage_evaluation = 0;
  info.stage_budget = hessian_budget;
  info.total_budget = done + hessian_budget;
  res.identifiability = identifiability_at(problem, res.best, best, [&](double J) {
    ++done;
    ++info.stage_evaluation;
    info.evaluation = done;
    info.last_objective = J;
    info.elapsed = seconds_since(t0);
    info.eta = info.elapsed / done * std::max(0, info.total_budget - done);
    if (progress) progress(info);
  });
  res.total_seconds = seconds_since(t0);
  return res;
}

}  // namespace vasotone::offline
