#pragma once
// The plain records of the FE cross-section (offline/fe/cross_section_model.h is the API): Newton options, the
// per-element output fields, and the solver's counts. Here so that the system, the mixed problem and the solver
// (offline/fe/cross_section_system.h, mixed_problem.h, cross_section_solver.h) share them with the façade.
#include <vector>

#include <Eigen/Dense>

namespace vasotone::offline {

struct NewtonOptions {
  // Converged when both the u-residual and the element pressure equations (as forces) are below
  // tol * F(p), F(p) = ||f_ext|| of max(|p|, 1 kPa) on the reference intima; or when the increment is
  // below increment_tolerance * (mean inner radius) / no step lowers the residual, with the residual
  // within 1e3 tol * F(p) (the round-off plateau at kappa/mu = 1e4).
  double residual_tolerance = 1e-9;
  double increment_tolerance = 1e-11;
  int max_iterations = 25;  // per load step
  int max_step_cuts = 12;   // bisections of the load step before SolverError
  int max_line_search = 8;  // backtracking halvings of the Newton step
  int max_snap_throughs = 4;  // limit points passed per solve() when the step cuts stall (snap_through.cpp)
  bool cholesky = true;     // CHOLMOD LDL^T when positive definite, else UMFPACK LU (false: LU always)
};

// Per-element output fields (element means over the 2x2 Gauss points).
struct ElementFields {
  std::vector<double> lambda_theta;     // sqrt(e_theta . C e_theta), reference e_theta (Fig. 9)
  std::vector<double> J;                // volume ratio det F (lambda_z included)
  std::vector<double> pressure;         // p_e = kappa (Jbar_e - 1), Pa: mean-stress part, tension positive
  std::vector<Eigen::Matrix3d> cauchy;  // total Cauchy stress sigma = p_e I + J^-1 P_law F^T, Cartesian, Pa
  std::vector<double> sigma_theta;      // e'_theta . sigma e'_theta, e'_theta = F e_theta / |F e_theta|, Pa
  std::vector<double> sigma_theta_smc;  // e'_theta . sigma_smc e'_theta, the SMC share (Fig. 9, see .cpp), Pa
};

// Counts and times of the solver (CrossSectionModel::Stats).
struct CrossSectionStats {
  int newton_iterations = 0;     // all Newton iterations (= residual + tangent assemblies)
  int residual_evaluations = 0;  // including line-search trials
  int factorizations = 0;        // numeric factorizations (symbolic analysis once per solver)
  int lu_fallbacks = 0;          // of which the LDL^T found the tangent indefinite and UMFPACK LU was used
  int load_steps = 0;            // accepted load steps (after cuts)
  int step_cuts = 0;
  int snap_throughs = 0;  // limit points of a homotopy passed by CrossSectionSolver::snap_through
  double assembly_seconds = 0, factor_seconds = 0, solve_seconds = 0;
  std::vector<double> last_residual_history;  // ||r|| per iteration of the last load step
  // Sums the counts and times of another model's (e.g. the sweep's helper threads); keeps this history.
  CrossSectionStats& operator+=(const CrossSectionStats& o) {
    newton_iterations += o.newton_iterations;
    residual_evaluations += o.residual_evaluations;
    factorizations += o.factorizations;
    lu_fallbacks += o.lu_fallbacks;
    load_steps += o.load_steps;
    step_cuts += o.step_cuts;
    snap_throughs += o.snap_throughs;
    assembly_seconds += o.assembly_seconds;
    factor_seconds += o.factor_seconds;
    solve_seconds += o.solve_seconds;
    return *this;
  }
};

// Counts of the warm-started solves (CrossSectionModel::WarmStats).
struct CrossSectionWarmStats {
  int chord_solves = 0;      // converged with chord iterations only (stored factorization)
  int newton_solves = 0;     // chord stalled, full Newton from the warm start converged
  int failures = 0;          // neither converged (model unchanged; the caller falls back to solve())
  int chord_iterations = 0;  // residual-only assemblies + back-substitutions
  int refactorizations = 0;  // stored factorizations refreshed at a converged solution
  int field_paths = 0;       // solved by the homotopy from a warm start's equilibrium (solve_from_warm)
  CrossSectionWarmStats& operator+=(const CrossSectionWarmStats& o) {
    chord_solves += o.chord_solves;
    newton_solves += o.newton_solves;
    failures += o.failures;
    chord_iterations += o.chord_iterations;
    refactorizations += o.refactorizations;
    field_paths += o.field_paths;
    return *this;
  }
};

}  // namespace vasotone::offline
