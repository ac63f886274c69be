#pragma once
// The FE model of the arterial cross-section (paper Sect. 2.2.2, 2.4.1): total-Lagrangian plane
// deformation F = [[F2D, 0], [0, lambda_z]] with fixed axial pre-stretch lambda_z, Q1 displacement and
// element-constant pressure (Q1P0) statically condensed: p_e = kappa (Jbar_e - 1), Jbar_e the element
// mean of J, which is the per-element stationarity of Eq. 5's p (J - 1) - p^2 / (2 kappa) (Eq. 18).
// Lumen pressure is a follower load on the current intima (Eq. 20); three dofs are fixed against rigid
// motion. Newton with line search and load-step cutting; CHOLMOD LDL^T (UMFPACK LU when the tangent is
// not positive definite), sparsity analysed once.
//
// Everything is SI: m, Pa, per unit reference length along the axis where an extensive quantity is meant.
// This header is the API the chemistry (offline/chemistry) and the sweep build on: keep it stable.
//
// The roles (deal.II step-44's): the discretization (offline/fe/discretization.h, built once per mesh), the
// immutable system at one set of parameters (cross_section_system.h: laws, kappa per tissue, assemble() const into
// a scratch), the mixed Q1P0 problem (mixed_problem.h), and the solver that owns the solution and the warm-start
// state (cross_section_solver.h). This class is the façade over them.
#include <array>
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "common/parameters.h"
#include "offline/fe/cross_section_types.h"
#include "offline/fe/tissue_laws.h"
#include "offline/materials/material.h"
#include "offline/mesh/mesh.h"

namespace vasotone::offline {

class CrossSectionSolver;

// Per-element inelastic state from a per-element SMC active stretch lambda_a (element-wise constant,
// Sect. 2.4.1): elements with SMC (healthy media, media.smc = true) get (lambda_a, lambda_s) with
// lambda_s = 1 + xi_c (lambda_a - 1) (Eq. 26); adventitia (no SMC, lambda_s = 1 by Sect. 2.2.2) and
// calcified elements (no SMC) get (1, 1) whatever lambda_a says.
std::vector<InelasticState> element_state_from_active_stretch(const Parameters& p, const Mesh& mesh,
                                                              const std::vector<double>& lambda_a);
// The same for a uniform lambda_a in the healthy media (Fig. 4 / Table 4 runs).
std::vector<InelasticState> uniform_active_state(const Parameters& p, const Mesh& mesh, double lambda_a);

class CrossSectionModel {
 public:
  // Mesh from p.geometry / p.calcification, laws from tissue_laws(p).
  explicit CrossSectionModel(const Parameters& p);
  // Explicit mesh and laws (tests, other geometries).
  CrossSectionModel(const Parameters& p, Mesh mesh, TissueLaws laws);
  ~CrossSectionModel();
  CrossSectionModel(const CrossSectionModel&) = delete;
  CrossSectionModel& operator=(const CrossSectionModel&) = delete;

  const Mesh& mesh() const;
  const Parameters& parameters() const;
  // Replaces the constitutive laws, bulk moduli and lambda_z by those of `p`, keeping the mesh (p must
  // build the same mesh: InputError otherwise), the last converged solution and the warm starts stored
  // from this model. Those are then starting guesses at the previous parameters, no longer equilibria:
  // the next solve() starts with a Newton from the last solution even at the same (pressure, state), and
  // solve_warm() uses a warm start's factorization (of the previous laws) as its chord matrix. For
  // repeated solves at slowly changing material parameters (offline/calibration).
  void set_parameters(const Parameters& p);
  NewtonOptions& newton_options();

  // Equilibrium at lumen pressure (Pa) for the per-element state; warm-starts from the last converged
  // (pressure, state). If the direct Newton solve fails, it walks from the last converged pair to the
  // requested one (pressure and state interpolated together) with step cutting; throws SolverError
  // (step, pressure, residual) if even the smallest step fails. The first solve starts at the reference
  // configuration with state (1, 1) and p = 0, which is an exact equilibrium only at lambda_z = 1; the
  // homotopy handles the rest (the unloaded state at a given lambda_a is NOT the reference).
  void solve(double lumen_pressure, const std::vector<InelasticState>& element_state);

  // Last converged solution.
  double pressure() const;
  const std::vector<InelasticState>& element_state() const;
  Eigen::Matrix2Xd displacement() const;   // u at the nodes, m
  Eigen::Matrix2Xd current_nodes() const;  // x = X + u, m
  double lumen_area() const;               // area enclosed by the deformed intima polygon, m^2
  double reference_lumen_area() const;     // same for the reference configuration, m^2
  double axial_stretch() const;            // lambda_z
  // In-plane deformation gradient F2D at Gauss point q (q1::gauss_point order) of element e.
  Eigen::Matrix2d deformation_gradient(int e, int q) const;
  ElementFields element_fields() const;
  // Reaction forces at the three constrained dofs (N per unit reference length): zero at an exact
  // equilibrium of a self-equilibrated load, so their size measures the constraint's minimality.
  Eigen::Vector3d reactions() const;

  // Save / restore the converged solution (warm starts, e.g. back to the unloaded state after a sweep).
  struct Snapshot {
    Eigen::VectorXd u;
    double pressure = 0.0;
    std::vector<InelasticState> state;
  };
  Snapshot snapshot() const;
  void restore(const Snapshot& s);

  // Warm start for repeated solves of nearby problems (the full local model's sweeps: the same pressure
  // at a slightly different inelastic field, one evaluation later). Holds a converged solution (u and the
  // element pressures) and a factorization of the tangent there, reused as the chord (modified Newton)
  // matrix. Opaque; empty until store_warm_start() fills it. Only solve_warm() reads it: solve() and
  // everything the table builder calls are unaffected.
  class WarmStart {
   public:
    WarmStart();
    ~WarmStart();
    WarmStart(WarmStart&&) noexcept;
    WarmStart& operator=(WarmStart&&) noexcept;
    bool valid() const;
    void clear();
    struct Data;

   private:
    friend class CrossSectionModel;
    std::unique_ptr<Data> d_;
  };
  using WarmStats = CrossSectionWarmStats;  // counts (offline/fe/cross_section_types.h)
  // Equilibrium at (lumen_pressure, element_state) by Newton from `guess` instead of continuation from
  // the last converged solution: chord iterations with guess's factorization, then full Newton from the
  // guess if those stall. Converged means the same residual test as solve(). On success the model holds
  // the solution as after solve() and `guess` is updated to it (its factorization refreshed when the
  // chord iterations were slow); returns false with the model unchanged otherwise (and when `guess` is
  // empty or the model has never been solved). newton_fallback = false: chord iterations only (a guess
  // they cannot converge from counts as a failure), for problems with more than one equilibrium where a
  // Newton from a far guess may land on another one than the caller's continuation would.
  bool solve_warm(double lumen_pressure, const std::vector<InelasticState>& element_state, WarmStart& guess,
                  bool newton_fallback = true);
  // Equilibrium at (lumen_pressure, element_state) by the homotopy of solve() from `from`'s equilibrium (its
  // pressure and state) instead of from the last converged solution: for a point of a repeated sweep whose pressure
  // path from the previous point ends at a limit point (offline/sweep/pressure_sweep.cpp), the path in the field
  // alone from the previous evaluation's equilibrium at that pressure. True with the model at the solution, as after
  // solve(); false with the model unchanged and `why` the homotopy's failure (also when `from` is empty, of another
  // model, or stored before set_parameters()).
  bool solve_from_warm(double lumen_pressure, const std::vector<InelasticState>& element_state, const WarmStart& from,
                       std::string& why);
  // Stores the last converged solution into `w`, with a fresh factorization of the tangent there.
  void store_warm_start(WarmStart& w);
  const WarmStats& warm_stats() const;

  // Global residual / tangent at a given dof vector (2 per node, x then y), constrained dofs included;
  // for tests (finite-difference checks) and diagnostics. Residual = internal - external.
  Eigen::VectorXd residual(const Eigen::VectorXd& u, double lumen_pressure,
                           const std::vector<InelasticState>& state) const;
  Eigen::MatrixXd dense_tangent(const Eigen::VectorXd& u, double lumen_pressure,
                                const std::vector<InelasticState>& state) const;
  // Total potential energy (internal energy - lambda_z p * lumen area) per unit reference length.
  double potential(const Eigen::VectorXd& u, double lumen_pressure, const std::vector<InelasticState>& state) const;

  using Stats = CrossSectionStats;  // counts and times (offline/fe/cross_section_types.h)
  const Stats& stats() const;
  void reset_stats();

 private:
  std::unique_ptr<CrossSectionSolver> solver_;
};

}  // namespace vasotone::offline
