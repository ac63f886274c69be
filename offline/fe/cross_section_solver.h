#pragma once
// The solver of the FE cross-section: it owns the solution (u, the element pressures, the lumen pressure,
// lambda_z and the state it is an equilibrium for), the linear solver and assembly scratch, the warm-start
// bookkeeping and the counts; the system it solves (offline/fe/cross_section_system.h) is immutable and replaced
// as a whole by set_system() (new parameters). Newton with line search on the mixed problem
// (offline/fe/mixed_problem.h), load-step continuation, and the chord iterations of the warm starts
// (offline/fe/warm_solve.cpp). CrossSectionModel (offline/fe/cross_section_model.h) is the façade.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "offline/fe/cross_section_system.h"
#include "offline/fe/cross_section_types.h"
#include "offline/fe/mixed_problem.h"
#include "offline/fe/tangent_factor.h"

namespace vasotone::offline {

// A warm start: a converged solution and its own factorization (CrossSectionModel::WarmStart holds one).
struct WarmPoint {
  const void* owner = nullptr;  // the solver it was stored from (same mesh, same sparsity pattern)
  Eigen::VectorXd u, pe;
  double pressure = 0.0;  // the lumen pressure and state u is an equilibrium for (solve_from_warm)
  std::vector<InelasticState> state;
  TangentFactor factor;
  bool factored = false;
  WarmPoint() { factor.accept_indefinite = true; }
};

class CrossSectionSolver {
 public:
  explicit CrossSectionSolver(std::shared_ptr<const CrossSectionSystem> system);

  const CrossSectionSystem& system() const { return *sys_; }
  // The same discretization at new parameters: the solution becomes a starting guess (CrossSectionModel docs).
  void set_system(std::shared_ptr<const CrossSectionSystem> system);

  // CrossSectionModel::solve, solve_warm, store_warm_start (see there).
  void solve(double p1, const std::vector<InelasticState>& s1);
  bool solve_warm(double p1, const std::vector<InelasticState>& s1, WarmPoint* w, bool newton_fallback);
  bool solve_from_warm(double p1, const std::vector<InelasticState>& s1, const WarmPoint* w, std::string& why);
  void store_warm_start(WarmPoint& w);
  // Sets the solution to u at (pressure, state) and lambda_z of the system (CrossSectionModel::restore).
  void restore(const Eigen::VectorXd& u, double pressure, const std::vector<InelasticState>& state);

  // Last converged solution.
  const Eigen::VectorXd& u() const { return u_; }
  double pressure() const { return pressure_; }
  double axial_stretch() const { return lz_current_; }
  const std::vector<InelasticState>& state() const { return state_; }
  // Reaction forces at the constrained dofs, assembled on first demand after a solve.
  Eigen::Vector3d reactions();

  NewtonOptions& options() { return options_; }
  const CrossSectionStats& stats() const { return stats_; }
  void reset_stats() { stats_ = CrossSectionStats{}; }
  const CrossSectionWarmStats& warm_stats() const { return warm_; }

 private:
  double residual_tolerance(double p) const;
  MixedProblem problem(double p, double lz, const std::vector<InelasticState>& s, TangentFactor& f);
  bool newton(Eigen::VectorXd& uv, Eigen::VectorXd& pv, double p, double lz, const std::vector<InelasticState>& s,
              std::string& why, double& last_residual, TangentFactor* tf = nullptr);
  // Past a limit point of the homotopy: pseudo-transient continuation at the target, then Newton
  // (offline/fe/snap_through.cpp). (uv, pv) are set only on success.
  bool snap_through(Eigen::VectorXd& uv, Eigen::VectorXd& pv, double p, double lz, const std::vector<InelasticState>& s,
                    std::string& why, double& last_residual);
  bool snap_walk(double start, Eigen::VectorXd& uv, Eigen::VectorXd& pv, double p, double lz,
                 const std::vector<InelasticState>& s, std::string& why, double& last_residual);
  // snap_through from the current solution to (p, lz, s): on success the solution and the counts are updated.
  bool snap_to(double p, double lz, const std::vector<InelasticState>& s, std::string& why);
  void first_solve(const std::vector<InelasticState>& s1);
  void homotopy(double p1, const std::vector<InelasticState>& s1);
  void resolve_at_new_parameters(double p1, const std::vector<InelasticState>& s1);
  bool factor_into(WarmPoint& w, const Eigen::VectorXd& uv, const Eigen::VectorXd& pv, double p,
                   const std::vector<InelasticState>& s);
  bool chord(WarmPoint& w, Eigen::VectorXd& uv, Eigen::VectorXd& pv, double p, const std::vector<InelasticState>& s,
             int& iterations, double& rate);
  void keep_in(WarmPoint& w) const;  // the solution (u, pe, pressure, state) into w
  void accept_warm(double p1, const std::vector<InelasticState>& s1, const Eigen::VectorXd& uv,
                   const Eigen::VectorXd& pv);

  std::shared_ptr<const CrossSectionSystem> sys_;
  AssemblyScratch scratch_;
  TangentFactor factor_;  // linear solver of solve(); solve_warm() uses the warm start's own

  Eigen::VectorXd u_;
  Eigen::VectorXd pe_;  // element pressures (mixed unknowns; = kappa (Jbar - 1) at convergence)
  double pressure_ = 0.0;
  double lz_current_ = 1.0;
  std::vector<InelasticState> state_;
  bool solved_ = false;
  bool stale_ = false;  // set_system() since the last converged solve: u, pe are a guess
  struct Secant {       // start of the last solve() when it changed only the pressure
    bool valid = false;
    Eigen::VectorXd u, pe;
    double pressure = 0.0;
  } secant_;
  Eigen::Vector3d reactions_ = Eigen::Vector3d::Zero();
  bool reactions_stale_ = false;  // set by every solve: reactions() assembles them on demand

  NewtonOptions options_;
  CrossSectionStats stats_;
  CrossSectionWarmStats warm_;
};

}  // namespace vasotone::offline
