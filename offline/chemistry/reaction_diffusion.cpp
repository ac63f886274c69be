#include "offline/chemistry/reaction_diffusion.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <sstream>

#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <Eigen/UmfPackSupport>

#include "common/substeps.h"
#include "common/errors.h"
#include "common/polygon.h"
#include "common/stopwatch.h"
#include "offline/chemistry/error_oriented_newton.h"

namespace vasotone::offline {

ChemistryConstants ChemistryConstants::from(const Parameters& p) {
  const auto d = p.derived();
  ChemistryConstants c;
  c.D_no = p.chemistry.no_diffusivity;
  c.D_ros = p.chemistry.ros_diffusivity;
  c.eta = p.chemistry.no_decay_rate;
  c.K = p.chemistry.rns_rate;
  c.c_no_b = p.chemistry.no_basal_concentration;
  c.p_no_b = p.chemistry.no_basal_production;
  c.c_ros_b = d.ros_basal_concentration;   // Eq. 28 (or the printed preset)
  c.p_ros_b = d.ros_basal_production;
  c.epsilon = p.calcification.diffusivity_factor;
  c.lambda_z = p.geometry.axial_stretch;
  return c;
}

namespace {

using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Clock = std::chrono::steady_clock;

// Q1 on [-1, 1]^2, nodes counter-clockwise (-1,-1), (1,-1), (1,1), (-1,1); 2x2 Gauss, weights 1.
constexpr std::array<double, 4> kXi = {-1.0, 1.0, 1.0, -1.0};
constexpr std::array<double, 4> kEta = {-1.0, -1.0, 1.0, 1.0};

struct QuadPoint {
  Eigen::Matrix<double, 2, 4> G;  // dN_a / dX (reference configuration)
  Eigen::Vector4d N;
  double wdV = 0;                 // Gauss weight * det(dX/dxi)
};

// Position of entry (row, col) in a compressed column-major matrix (the pattern must hold it).
int find_entry(const SpMat& A, int row, int col) {
  const int* rows = A.innerIndexPtr();
  const int b = A.outerIndexPtr()[col], e = A.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(rows + b, rows + e, row);
  if (it == rows + e || *it != row) return -1;
  return static_cast<int>(it - rows);
}

}  // namespace

struct WallReactionDiffusion::Impl {
  Mesh mesh;
  ChemistryConstants c;
  ChemNewtonOptions options;
  int n = 0;  // nodes

  std::vector<std::array<QuadPoint, 4>> qp;  // per element
  std::vector<double> eps;                   // per element diffusivity factor
  Eigen::VectorXd m;                         // lumped reference mass
  Eigen::VectorXd b_no, b_ros;               // nodal basal imbalance of Eq. 22 (zero in healthy tissue)
  double rho = 0;                            // eta + K (n + r): fastest reaction rate, residual scale

  SpMat S;                                   // int Grad N_a . (eps K) Grad N_b dV0, K = I or J C^-1
  std::vector<std::array<int, 16>> el_pos;   // element (a, b) -> index into S values

  std::vector<char> dirichlet;               // per node
  std::vector<int> free_node;                // node -> free node index or -1
  std::vector<int> free_nodes;               // free node index -> node
  SpMat Jm;                                  // Jacobian on the free dofs (2 per free node: u, v)
  std::vector<int> pos_no, pos_ros;          // S entry -> Jm entry, -1 if a Dirichlet row/column
  std::vector<int> diag_no, diag_ros, pos_uv, pos_vu;  // per free node
  Eigen::VectorXd base_values;               // diffusion part of Jm's values (per configuration)
  // Sparse LU of the Newton matrix (pattern analysed once, numeric factorisation per refresh).
  ChemLinearSolver solver_kind = ChemLinearSolver::SparseLU;
  Eigen::SparseLU<SpMat, Eigen::COLAMDOrdering<int>> slu;
  Eigen::UmfPackLU<SpMat> umf;
  bool analysed = false;
  bool factor_valid = false;                 // lu holds a factorisation of the current operator
  double factor_ct = 0.0;                    // ... with this time coefficient

  std::vector<std::array<int, 2>> outer_edges;  // reference outer boundary, oriented counter-clockwise

  DirichletFn dirichlet_fn;
  ChemForcing forcing;
  Stats stats;

  Impl(const Mesh& mesh_in, const ChemistryConstants& c_in);
  // Set-up steps of the constructor, in this order.
  void init_reference_geometry();  // qp, eps, m, b_no, b_ros
  void init_stiffness_pattern();   // S, el_pos
  void init_free_dofs();           // dirichlet, free_node(s), Jm and its position maps
  void init_outer_edges();         // outer_edges
  void assemble_diffusion(const Eigen::Matrix2Xd* x);
  void apply_dirichlet(ChemFields& y, double t) const;
  // Residual (per node, 2 x n, Dirichlet nodes zero) of m (ct y + hist) + D S y + reactions - forcing.
  void residual(const ChemFields& y, double ct, const ChemFields* hist, double t, Eigen::Matrix2Xd& r);
  double scaled_norm(const Eigen::Matrix2Xd& r) const;
  void jacobian(const ChemFields& y, double ct);
  // Newton on the implicit equations; false if not converged (y then holds the last iterate).
  bool newton(ChemFields& y, double ct, const ChemFields* hist, double t, ChemSolveReport& rep);
  struct Problem;  // newton's equations as a nonlinear:: problem on the free dofs
  bool factorize_at(const ChemFields& y, double ct);  // Newton matrix at y, numeric LU
  // One BDF2 (or BE) step; false if Newton failed (s unchanged).
  bool try_step(ChemTransient& s, double h, ChemSolveReport& rep);
  bool step_with_cuts(ChemTransient& s, double h, ChemSolveReport& rep, int depth);
};

WallReactionDiffusion::Impl::Impl(const Mesh& mesh_in, const ChemistryConstants& c_in) : mesh(mesh_in), c(c_in) {
  n = mesh.num_nodes();
  const int ne = mesh.num_elements();
  if (n == 0 || ne == 0) throw InputError("chemistry: empty mesh");
  if (static_cast<int>(mesh.tissue.size()) != ne) throw InputError("chemistry: mesh.tissue must have one tag per element");
  if (mesh.intima_nodes.empty()) throw InputError("chemistry: mesh has no intima nodes (Dirichlet boundary of Eq. 23a)");
  rho = c.eta + c.K * (c.c_no_b + c.c_ros_b);
  init_reference_geometry();
  init_stiffness_pattern();
  init_free_dofs();
  init_outer_edges();
  dirichlet_fn = [](int, double) { return Eigen::Vector2d::Zero(); };
  assemble_diffusion(nullptr);
}

// Reference geometry at the Gauss points.
void WallReactionDiffusion::Impl::init_reference_geometry() {
  const int ne = mesh.num_elements();
  qp.resize(ne);
  eps.resize(ne);
  m = Eigen::VectorXd::Zero(n);
  b_no = Eigen::VectorXd::Zero(n);
  b_ros = Eigen::VectorXd::Zero(n);
  // Basal imbalance per unit mass of Eq. 22 (after division by C^b): healthy tissue has the basal
  // production, calcified none (docs/model.md §2). Computed once so that the healthy value is the round-off
  // of Eq. 28 and nothing else.
  const double imb_no_healthy = c.eta + c.K * c.c_ros_b - c.p_no_b / c.c_no_b;
  const double imb_ros_healthy = c.K * c.c_no_b - c.p_ros_b / c.c_ros_b;
  const double imb_no_calc = c.eta + c.K * c.c_ros_b;
  const double imb_ros_calc = c.K * c.c_no_b;
  const double g = 1.0 / std::sqrt(3.0);
  for (int e = 0; e < ne; ++e) {
    const bool calc = mesh.tissue[e] == Tissue::Calcified;
    eps[e] = calc ? c.epsilon : 1.0;
    Eigen::Matrix<double, 2, 4> Xe;
    for (int a = 0; a < 4; ++a) Xe.col(a) = mesh.nodes.col(mesh.elements(a, e));
    for (int q = 0; q < 4; ++q) {
      const double xi = g * kXi[q], et = g * kEta[q];
      Eigen::Matrix<double, 2, 4> dN;
      Eigen::Vector4d N;
      for (int a = 0; a < 4; ++a) {
        N[a] = 0.25 * (1 + kXi[a] * xi) * (1 + kEta[a] * et);
        dN(0, a) = 0.25 * kXi[a] * (1 + kEta[a] * et);
        dN(1, a) = 0.25 * kEta[a] * (1 + kXi[a] * xi);
      }
      const Eigen::Matrix2d Jac = Xe * dN.transpose();  // dX/dxi
      const double det = Jac.determinant();
      if (!(det > 0)) {
        std::ostringstream os;
        os << "chemistry: reference element " << e << " has det(dX/dxi) = " << det
           << " at a Gauss point (node order must be counter-clockwise)";
        throw InputError(os.str());
      }
      QuadPoint& p = qp[e][q];
      p.G = Jac.transpose().inverse() * dN;
      p.N = N;
      p.wdV = det;  // weight 1
      for (int a = 0; a < 4; ++a) {
        const int A = mesh.elements(a, e);
        const double mass = p.wdV * N[a];
        m[A] += mass;
        b_no[A] += mass * (calc ? imb_no_calc : imb_no_healthy);
        b_ros[A] += mass * (calc ? imb_ros_calc : imb_ros_healthy);
      }
    }
  }
}

// Pattern of S and the element scatter map (analysed once).
void WallReactionDiffusion::Impl::init_stiffness_pattern() {
  const int ne = mesh.num_elements();
  std::vector<Eigen::Triplet<double, int>> t;
  t.reserve(16 * ne);
  for (int e = 0; e < ne; ++e)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) t.emplace_back(mesh.elements(a, e), mesh.elements(b, e), 0.0);
  S.resize(n, n);
  S.setFromTriplets(t.begin(), t.end());
  S.makeCompressed();
  el_pos.resize(ne);
  for (int e = 0; e < ne; ++e)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) el_pos[e][4 * a + b] = find_entry(S, mesh.elements(a, e), mesh.elements(b, e));
}

// Dirichlet nodes (Eq. 23a) and the free-dof Jacobian pattern.
void WallReactionDiffusion::Impl::init_free_dofs() {
  dirichlet.assign(n, 0);
  for (int a : mesh.intima_nodes) {
    if (a < 0 || a >= n) throw InputError("chemistry: intima node index out of range");
    dirichlet[a] = 1;
  }
  free_node.assign(n, -1);
  for (int a = 0; a < n; ++a)
    if (!dirichlet[a]) {
      free_node[a] = static_cast<int>(free_nodes.size());
      free_nodes.push_back(a);
    }
  const int nf = static_cast<int>(free_nodes.size());
  if (nf == 0) throw InputError("chemistry: every node is on the intima; nothing to solve");
  {
    std::vector<Eigen::Triplet<double, int>> t;
    t.reserve(2 * S.nonZeros() + 2 * nf);
    for (int col = 0; col < n; ++col)
      for (SpMat::InnerIterator it(S, col); it; ++it) {
        const int fa = free_node[it.row()], fb = free_node[col];
        if (fa < 0 || fb < 0) continue;
        t.emplace_back(2 * fa, 2 * fb, 0.0);
        t.emplace_back(2 * fa + 1, 2 * fb + 1, 0.0);
      }
    for (int k = 0; k < nf; ++k) {
      t.emplace_back(2 * k, 2 * k + 1, 0.0);
      t.emplace_back(2 * k + 1, 2 * k, 0.0);
    }
    Jm.resize(2 * nf, 2 * nf);
    Jm.setFromTriplets(t.begin(), t.end());
    Jm.makeCompressed();
    pos_no.assign(S.nonZeros(), -1);
    pos_ros.assign(S.nonZeros(), -1);
    for (int col = 0; col < n; ++col)
      for (int k = S.outerIndexPtr()[col]; k < S.outerIndexPtr()[col + 1]; ++k) {
        const int fa = free_node[S.innerIndexPtr()[k]], fb = free_node[col];
        if (fa < 0 || fb < 0) continue;
        pos_no[k] = find_entry(Jm, 2 * fa, 2 * fb);
        pos_ros[k] = find_entry(Jm, 2 * fa + 1, 2 * fb + 1);
      }
    diag_no.resize(nf);
    diag_ros.resize(nf);
    pos_uv.resize(nf);
    pos_vu.resize(nf);
    for (int k = 0; k < nf; ++k) {
      diag_no[k] = find_entry(Jm, 2 * k, 2 * k);
      diag_ros[k] = find_entry(Jm, 2 * k + 1, 2 * k + 1);
      pos_uv[k] = find_entry(Jm, 2 * k, 2 * k + 1);
      pos_vu[k] = find_entry(Jm, 2 * k + 1, 2 * k);
    }
  }
}

// Outer boundary edges (zero flux, Eq. 23b; the verification flux hook integrates over them).
void WallReactionDiffusion::Impl::init_outer_edges() {
  const auto& ob = mesh.outer_nodes;
  if (ob.size() >= 3) {
    const double area2 = 2 * signed_area(mesh.nodes, ob);  // > 0: the outer polygon runs counter-clockwise
    for (std::size_t k = 0; k < ob.size(); ++k) {
      const int a = ob[k], b = ob[(k + 1) % ob.size()];
      outer_edges.push_back(area2 > 0 ? std::array<int, 2>{a, b} : std::array<int, 2>{b, a});
    }
  }
}

void WallReactionDiffusion::Impl::assemble_diffusion(const Eigen::Matrix2Xd* x) {
  const auto t0 = Clock::now();
  if (x && (x->cols() != n)) throw InputError("chemistry: current nodes must be 2 x n_nodes");
  double* val = S.valuePtr();
  std::fill(val, val + S.nonZeros(), 0.0);
  const int ne = mesh.num_elements();
  Eigen::Matrix<double, 2, 4> xe;
  Eigen::Matrix4d Ke;
  for (int e = 0; e < ne; ++e) {
    if (x)
      for (int a = 0; a < 4; ++a) xe.col(a) = x->col(mesh.elements(a, e));
    Ke.setZero();
    for (int q = 0; q < 4; ++q) {
      const QuadPoint& p = qp[e][q];
      Eigen::Matrix2d K = Eigen::Matrix2d::Identity();
      if (x) {
        // Eq. 22: K = J C^{-1}, F = diag(F2D, lambda_z), so J = lambda_z det F2D and the in-plane
        // block of C^{-1} is (F2D^T F2D)^{-1}.
        const Eigen::Matrix2d F = xe * p.G.transpose();
        const double detF = F.determinant();
        if (!(detF > 0)) {
          std::ostringstream os;
          os << "chemistry: element " << e << " is inverted in the current configuration (det F2D = " << detF
             << " at Gauss point " << q << ")";
          throw SolverError(os.str());
        }
        K = (c.lambda_z * detF) * (F.transpose() * F).inverse();
      }
      Ke.noalias() += (p.wdV * eps[e]) * (p.G.transpose() * K * p.G);
    }
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) val[el_pos[e][4 * a + b]] += Ke(a, b);
  }
  // Diffusion part of the Jacobian on the free dofs.
  base_values = Eigen::VectorXd::Zero(Jm.nonZeros());
  for (int k = 0; k < S.nonZeros(); ++k) {
    if (pos_no[k] < 0) continue;
    base_values[pos_no[k]] += c.D_no * val[k];
    base_values[pos_ros[k]] += c.D_ros * val[k];
  }
  // The factorisation of the previous configuration is kept: modified Newton uses it while it contracts
  // (a new configuration of the same wall differs little), the monotonicity test refreshes it otherwise.
  stats.assembly_seconds += seconds_since(t0);
}

void WallReactionDiffusion::Impl::apply_dirichlet(ChemFields& y, double t) const {
  for (int a : mesh.intima_nodes) {
    const Eigen::Vector2d d = dirichlet_fn(a, t);
    y.u[a] = d[0];
    y.v[a] = d[1];
  }
}

void WallReactionDiffusion::Impl::residual(const ChemFields& y, double ct, const ChemFields* hist, double t,
                                           Eigen::Matrix2Xd& r) {
  const auto t0 = Clock::now();
  ++stats.residual_evaluations;
  r.resize(2, n);
  const Eigen::VectorXd Su = S * y.u;
  const Eigen::VectorXd Sv = S * y.v;
  const double Kr = c.K * c.c_ros_b, Kn = c.K * c.c_no_b;
  for (int a = 0; a < n; ++a) {
    if (dirichlet[a]) {
      r(0, a) = r(1, a) = 0.0;
      continue;
    }
    const double u = y.u[a], v = y.v[a], w = u + v + u * v;
    double ru = c.D_no * Su[a] + m[a] * (c.eta * u + Kr * w) + b_no[a];
    double rv = c.D_ros * Sv[a] + m[a] * (Kn * w) + b_ros[a];
    if (ct != 0.0 || hist) {
      ru += m[a] * (ct * u + (hist ? hist->u[a] : 0.0));
      rv += m[a] * (ct * v + (hist ? hist->v[a] : 0.0));
    }
    if (forcing.source) {
      const Eigen::Vector2d q = forcing.source(mesh.nodes.col(a), t);
      ru -= m[a] * q[0];
      rv -= m[a] * q[1];
    }
    r(0, a) = ru;
    r(1, a) = rv;
  }
  if (forcing.outer_flux) {
    // Natural boundary term: - int_Sigma_A (K Grad C . N) w dS with 2-point Gauss on each edge.
    const double g = 0.5 / std::sqrt(3.0);
    for (const auto& ed : outer_edges) {
      const Eigen::Vector2d Xa = mesh.nodes.col(ed[0]), Xb = mesh.nodes.col(ed[1]);
      const Eigen::Vector2d d = Xb - Xa;
      const double len = d.norm();
      const Eigen::Vector2d N(d.y() / len, -d.x() / len);  // outward for a counter-clockwise loop
      for (double s : {0.5 - g, 0.5 + g}) {
        const Eigen::Vector2d flux = forcing.outer_flux(Xa + s * d, N, t) * (0.5 * len);
        const double Na = 1.0 - s, Nb = s;
        if (!dirichlet[ed[0]]) r.col(ed[0]) -= Na * flux;
        if (!dirichlet[ed[1]]) r.col(ed[1]) -= Nb * flux;
      }
    }
  }
  stats.assembly_seconds += seconds_since(t0);
}

double WallReactionDiffusion::Impl::scaled_norm(const Eigen::Matrix2Xd& r) const {
  double nrm = 0;
  for (int a = 0; a < n; ++a) nrm = std::max(nrm, r.col(a).cwiseAbs().maxCoeff() / (m[a] * rho));
  return nrm;
}

void WallReactionDiffusion::Impl::jacobian(const ChemFields& y, double ct) {
  const auto t0 = Clock::now();
  double* val = Jm.valuePtr();
  std::copy(base_values.data(), base_values.data() + base_values.size(), val);
  const double Kr = c.K * c.c_ros_b, Kn = c.K * c.c_no_b;
  const int nf = static_cast<int>(free_nodes.size());
  for (int k = 0; k < nf; ++k) {
    const int a = free_nodes[k];
    const double u = y.u[a], v = y.v[a], ma = m[a];
    val[diag_no[k]] += ma * (ct + c.eta + Kr * (1 + v));
    val[pos_uv[k]] += ma * Kr * (1 + u);
    val[pos_vu[k]] += ma * Kn * (1 + v);
    val[diag_ros[k]] += ma * (ct + Kn * (1 + u));
  }
  stats.assembly_seconds += seconds_since(t0);
}

bool WallReactionDiffusion::Impl::factorize_at(const ChemFields& y, double ct) {
  jacobian(y, ct);
  const auto t0 = Clock::now();
  if (!analysed || solver_kind != options.linear_solver) {
    solver_kind = options.linear_solver;
    if (solver_kind == ChemLinearSolver::SparseLU)
      slu.analyzePattern(Jm);
    else
      umf.analyzePattern(Jm);
    analysed = true;
  }
  bool ok;
  if (solver_kind == ChemLinearSolver::SparseLU) {
    slu.factorize(Jm);
    ok = slu.info() == Eigen::Success;
  } else {
    umf.factorize(Jm);
    ok = umf.info() == Eigen::Success;
  }
  ++stats.factorizations;
  stats.factor_seconds += seconds_since(t0);
  factor_valid = ok;
  factor_ct = ct;
  return factor_valid;
}

// The implicit equations of one solve (steady: ct = 0, hist = null; a BDF2/BE step: ct = a0/h, hist) as a
// nonlinear:: problem on the free dofs x = (u, v) of each free node, interleaved: the residual of the free rows,
// its scaled norm, the Newton matrix factorised at x, the correction -J^-1 F, the max-norm of increments
// (dimensionless ratios C / C^b), and the admissibility floor.
struct WallReactionDiffusion::Impl::Problem {
  Impl& I;
  double ct;
  const ChemFields* hist;
  double t;
  ChemFields y;  // x on the free nodes, the Dirichlet values elsewhere
  Eigen::Matrix2Xd r;
  Eigen::VectorXd rhs;

  void set_fields(const nonlinear::Vector& x) {
    for (int k = 0; k < static_cast<int>(I.free_nodes.size()); ++k) {
      const int a = I.free_nodes[k];
      y.u[a] = x[2 * k];
      y.v[a] = x[2 * k + 1];
    }
  }
  bool residual(const nonlinear::Vector& x, nonlinear::Vector& F) {
    set_fields(x);
    I.residual(y, ct, hist, t, r);
    F.resize(2 * static_cast<Eigen::Index>(I.free_nodes.size()));
    for (int k = 0; k < static_cast<int>(I.free_nodes.size()); ++k) {
      F[2 * k] = r(0, I.free_nodes[k]);
      F[2 * k + 1] = r(1, I.free_nodes[k]);
    }
    return true;
  }
  // max over free nodes of |r| / (m rho) (scaled_norm; the Dirichlet rows are zero).
  double residual_norm(const nonlinear::Vector& F) const {
    double nrm = 0;
    for (int k = 0; k < static_cast<int>(I.free_nodes.size()); ++k) {
      const int a = I.free_nodes[k];
      nrm = std::max(nrm, F.segment<2>(2 * k).cwiseAbs().maxCoeff() / (I.m[a] * I.rho));
    }
    return nrm;
  }
  bool update_jacobian(const nonlinear::Vector& x) {
    set_fields(x);
    return I.factorize_at(y, ct);
  }
  bool holds_factorization() const { return I.factor_valid && I.factor_ct == ct; }
  void solve(const nonlinear::Vector& F, nonlinear::Vector& dx) {
    rhs = -F;
    const auto t0 = Clock::now();
    dx = I.solver_kind == ChemLinearSolver::SparseLU ? Eigen::VectorXd(I.slu.solve(rhs))
                                                     : Eigen::VectorXd(I.umf.solve(rhs));
    I.stats.solve_seconds += seconds_since(t0);
  }
  double norm(const nonlinear::Vector& v) const { return v.cwiseAbs().maxCoeff(); }
  // Keep concentrations admissible: a step may not take a node that is above the floor
  // -1 - admissible_undershoot (C >= -undershoot C^b) below it. The bilinear reaction has spurious
  // roots with negative concentrations (e.g. ROS < 0 where NO ~ 0 in a calcification); this keeps
  // the iteration in the physical region without touching the quadratic convergence near the root.
  double max_admissible_step(const nonlinear::Vector& x, const nonlinear::Vector& dx) const {
    return nonlinear::AdmissibilityFloor{-1.0 - I.options.admissible_undershoot, 0.9}.max_step(x, dx);
  }
};

bool WallReactionDiffusion::Impl::newton(ChemFields& y, double ct, const ChemFields* hist, double t,
                                         ChemSolveReport& rep) {
  // Error-oriented damped Newton (Deuflhard's natural monotonicity test): a step y + alpha delta is
  // accepted when the simplified correction delta_bar = -J^-1 F(y + alpha delta), computed with the same
  // factorisation, satisfies |delta_bar| <= (1 - alpha/4) |delta|. Increments are dimensionless ratios,
  // so this is scale-free; a residual merit function is not: the diffusion-driven mismatch after a
  // Dirichlet jump is ~1e-3 of the 48/s reaction scale, while the first full Newton step leaves a
  // quadratic uv remainder ~0.1 that a residual line search wrongly refuses.
  // The factorisation is reused (modified Newton) across iterations, steps and solves while
  // theta = |delta_bar| / |delta| <= refactor_contraction; otherwise it is refreshed at the iterate
  // (nonlinear::ErrorOrientedNewton with ContractionChord, AposterioriIncrement, AdmissibilityFloor).
  apply_dirichlet(y, t);
  const int nf = static_cast<int>(free_nodes.size());
  Problem P{*this, ct, hist, t, y, {}, Eigen::VectorXd(2 * nf)};
  nonlinear::Vector x(2 * nf);
  for (int k = 0; k < nf; ++k) {
    x[2 * k] = y.u[free_nodes[k]];
    x[2 * k + 1] = y.v[free_nodes[k]];
  }
  nonlinear::ErrorOrientedNewton<> solver(
      {options.max_iterations}, nonlinear::DeuflhardMonotonicity(std::ldexp(1.0, -options.max_line_search)),
      {options.reuse_factorization, options.refactor_contraction},
      {options.residual_tolerance, options.increment_tolerance});
  const nonlinear::Result res = solver.solve(P, x);
  P.set_fields(x);
  std::swap(y.u, P.y.u);
  std::swap(y.v, P.y.v);
  rep.iterations += res.iterations;
  rep.residual = res.residual;
  rep.increment = res.increment;
  return res.converged();
}

WallReactionDiffusion::WallReactionDiffusion(const Mesh& mesh, const ChemistryConstants& c)
    : impl_(std::make_unique<Impl>(mesh, c)) {}
WallReactionDiffusion::~WallReactionDiffusion() = default;

const Mesh& WallReactionDiffusion::mesh() const { return impl_->mesh; }
const ChemistryConstants& WallReactionDiffusion::constants() const { return impl_->c; }
ChemNewtonOptions& WallReactionDiffusion::newton_options() { return impl_->options; }
void WallReactionDiffusion::use_reference_configuration() { impl_->assemble_diffusion(nullptr); }
void WallReactionDiffusion::use_current_configuration(const Eigen::Matrix2Xd& x) { impl_->assemble_diffusion(&x); }
void WallReactionDiffusion::drop_factorization() { impl_->factor_valid = false; }
void WallReactionDiffusion::set_dirichlet(DirichletFn f) { impl_->dirichlet_fn = std::move(f); }
void WallReactionDiffusion::set_forcing(ChemForcing f) { impl_->forcing = std::move(f); }
const Eigen::VectorXd& WallReactionDiffusion::lumped_mass() const { return impl_->m; }
bool WallReactionDiffusion::is_dirichlet(int node) const { return impl_->dirichlet.at(node) != 0; }
const Eigen::SparseMatrix<double>& WallReactionDiffusion::diffusion_stiffness() const { return impl_->S; }
const Eigen::VectorXd& WallReactionDiffusion::basal_imbalance_no() const { return impl_->b_no; }
const Eigen::VectorXd& WallReactionDiffusion::basal_imbalance_ros() const { return impl_->b_ros; }
const WallReactionDiffusion::Stats& WallReactionDiffusion::stats() const { return impl_->stats; }
void WallReactionDiffusion::reset_stats() { impl_->stats = Stats{}; }

Eigen::VectorXd WallReactionDiffusion::steady_residual(const ChemFields& y, double t) {
  Eigen::Matrix2Xd r;
  impl_->residual(y, 0.0, nullptr, t, r);
  Eigen::VectorXd out(2 * impl_->n);
  for (int a = 0; a < impl_->n; ++a) {
    const double s = impl_->m[a] * impl_->rho;
    out[2 * a] = r(0, a) / s;
    out[2 * a + 1] = r(1, a) / s;
  }
  return out;
}

Eigen::MatrixXd WallReactionDiffusion::steady_jacobian_dense(const ChemFields& y) {
  Impl& I = *impl_;
  I.jacobian(y, 0.0);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(2 * I.n, 2 * I.n);
  for (int col = 0; col < I.Jm.outerSize(); ++col)
    for (SpMat::InnerIterator it(I.Jm, col); it; ++it) {
      const int a = I.free_nodes[it.row() / 2], b = I.free_nodes[col / 2];
      out(2 * a + it.row() % 2, 2 * b + col % 2) = it.value() / (I.m[a] * I.rho);
    }
  return out;
}

ChemSolveReport WallReactionDiffusion::solve_steady(ChemFields& y, double t) {
  Impl& I = *impl_;
  if (y.u.size() != I.n || y.v.size() != I.n) throw InputError("chemistry: initial fields must have one value per node");
  ChemSolveReport rep;
  ChemFields y0 = y;
  const double floor = -1.0 - I.options.admissible_undershoot;
  auto admissible = [floor](const ChemFields& f) { return f.u.minCoeff() >= floor && f.v.minCoeff() >= floor; };
  if (I.newton(y, 0.0, nullptr, t, rep) && admissible(y)) return rep;
  rep = ChemSolveReport{};
  // Pseudo-transient continuation from the initial state: backward Euler on the steady problem (time
  // frozen at t) with steps growing from a fraction of the fastest reaction time, then Newton again.
  y = y0;
  double h = 0.1 / I.rho;
  ChemFields hist = y;
  for (int k = 0; k < 200; ++k) {
    ChemSolveReport srep;
    ChemFields trial = y;
    hist.u = -y.u / h;
    hist.v = -y.v / h;
    if (!I.newton(trial, 1.0 / h, &hist, t, srep)) {
      h *= 0.25;
      if (h < 1e-6 / I.rho) break;
      continue;
    }
    y = trial;
    rep.iterations += srep.iterations;
    ++rep.pseudo_transient_steps;
    h *= 4.0;
    if (h > 1e8) {
      ChemSolveReport frep;
      const bool ok = I.newton(y, 0.0, nullptr, t, frep);
      rep.iterations += frep.iterations;
      rep.residual = frep.residual;
      rep.increment = frep.increment;
      if (ok) return rep;
      break;
    }
  }
  std::ostringstream os;
  os << "chemistry: steady NO/ROS solve did not converge (Newton and pseudo-transient continuation), scaled "
        "residual "
     << rep.residual;
  throw SolverError(os.str());
}

bool WallReactionDiffusion::Impl::try_step(ChemTransient& s, double h, ChemSolveReport& rep) {
  Impl& I = *this;
  double a0, a1, a2 = 0.0;
  if (s.steps == 0) {
    a0 = 1.0;
    a1 = -1.0;
  } else {
    // Variable-step BDF2, omega = h_n / h_{n-1}:
    // (1+2w)/(1+w) y_{n+1} - (1+w) y_n + w^2/(1+w) y_{n-1} = h f(y_{n+1}).
    const double w = h / s.h_prev;
    a0 = (1 + 2 * w) / (1 + w);
    a1 = -(1 + w);
    a2 = w * w / (1 + w);
  }
  ChemFields hist;
  hist.u = (a1 * s.y.u + (a2 != 0.0 ? (a2 * s.y_prev.u).eval() : Eigen::VectorXd::Zero(I.n))) / h;
  hist.v = (a1 * s.y.v + (a2 != 0.0 ? (a2 * s.y_prev.v).eval() : Eigen::VectorXd::Zero(I.n))) / h;
  // Newton start: quadratic (or, after one step, linear) extrapolation of the last levels to t + h.
  ChemFields y = s.y;
  if (s.steps > 1) {
    const double t2 = 0.0, t1 = -s.h_prev, t0 = -s.h_prev - s.h_prev2, t = h;
    const double L0 = (t - t1) * (t - t2) / ((t0 - t1) * (t0 - t2));
    const double L1 = (t - t0) * (t - t2) / ((t1 - t0) * (t1 - t2));
    const double L2 = (t - t0) * (t - t1) / ((t2 - t0) * (t2 - t1));
    y.u = L0 * s.y_prev2.u + L1 * s.y_prev.u + L2 * s.y.u;
    y.v = L0 * s.y_prev2.v + L1 * s.y_prev.v + L2 * s.y.v;
  } else if (s.steps > 0) {
    const double w = h / s.h_prev;
    y.u += w * (s.y.u - s.y_prev.u);
    y.v += w * (s.y.v - s.y_prev.v);
  }
  ChemSolveReport r;
  if (!I.newton(y, a0 / h, &hist, s.t + h, r)) return false;
  rep.iterations += r.iterations;
  rep.residual = r.residual;
  rep.increment = r.increment;
  s.y_prev2 = std::move(s.y_prev);
  s.y_prev = std::move(s.y);
  s.y = std::move(y);
  s.h_prev2 = s.h_prev;
  s.h_prev = h;
  s.t += h;
  ++s.steps;
  return true;
}

bool WallReactionDiffusion::Impl::step_with_cuts(ChemTransient& s, double h, ChemSolveReport& rep, int depth) {
  if (try_step(s, h, rep)) return true;
  if (depth >= 6) return false;
  return step_with_cuts(s, 0.5 * h, rep, depth + 1) && step_with_cuts(s, 0.5 * h, rep, depth + 1);
}

ChemSolveReport WallReactionDiffusion::step(ChemTransient& s, double h) {
  Impl& I = *impl_;
  if (!(h > 0)) throw InputError("chemistry: time step must be > 0");
  if (s.y.u.size() != I.n || s.y.v.size() != I.n) throw InputError("chemistry: transient fields must have one value per node");
  ChemSolveReport rep;
  const double t0 = s.t;
  if (!I.step_with_cuts(s, h, rep, 0)) {
    std::ostringstream os;
    os << "chemistry: transient step from t = " << t0 << " s (h = " << h
       << " s) failed even after 6 halvings; scaled residual " << rep.residual;
    throw SolverError(os.str());
  }
  return rep;
}

ChemSolveReport WallReactionDiffusion::advance(ChemTransient& s, double t_end, double h_max) {
  if (!(h_max > 0)) throw InputError("chemistry: time step must be > 0");
  ChemSolveReport total;
  const double span = t_end - s.t;
  if (span <= 1e-12 * std::max(1.0, std::abs(t_end))) return total;
  const int nsteps = substep_count(span, h_max, "chemistry (chemistry.time_step_s)");
  const double h = span / nsteps;
  for (int k = 0; k < nsteps; ++k) {
    const ChemSolveReport r = step(s, h);
    total.iterations += r.iterations;
    total.residual = r.residual;
    total.increment = r.increment;
  }
  s.t = t_end;  // remove the round-off of the summed steps
  return total;
}

Eigen::VectorXd WallReactionDiffusion::element_average(const Eigen::VectorXd& f) const {
  const Impl& I = *impl_;
  if (f.size() != I.n) throw InputError("chemistry: element_average needs one value per node");
  const int ne = I.mesh.num_elements();
  Eigen::VectorXd out(ne);
  for (int e = 0; e < ne; ++e) {
    Eigen::Vector4d fe;
    for (int a = 0; a < 4; ++a) fe[a] = f[I.mesh.elements(a, e)];
    double s = 0, vol = 0;
    for (const auto& p : I.qp[e]) {
      s += p.wdV * p.N.dot(fe);
      vol += p.wdV;
    }
    out[e] = s / vol;
  }
  return out;
}

}  // namespace vasotone::offline
