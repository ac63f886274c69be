#pragma once
// NO/ROS reaction-diffusion in the arterial wall (paper Eq. 22-23) on the cross-section mesh.
//
// Unknowns (Sect. 2.4.1: "the remainder between actual and basal concentrations, normalized"):
//   u = C_NO / C_NO^b - 1,   v = C_ROS / C_ROS^b - 1      (bilinear nodal fields, material concentrations)
// Dividing Eq. 22a by C_NO^b = n and Eq. 22b by C_ROS^b = r, with (1+u)(1+v) = 1 + u + v + uv:
//   du/dt = D_NO  Div(K Grad u) - eta u - K_RNS r (u + v + uv) - (eta + K_RNS r - P_NO / n)     (22a)
//   dv/dt = D_ROS Div(K Grad v)         - K_RNS n (u + v + uv) - (K_RNS n - P_ROS / r)         (22b)
// with K = J C^{-1} (current configuration, Eq. 22; J = lambda_z det F2D, C^{-1} its in-plane block) or
// K = I (reference configuration), times epsilon in calcified elements. P_NO = P_NO^b, P_ROS = P_ROS^b in
// healthy media and adventitia and 0 in calcified tissue (docs/model.md §2). With Eq. 28 both brackets
// vanish in healthy tissue, so u = v = 0 is the basal steady state exactly (to round-off).
// Boundary conditions (Eq. 23): Dirichlet values on the intima nodes, zero flux on the outer boundary,
// continuity at the media-adventitia interface (conforming mesh).
//
// Discretisation: Galerkin Q1 for the diffusion (2x2 Gauss, reference volume), nodal (lumped) quadrature
// for the time derivative and the reactions. The lumping is deliberate: the NO-ROS reaction has a fast
// mode (rate eta + K_RNS (n + r) ~ 48/s, reaction length sqrt(D / 48 s^-1) ~ 4 um) that no practical
// mesh resolves; with a consistent mass it rings from element to element (ratio 2 - sqrt 3 with the
// sign alternating), with nodal quadrature it decays monotonically and stays in the first element.
// Nodal quadrature keeps second order in space (checked by the manufactured-solution tests).
// Time: BDF2 with variable step (a backward-Euler first step), damped / modified Newton on the bilinear
// term, a sparse LU (Eigen SparseLU or UMFPACK) with the sparsity pattern analysed once and numeric
// refactorisations only when the modified-Newton contraction asks for one.
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include "common/parameters.h"
#include "offline/mesh/mesh.h"

namespace vasotone::offline {

// The constants of Eq. 22 in SI, collected once from the parameters.
struct ChemistryConstants {
  double D_no = 0, D_ros = 0;       // m^2/s
  double eta = 0;                   // 1/s
  double K = 0;                     // K_RNS, m^3/(mol s)
  double c_no_b = 0, c_ros_b = 0;   // C_NO^b, C_ROS^b, mol/m^3
  double p_no_b = 0, p_ros_b = 0;   // P_NO^b, P_ROS^b in healthy tissue, mol/(m^3 s)
  double epsilon = 1e-3;            // calcified diffusivity factor (docs/model.md §2)
  double lambda_z = 1.0;            // axial stretch, enters J in the current configuration
  static ChemistryConstants from(const Parameters& p);  // C_ROS^b, P_ROS^b from Parameters::derived()
};

// Nodal fields of the scaled unknowns.
struct ChemFields {
  Eigen::VectorXd u;  // C_NO / C_NO^b - 1
  Eigen::VectorXd v;  // C_ROS / C_ROS^b - 1
  static ChemFields basal(int n_nodes) { return {Eigen::VectorXd::Zero(n_nodes), Eigen::VectorXd::Zero(n_nodes)}; }
};

// History of a transient (BDF2 needs two levels).
struct ChemTransient {
  double t = 0.0;
  ChemFields y;        // at t
  ChemFields y_prev;   // at t - h_prev (valid when steps > 0)
  ChemFields y_prev2;  // at t - h_prev - h_prev2 (valid when steps > 1; only the Newton predictor uses it)
  double h_prev = 0.0, h_prev2 = 0.0;
  int steps = 0;       // 0: the next step is backward Euler
};

// Sparse direct solver of the Newton systems. Eigen's SparseLU (COLAMD) is the default: on this problem
// (2 unknowns per node, periodic structured mesh) it factorises 2.5 times faster than UMFPACK with the
// reference BLAS the project builds against (docs/benchmarks.md, Chemistry).
enum class ChemLinearSolver { SparseLU, Umfpack };

struct ChemNewtonOptions {
  ChemLinearSolver linear_solver = ChemLinearSolver::SparseLU;
  // Converged when the estimated error after the last Newton increment, max |delta u|, |delta v|
  // (dimensionless ratios) times theta / (1 - theta) with theta the observed contraction (1 for the first
  // increment of a solve), is below increment_tolerance, or the scaled residual (steady_residual) is below
  // residual_tolerance. The residual test is kept at round-off level on purpose: the scaling
  // uses the fastest reaction rate (~48/s), and slow modes (the NO-ROS slow mode, ~0.008/s, or ROS in
  // a calcified sector, eps D / h^2 ~ 1e-4/s) would let a looser residual hide errors ~1e5 times larger.
  double residual_tolerance = 1e-14;
  double increment_tolerance = 1e-10;  // estimated error in C / C^b: far below any time or space error
  int max_iterations = 30;
  int max_line_search = 10;            // backtracking halvings
  // Modified Newton: keep the LU factorisation across iterations, steps and solves while the increments
  // contract by at least this factor per iteration (the Newton matrix changes little from one step to
  // the next); refactorise otherwise. false: a fresh factorisation every iteration (exact Newton).
  bool reuse_factorization = true;
  double refactor_contraction = 0.25;
  // Steady solve: a Newton root with a concentration below -admissible_undershoot * C^b is rejected
  // (the bilinear reaction has spurious roots with negative concentrations that Newton can reach from a
  // far start) and the pseudo-transient continuation, which follows the physical dynamics, takes over.
  // Small negative values are legitimate: the Q1 diffusion on elongated elements is not an M-matrix,
  // so next to the calcification the discrete solution undershoots zero by ~1e-4 C^b.
  double admissible_undershoot = 0.01;
};

struct ChemSolveReport {
  int iterations = 0;             // Newton iterations (= factorisations)
  double residual = 0.0;          // final scaled residual
  double increment = 0.0;         // last max |delta|
  int pseudo_transient_steps = 0; // steady solve only: continuation steps used before Newton converged
};

// Intima Dirichlet values (u, v) at an intima node and time t.
using DirichletFn = std::function<Eigen::Vector2d(int node, double t)>;
// Verification hooks (manufactured solutions): a volumetric source added to the right-hand sides of the
// scaled equations (1/s) at reference position X and time t, and an outward flux (K Grad u . N, K Grad v
// . N scaled by D, m/s) on the outer boundary at X with reference outward normal N.
struct ChemForcing {
  std::function<Eigen::Vector2d(const Eigen::Vector2d& X, double t)> source;
  std::function<Eigen::Vector2d(const Eigen::Vector2d& X, const Eigen::Vector2d& N, double t)> outer_flux;
};

class WallReactionDiffusion {
 public:
  WallReactionDiffusion(const Mesh& mesh, const ChemistryConstants& c);
  ~WallReactionDiffusion();
  WallReactionDiffusion(const WallReactionDiffusion&) = delete;
  WallReactionDiffusion& operator=(const WallReactionDiffusion&) = delete;

  const Mesh& mesh() const;
  const ChemistryConstants& constants() const;
  ChemNewtonOptions& newton_options();

  // Diffusion tensor K = I (reference configuration).
  void use_reference_configuration();
  // Diffusion tensor K = J C^{-1} from current nodal coordinates (2 x n_nodes, m). Throws SolverError if
  // an element is inverted at a Gauss point.
  void use_current_configuration(const Eigen::Matrix2Xd& current_nodes);

  // Forget the kept LU factorisation (the next Newton iteration factorises afresh); for benchmarks and
  // for callers that know the operator changed a lot.
  void drop_factorization();

  void set_dirichlet(DirichletFn f);
  void set_forcing(ChemForcing f);  // verification only; default: none

  // Steady state of Eq. 22 starting from y (overwritten). Newton with line search; if it fails or lands
  // on an inadmissible root (see ChemNewtonOptions), pseudo-transient continuation from y (backward
  // Euler with growing steps) and Newton again.
  ChemSolveReport solve_steady(ChemFields& y, double t = 0.0);
  // One implicit step of size h from s.t to s.t + h (BDF2, backward Euler when s.steps == 0).
  ChemSolveReport step(ChemTransient& s, double h);
  // Advance s to t_end with steps of at most h_max (the last one shortened to land on t_end).
  ChemSolveReport advance(ChemTransient& s, double t_end, double h_max);

  // Residual of the steady equations (free rows; Dirichlet rows zero), scaled per node by
  // 1 / (m_a (eta + K_RNS (n + r))) with m_a the lumped reference mass: the imbalance in ratio units per
  // fastest reaction time. Its inf-norm is what the Newton tolerance refers to.
  Eigen::VectorXd steady_residual(const ChemFields& y, double t = 0.0);
  // The Newton matrix of the steady problem, d steady_residual / d(u, v), dense, 2 n x 2 n with the
  // node-interleaved order (2a: u, 2a+1: v); Dirichlet rows and columns zero. Small meshes (tests).
  Eigen::MatrixXd steady_jacobian_dense(const ChemFields& y);

  // Element averages over the reference element (2x2 Gauss): int_e f dV0 / int_e dV0.
  Eigen::VectorXd element_average(const Eigen::VectorXd& nodal) const;
  // Lumped reference mass per node (int N_a dV0, m^2 per unit length).
  const Eigen::VectorXd& lumped_mass() const;
  bool is_dirichlet(int node) const;
  // The operators of the residual, for reduced models (offline/reduced): the diffusion stiffness of the
  // current configuration, int Grad N_a . (eps K) Grad N_b dV0 (without D_NO, D_ROS; all nodes), and the
  // nodal basal imbalances b_u, b_v (zero in healthy tissue), so that on the free nodes
  //   m u' = -D_NO S u - m (eta u + K r w) - b_u,   m v' = -D_ROS S v - m K n w - b_v,   w = u + v + u v.
  const Eigen::SparseMatrix<double>& diffusion_stiffness() const;
  const Eigen::VectorXd& basal_imbalance_no() const;
  const Eigen::VectorXd& basal_imbalance_ros() const;

  struct Stats {
    int factorizations = 0;
    int residual_evaluations = 0;
    double assembly_seconds = 0, factor_seconds = 0, solve_seconds = 0;
  };
  const Stats& stats() const;
  void reset_stats();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vasotone::offline
