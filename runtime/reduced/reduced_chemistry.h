#pragma once
// POD-Galerkin reduced model of the wall's NO/ROS chemistry (Eq. 22-23) for the runtime (issue 14): the
// full chemistry (offline/chemistry/reaction_diffusion.h) projected onto a few modes built offline, with its
// quadratic reaction kept exactly (reduced tensors, no hyper-reduction) and the geometry-dependent diffusion
// supplied per slow step by the caller. No FE code: everything here is small dense linear algebra.
//
// The full model (nodal, lumped mass m, stiffness S of the configuration the chemistry diffuses in):
//   m u' = -D_NO S u - m (eta u + K r w) - b_u,     m v' = -D_ROS S v - m K n w - b_v,    w = u + v + u v,
// on the free nodes, u = N - 1 and v = 0 on the intima (Eq. 23a, N = C_NO,e / C_NO^b, ROS basal).
// Reduced: u = (N - 1) g + Phi a, v = Psi b, g the indicator of the intima nodes, Phi and Psi zero there and
// orthonormal in the lumped-mass inner product (Phi' M Phi = I, Psi' M Psi = I). Galerkin:
//   a' = -D_NO (S_u a + (N - 1) s_g) - eta a - K r (a + C b + T_u(a, b)) - beta_u
//   b' = -D_ROS S_v b               - K n (C' a + b + T_v(a, b))         - beta_v
// with C = Phi' M Psi, T_u(a, b)_i = sum_jk (sum_free m Phi_i Phi_j Psi_k) a_j b_k, T_v likewise with Psi_i,
// beta = projections of b_u, b_v; S_u = Phi' S Phi, s_g = Phi' S g, S_v = Psi' S Psi (the geometry part,
// ReducedDiffusion). Time: the full model's scheme (backward Euler first, then variable-step BDF2, steps
// <= h_max, N ramping linearly over the slow step), chord Newton on the 2r unknowns with a dense LU
// kept across the substeps of a slow step (refreshed when the iterations contract slowly).
//
// Outputs are linear in (a, b): mechanics-element averages of C_NO / C_NO^b (what Eq. 25 maps to lambda_a)
// and the healthy-media means of C_NO and C_ROS ratios.
#include <vector>

#include <Eigen/Dense>

namespace vasotone {

// The geometry-dependent part (one configuration of the wall).
struct ReducedDiffusion {
  Eigen::MatrixXd S_u;  // r_u x r_u
  Eigen::MatrixXd S_v;  // r_v x r_v
  Eigen::VectorXd s_g;  // r_u
  // Linear combination sum_k w_k D_k (interpolation between tabulated configurations).
  static ReducedDiffusion combine(const std::vector<const ReducedDiffusion*>& parts, const std::vector<double>& w);
};

// The configuration-independent part of one wall (variant), built offline.
struct ReducedChemistryBasis {
  double D_no = 0, D_ros = 0, eta = 0, K_r = 0, K_n = 0;  // D in m^2/s; K_r = K_RNS C_ROS^b, K_n = K_RNS C_NO^b (1/s)
  Eigen::MatrixXd C;                 // r_u x r_v
  std::vector<double> T_u, T_v;      // [(i * r_u + j) * r_v + k], i over r_u (T_u) or r_v (T_v)
  Eigen::VectorXd beta_u, beta_v;    // r_u, r_v
  Eigen::MatrixXd element_no;        // n_el x r_u: mechanics-element averages of the NO modes (ratio units)
  Eigen::VectorXd element_no_lift;   // n_el: the same of g (times N - 1)
  Eigen::RowVectorXd media_no, media_ros;  // 1 x r_u, 1 x r_v: healthy-media means of the modes
  double media_no_lift = 0;               // the same of g
  int r_u() const { return static_cast<int>(C.rows()); }
  int r_v() const { return static_cast<int>(C.cols()); }
  void check() const;  // InputError if the sizes do not fit together
};

// Reduced state: the coefficients (a, b) and the BDF2 history within nothing else: every slow step starts
// with backward Euler, as the full model's does (its fields are set at the step start).
struct ReducedChemistryState {
  Eigen::VectorXd a, b;
  double no_ratio = 1.0;  // endothelial N the state belongs to (the lift's value)
};

struct ReducedStepReport {
  int steps = 0, newton_iterations = 0, factorizations = 0;
  double residual = 0;  // Newton residual (max abs, 1/s) at the iterate before the last step of the last solve
};

// The bilinear term t_i = sum_jk T[(i r_u + j) r_v + k] a_j b_k of one reduced tensor (r_out x r_u x r_v, the
// layout of ReducedChemistryBasis::T_u / T_v) and, where t_a and t_b are given, its derivatives
// t_a(i, j) = sum_k T[i, j, k] b_k and t_b(i, k) = sum_j T[i, j, k] a_j.
void reduced_bilinear_term(const std::vector<double>& T, int r_out, const Eigen::Ref<const Eigen::VectorXd>& a,
                           const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::VectorXd& t, Eigen::MatrixXd* t_a,
                           Eigen::MatrixXd* t_b);

class ReducedChemistry {
 public:
  explicit ReducedChemistry(const ReducedChemistryBasis& basis);  // kept by reference: must outlive this

  // Advance over dt with N ramping linearly from s.no_ratio to n_end, in steps <= h_max, diffusion d fixed.
  // SolverError if Newton fails after step halvings.
  ReducedStepReport advance(ReducedChemistryState& s, double n_end, double dt, double h_max,
                            const ReducedDiffusion& d) const;
  // Steady state at N (Newton from s).
  ReducedStepReport solve_steady(ReducedChemistryState& s, double N, const ReducedDiffusion& d) const;

  // Outputs at a state.
  Eigen::VectorXd element_no_ratio(const ReducedChemistryState& s) const;  // C_NO / C_NO^b per mechanics element
  double media_no_ratio(const ReducedChemistryState& s) const;
  double media_ros_ratio(const ReducedChemistryState& s) const;

 private:
  // Residual F(y) = y' + ... rearranged as ct y + hist - f(y, N) = 0 (ct = 0, hist = 0: steady), and its Jacobian.
  void residual(const Eigen::VectorXd& y, double N, double ct, const Eigen::VectorXd& hist, const ReducedDiffusion& d,
                Eigen::VectorXd& F, Eigen::MatrixXd* J) const;
  // One implicit substep (or the steady state) as a nonlinear problem with its chord Newton solver
  // (reduced_chemistry.cpp); its factorization is carried across the substeps of one advance().
  struct StepSolver;
  // Chord Newton from y (factorization computed first if there is none, refreshed on slow contraction); if a
  // carried factorization fails, once more from y with a fresh one. False if that fails too.
  bool newton(Eigen::VectorXd& y, StepSolver& s, ReducedStepReport& rep) const;
  bool chord(Eigen::VectorXd& y, StepSolver& s, ReducedStepReport& rep) const;
  const ReducedChemistryBasis& B_;
};

}  // namespace vasotone
