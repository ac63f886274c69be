#pragma once
// Calibration of wall parameters to pressure-area / pressure-radius curves (`vasotone calibrate`,
// docs/calibration.md): the FE cross-section swept at each curve's uniform lambda_a, the model's values
// at the data pressures, a weighted least-squares objective over the free parameters (bounded, tied),
// an NLopt global derivative-free stage (fixed seed) then a LN_BOBYQA polish, and the identifiability
// at the optimum from a central-difference Hessian of the objective.
//
// Objective: J = sum_k w_k r_k^2 / sum_k w_k, r_k = (m_k - d_k) / d_k ("relative") or (m_k - d_k) / D
// ("absolute", D = the data's RMS value), m_k the model's area (or radius r = (A / pi)^(1/2)) at the
// point's pressure: the sweep runs at p = 0 .. (the curve's highest pressure) in sweep.steps equal steps
// and is interpolated there by PCHIP (exact at the sweep pressures). RMS = sqrt(J).
//
// Warm starts: every curve keeps its CrossSectionModel and the per-point warm starts of its last sweep
// (offline/sweep/pressure_sweep.h) from one evaluation to the next; a new parameter set is loaded with
// CrossSectionModel::set_parameters, so each sweep point starts from the previous evaluation's solution.
// A warm sweep that fails is repeated on a fresh model (cold); one that fails cold makes the evaluation a
// failure (J = failure_objective), counted in the result.
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "common/parameters.h"
#include "offline/calibration/calibration_data.h"
#include "offline/calibration/calibration_spec.h"

namespace vasotone::offline {

inline constexpr double failure_objective = 10.0;  // J of an evaluation whose sweep failed (RMS 316 %)

struct Evaluation {
  std::vector<std::vector<double>> model;  // per curve, per data point: area m^2 or radius m
  std::vector<std::vector<double>> grid_pressure, grid_value;  // per curve: the sweep itself (Pa; m^2 or m)
  std::vector<double> residual;            // r_k, curves in order, points in order
  std::vector<double> curve_rms;           // per curve: sqrt of its weighted mean r^2
  double objective = 0.0;                  // J
  bool failed = false;
  std::string failure;                     // the solver's message when failed
  double seconds = 0.0;
};

class CalibrationProblem {
 public:
  // Checks the data against the spec (InputError: fewer points than parameters, curves without a tone
  // state, keys that are not real-valued, bounds outside a key's range).
  CalibrationProblem(const Parameters& base, const CalibrationSpec& spec, const CalibrationData& data);
  ~CalibrationProblem();

  int dimension() const { return static_cast<int>(spec_.parameters.size()); }
  const CalibrationSpec& spec() const { return spec_; }
  const CalibrationData& data() const { return data_; }
  const Parameters& base() const { return base_; }
  std::vector<double> start() const;                         // the free parameters' start values
  Parameters parameters_at(const std::vector<double>& v) const;  // base with the free parameters at v
  // key -> value (config units) at v, for every key of every free parameter.
  std::vector<std::pair<std::string, double>> key_values(const std::vector<double>& v) const;
  double lambda_a(int curve, const Parameters& p) const;     // the curve's uniform lambda_a at p

  // Optimiser coordinates: x in [0, 1] between the bounds (in ln v for log parameters).
  double to_unit(int i, double v) const;
  double from_unit(int i, double x) const;
  // Identifiability coordinates: theta = ln v (log parameters) or v / (upper - lower).
  double to_theta(int i, double v) const;
  double from_theta(int i, double t) const;

  Evaluation evaluate(const std::vector<double>& v);  // warm-started from the previous evaluation
  int evaluations() const { return evaluations_; }
  int failures() const { return failures_; }
  int cold_restarts() const;                          // warm sweeps repeated on a fresh model
  int warm_points() const;                            // sweep points solved from their warm start

 private:
  struct Slot;
  void solve_curve(int c, const Parameters& p, Evaluation& e);
  Parameters base_;
  CalibrationSpec spec_;
  CalibrationData data_;
  std::vector<std::vector<double>> base_values_;  // per parameter, per key (config units)
  double scale_ = 1.0;                            // D of the absolute residual
  std::vector<std::unique_ptr<Slot>> slots_;      // one per curve
  int evaluations_ = 0, failures_ = 0;
};

struct Identifiability {
  bool available = false;
  std::string note;                  // why not available, or what the coordinates are
  Eigen::MatrixXd hessian;           // d2 J / d theta_i d theta_j at the optimum
  Eigen::VectorXd eigenvalues;       // ascending
  Eigen::MatrixXd eigenvectors;      // columns, in the order of the eigenvalues
  double condition = 0.0;            // max / min eigenvalue (inf when min <= 0)
  Eigen::MatrixXd correlation;       // from H^-1 (when H is positive definite)
  std::vector<double> standard_error;  // 1-sigma in theta: sqrt(2 s^2 [H_S^-1]_ii), s^2 = S / (N - n)
  int evaluations = 0;
  double seconds = 0.0;
};

struct ProgressInfo {
  std::string stage;     // "global", "local", "hessian"
  int stage_evaluation = 0, stage_budget = 0;
  int evaluation = 0, total_budget = 0;  // all stages; the budget is an upper bound (BOBYQA stops early)
  double best_objective = 0.0, last_objective = 0.0;
  double elapsed = 0.0, eta = 0.0;        // s; eta from the mean evaluation time and the remaining budget
};
using ProgressCallback = std::function<void(const ProgressInfo&)>;

struct CalibrationResult {
  std::vector<double> start, global_best, best;  // free parameter values
  double start_objective = 0.0, global_objective = 0.0;  // global: of the best point so far, on the spec's parameters
  double global_coarse_objective = std::numeric_limits<double>::quiet_NaN();  // with global_set: on those
  Evaluation at_best;
  int global_evaluations = 0, local_evaluations = 0;
  double global_seconds = 0.0, local_seconds = 0.0, total_seconds = 0.0;
  std::string global_status, local_status;  // NLopt's stop reason
  Identifiability identifiability;
};

CalibrationResult calibrate(CalibrationProblem& problem, const ProgressCallback& progress = {});

// The identifiability part alone, at v (2 n^2 evaluations).
Identifiability identifiability_at(CalibrationProblem& problem, const std::vector<double>& v, double objective,
                                   const std::function<void(double)>& on_evaluation = {});

}  // namespace vasotone::offline
