#include "offline/fe/cross_section_model.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <Eigen/Sparse>
#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>

#include "common/errors.h"
#include "common/newton.h"
#include "common/sparse_direct.h"
#include "common/stopwatch.h"
#include "common/tone_maps.h"
#include "offline/fe/element.h"
#include "offline/fe/q1.h"

namespace vasotone::offline {

namespace {
using Clock = std::chrono::steady_clock;

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}
}  // namespace

std::vector<InelasticState> element_state_from_active_stretch(const Parameters& p, const Mesh& mesh,
                                                              const std::vector<double>& lambda_a) {
  if (static_cast<int>(lambda_a.size()) != mesh.num_elements())
    throw InputError("element_state_from_active_stretch: " + std::to_string(lambda_a.size()) +
                     " values for " + std::to_string(mesh.num_elements()) + " elements");
  std::vector<InelasticState> s(lambda_a.size());
  for (int e = 0; e < mesh.num_elements(); ++e) {
    if (mesh.tissue[e] != Tissue::Media || !p.media.smc) continue;  // (1, 1): no SMC here
    if (!(lambda_a[e] > 0.0)) throw InputError("element_state_from_active_stretch: lambda_a must be > 0");
    s[e].lambda_a = lambda_a[e];
    s[e].lambda_s = collagen_inelastic_stretch(p.tone.xi_c, lambda_a[e]);  // Eq. 26
  }
  return s;
}

std::vector<InelasticState> uniform_active_state(const Parameters& p, const Mesh& mesh, double lambda_a) {
  return element_state_from_active_stretch(p, mesh, std::vector<double>(mesh.num_elements(), lambda_a));
}

namespace {
// One factorization of the Newton matrix on the sparse-direct wrapper (common/sparse_direct.h: symbolic
// analysis once per pattern, info() checked). The tangent is symmetric (hyperelastic elements; the follower
// pressure is conservative on the closed intima loop, tests/offline/fe). CHOLMOD's simplicial LDL^T is used whenever it
// proves the matrix positive definite (all pivots D_kk > 0, i.e. a finite log-determinant); otherwise (an unstable
// iterate) UMFPACK's LU. With accept_indefinite (the warm starts only, never solve()), an LDL^T with negative but
// nonzero pivots is used as it is (CHOLMOD's LDL^T fails only on a zero pivot): the Newton step is the same, every
// solution still has to pass the residual test, and a failed warm solve falls back to solve()'s path. An
// UMFPACK LU costs about seven LDL^T factorizations here.
struct TangentFactor {
  using Matrix = Eigen::SparseMatrix<double>;
  nonlinear::SparseDirect<Eigen::CholmodSimplicialLDLT<Matrix, Eigen::Lower>> ldlt;
  nonlinear::SparseDirect<Eigen::UmfPackLU<Matrix>> lu;
  bool use_lu = false;
  bool accept_indefinite = false;
  // The tangent is structurally symmetric (and numerically symmetric): AMD on A + A^T with diagonal
  // pivoting preference is several times faster than UMFPACK's default unsymmetric COLAMD strategy here.
  TangentFactor() { lu.solver().umfpackControl()(UMFPACK_STRATEGY) = UMFPACK_STRATEGY_SYMMETRIC; }
  // False if the LU is singular; lu_fallback says the LDL^T was tried and found the matrix indefinite.
  bool factorize(const Matrix& K, bool cholesky, bool& lu_fallback) {
    use_lu = !cholesky;
    lu_fallback = false;
    if (!use_lu) {
      const bool ok = ldlt.factorize(K);
      use_lu = !ok || (!accept_indefinite && !std::isfinite(ldlt.solver().logDeterminant()));
      lu_fallback = use_lu;
    }
    return use_lu ? lu.factorize(K) : true;
  }
  // A solve that fails (no valid factorization) gives a NaN step, which the Newton reports as singular.
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) {
    Eigen::VectorXd x;
    const bool ok = use_lu ? lu.solve(rhs, x) : ldlt.solve(rhs, x);
    if (!ok) x.setConstant(rhs.size(), std::numeric_limits<double>::quiet_NaN());
    return x;
  }
};
}  // namespace

// A warm start: a converged solution and its own factorization objects.
struct CrossSectionModel::WarmStart::Data {
  const void* owner = nullptr;  // the Impl it was stored from (same mesh, same sparsity pattern)
  Eigen::VectorXd u, pe;
  TangentFactor factor;
  bool factored = false;
  Data() { factor.accept_indefinite = true; }
};

CrossSectionModel::WarmStart::WarmStart() = default;
CrossSectionModel::WarmStart::~WarmStart() = default;
CrossSectionModel::WarmStart::WarmStart(WarmStart&&) noexcept = default;
CrossSectionModel::WarmStart& CrossSectionModel::WarmStart::operator=(WarmStart&&) noexcept = default;
bool CrossSectionModel::WarmStart::valid() const { return d_ && d_->owner; }
void CrossSectionModel::WarmStart::clear() { d_.reset(); }

struct CrossSectionModel::Impl {
  Parameters params;
  Mesh mesh;
  TissueLaws laws;
  double lambda_z = 1.0;
  int n_dofs = 0;
  std::vector<ElementGeometry> geo;
  std::vector<double> kappa;                 // per element
  std::vector<const Material*> law;          // per element
  std::vector<std::array<int, 2>> edges;     // intima edges (counter-clockwise)
  std::array<int, 3> fixed{};                // constrained dofs
  std::vector<char> is_fixed;
  double force_scale = 1.0;                  // ||f_ext|| of 1 kPa on the reference intima, N/m
  double length_scale = 1.0;                 // mean inner radius, m
  double merit_weight = 1e-4;                // mu / kappa of the media (line-search merit: MixedProblem)

  // Sparse tangent with a fixed pattern; scatter maps into its value array (-1: constrained, skipped).
  Eigen::SparseMatrix<double> K;
  std::vector<int> element_map;  // 64 per element, row-major (local row, local col)
  std::vector<int> edge_map;     // 16 per edge
  std::vector<int> fixed_diag;   // value index of the constrained diagonals
  // Linear solver of solve() (see TangentFactor); solve_warm() uses the warm start's own.
  TangentFactor factor;

  // Last converged solution: u, lumen pressure, lambda_z used, state.
  Eigen::VectorXd u;
  Eigen::VectorXd pe;                        // element pressures (mixed unknowns; = kappa (Jbar - 1) at convergence)
  std::vector<Vec8> G;                       // scratch of assemble(): element volume gradients
  Eigen::VectorXd mismatch;                  // scratch of assemble(): kappa (Jbar - 1) - p_e
  double pressure = 0.0;
  double lz_current = 1.0;
  std::vector<InelasticState> state;
  bool solved = false;
  bool stale = false;  // set_parameters() since the last converged solve: u, pe are a guess
  struct Secant {  // start of the last solve() when it changed only the pressure
    bool valid = false;
    Eigen::VectorXd u, pe;
    double pressure = 0.0;
  } secant;
  Eigen::Vector3d reactions = Eigen::Vector3d::Zero();
  bool reactions_stale = false;  // set by every solve: reactions() assembles them on demand

  NewtonOptions options;
  Stats stats;
  WarmStats warm;

  // Thickness the lumen load acts on (mechanics.lumen_load): the current thickness lambda_z of a wall of unit
  // reference thickness, or 1 (a 2-D load per unit current length of the section; docs/model.md).
  bool load_on_current_thickness = true;
  double load_thickness(double lz) const { return load_on_current_thickness ? lz : 1.0; }

  Impl(const Parameters& p, Mesh m, TissueLaws l) : params(p), mesh(std::move(m)), laws(std::move(l)) {
    lambda_z = p.geometry.axial_stretch;
    load_on_current_thickness = p.mechanics.lumen_load == LumenLoad::CurrentThickness;
    const int ne = mesh.num_elements();
    n_dofs = 2 * mesh.num_nodes();
    geo.resize(ne);
    kappa.resize(ne);
    law.resize(ne);
    for (int e = 0; e < ne; ++e) {
      Mat24 X;
      for (int a = 0; a < 4; ++a) X.col(a) = mesh.nodes.col(mesh.elements(a, e));
      geo[e] = element_geometry(X);
      const int t = static_cast<int>(mesh.tissue[e]);
      if (!laws.law[t]) throw InputError(std::string("CrossSectionModel: no constitutive law for tissue ") +
                                         tissue_name(mesh.tissue[e]));
      law[e] = laws.law[t].get();
      kappa[e] = mesh.tissue[e] == Tissue::Adventitia ? p.adventitia.bulk_modulus : p.media.bulk_modulus;
    }
    const auto& ring = mesh.intima_nodes;
    const int n_ring = static_cast<int>(ring.size());
    for (int k = 0; k < n_ring; ++k) edges.push_back({ring[k], ring[(k + 1) % n_ring]});

    // Minimal constraints against the three rigid motions: both components of the intima node at
    // theta = 0 (translation) and the y component of the intima node opposite to it (rotation about
    // the first: it moves the opposite node along y). The lumen pressure is self-equilibrated, so the
    // reactions vanish at equilibrium.
    const int n0 = mesh.node_index(0, 0), n1 = mesh.node_index(mesh.n_circumferential / 2, 0);
    fixed = {2 * n0, 2 * n0 + 1, 2 * n1 + 1};
    is_fixed.assign(n_dofs, 0);
    for (int d : fixed) is_fixed[d] = 1;

    double r_mean = 0.0;
    for (int n : ring) r_mean += mesh.nodes.col(n).norm();
    length_scale = r_mean / n_ring;
    compute_force_scale();
    merit_weight = std::min(1.0, p.media.elastin_shear_modulus / p.media.bulk_modulus);

    build_pattern();
    u = Eigen::VectorXd::Zero(n_dofs);
    pe = Eigen::VectorXd::Zero(ne);
    G.resize(ne);
    mismatch = Eigen::VectorXd::Zero(ne);
    state.assign(ne, InelasticState{});
  }

  // ||f_ext|| of 1 kPa on the reference intima at lambda_z (the scale of the residual test).
  void compute_force_scale() {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(n_dofs);
    for (const auto& ed : edges) {
      Eigen::Vector4d fe;
      Eigen::Matrix4d Ke;
      follower_edge(mesh.nodes.col(ed[0]), mesh.nodes.col(ed[1]), 1e3, load_thickness(lambda_z), fe, Ke);
      f.segment<2>(2 * ed[0]) += fe.head<2>();
      f.segment<2>(2 * ed[1]) += fe.tail<2>();
    }
    force_scale = f.norm();
  }

  void build_pattern() {
    std::vector<Eigen::Triplet<double>> trip;
    const int ne = mesh.num_elements();
    trip.reserve(64 * ne + fixed.size());
    for (int e = 0; e < ne; ++e)
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
          for (int i = 0; i < 2; ++i)
            for (int k = 0; k < 2; ++k)
              trip.emplace_back(2 * mesh.elements(a, e) + i, 2 * mesh.elements(b, e) + k, 1.0);
    K.resize(n_dofs, n_dofs);
    K.setFromTriplets(trip.begin(), trip.end());
    K.makeCompressed();
    auto index_of = [&](int r, int c) -> int {
      if (is_fixed[r] || is_fixed[c]) return -1;
      const int* outer = K.outerIndexPtr();
      const int* inner = K.innerIndexPtr();
      const int* lo = inner + outer[c];
      const int* hi = inner + outer[c + 1];
      const int* it = std::lower_bound(lo, hi, r);
      if (it == hi || *it != r) throw SolverError("CrossSectionModel: sparsity pattern misses an entry");
      return static_cast<int>(it - inner);
    };
    element_map.resize(64 * ne);
    for (int e = 0; e < ne; ++e)
      for (int r = 0; r < 8; ++r)
        for (int c = 0; c < 8; ++c)
          element_map[64 * e + 8 * r + c] =
              index_of(2 * mesh.elements(r / 2, e) + r % 2, 2 * mesh.elements(c / 2, e) + c % 2);
    edge_map.resize(16 * edges.size());
    for (std::size_t k = 0; k < edges.size(); ++k)
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
          edge_map[16 * k + 4 * r + c] = index_of(2 * edges[k][r / 2] + r % 2, 2 * edges[k][c / 2] + c % 2);
    fixed_diag.clear();
    for (int d : fixed) {
      is_fixed[d] = 0;  // temporarily, to look the diagonal up
      fixed_diag.push_back(index_of(d, d));
      is_fixed[d] = 1;
    }
  }

  // Element dof values of a global vector.
  Vec8 gather(const Eigen::Ref<const Eigen::VectorXd>& v, int e) const {
    Vec8 ue;
    for (int a = 0; a < 4; ++a) ue.segment<2>(2 * a) = v.segment<2>(2 * mesh.elements(a, e));
    return ue;
  }

  // Assembles, at displacement uv and element pressures pv (the mixed unknowns of Eq. 5), the raw
  // u-residual r (internal - external, all dofs), the pressure mismatch m_e = kappa (Jbar_e - 1) - p_e,
  // the element volume gradients G_e, the potential (exact when p_e = kappa (Jbar_e - 1)) and
  // optionally the Newton matrix into K (constrained rows/columns replaced by the identity). pv points to
  // the element pressures; with pv == nullptr the pressure is condensed (m = 0). Returns false if an element
  // is inverted or a value is not finite.
  bool assemble(const Eigen::Ref<const Eigen::VectorXd>& uv, const double* pv, double p, double lz,
                const std::vector<InelasticState>& s, Eigen::VectorXd& r, double& potential, bool with_tangent) {
    const auto t0 = Clock::now();
    r.setZero(n_dofs);
    potential = 0.0;
    double* val = K.valuePtr();
    if (with_tangent) std::fill(val, val + K.nonZeros(), 0.0);
    ElementOutput out;
    bool ok = true;
    for (int e = 0; e < mesh.num_elements() && ok; ++e) {
      const Vec8 ue = gather(uv, e);
      const double* pe_ptr = pv ? pv + e : nullptr;
      if (!q1p0_element(geo[e], *law[e], s[e], kappa[e], lz, ue, with_tangent, out, pe_ptr)) {
        ok = false;
        break;
      }
      potential += out.energy;
      G[e] = out.G;
      mismatch[e] = kappa[e] * (out.Jbar - 1.0) - out.p;
      for (int a = 0; a < 4; ++a) r.segment<2>(2 * mesh.elements(a, e)) += out.residual.segment<2>(2 * a);
      if (with_tangent) {
        const int* map = &element_map[64 * e];
        for (int i = 0; i < 8; ++i)
          for (int j = 0; j < 8; ++j)
            if (map[8 * i + j] >= 0) val[map[8 * i + j]] += out.tangent(i, j);
      }
    }
    if (ok) {
      // Follower lumen pressure on the current intima; potential -t p (enclosed area) with the load's
      // thickness t (lambda_z or 1: mechanics.lumen_load).
      const double t_load = load_thickness(lz);
      double area2 = 0.0;
      for (std::size_t k = 0; k < edges.size(); ++k) {
        const int a = edges[k][0], b = edges[k][1];
        const Eigen::Vector2d xa = mesh.nodes.col(a) + uv.segment<2>(2 * a);
        const Eigen::Vector2d xb = mesh.nodes.col(b) + uv.segment<2>(2 * b);
        area2 += xa.x() * xb.y() - xb.x() * xa.y();
        Eigen::Vector4d fe;
        Eigen::Matrix4d Ke;
        follower_edge(xa, xb, p, t_load, fe, Ke);
        r.segment<2>(2 * a) -= fe.head<2>();
        r.segment<2>(2 * b) -= fe.tail<2>();
        if (with_tangent) {
          const int* map = &edge_map[16 * k];
          for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j)
              if (map[4 * i + j] >= 0) val[map[4 * i + j]] += Ke(i, j);
        }
      }
      potential -= t_load * p * 0.5 * area2;
      if (with_tangent)
        for (int idx : fixed_diag) val[idx] = 1.0;
      ok = r.allFinite() && std::isfinite(potential);
    }
    stats.assembly_seconds += seconds_since(t0);
    return ok;
  }

  double residual_tolerance(double p) const {
    // Scale: the external force at this pressure, but at least that of 1 kPa (p = 0 is a valid target).
    return options.residual_tolerance * force_scale * std::max(1.0, std::abs(p) / 1e3);
  }

  Eigen::VectorXd condensed_pressures(const Eigen::VectorXd& uv, double lz) const {
    Eigen::VectorXd pv(mesh.num_elements());
    for (int e = 0; e < mesh.num_elements(); ++e) {
      const Vec8 ue = gather(uv, e);
      double Jint = 0.0;
      for (int q = 0; q < 4; ++q) Jint += lz * element_F2D(geo[e], q, ue).determinant() * geo[e].JxW[q];
      pv[e] = kappa[e] * (Jint / geo[e].volume - 1.0);
    }
    return pv;
  }

  // The Newton increment dx = (du, dp) for F = (r, m) with factorization f, from the scratch G of the assembly
  // at the current iterate: condensed right-hand side -(r_u + sum_e G_e m_e) (element.h), then the element
  // pressures recovered from du.
  void condensed_step(TangentFactor& f, const Eigen::VectorXd& F, Eigen::VectorXd& rhs, Eigen::VectorXd& dx) {
    const auto t0 = Clock::now();
    const int ne = mesh.num_elements();
    rhs = -F.head(n_dofs);
    for (int e = 0; e < ne; ++e)
      for (int a = 0; a < 4; ++a) rhs.segment<2>(2 * mesh.elements(a, e)) -= G[e].segment<2>(2 * a) * F[n_dofs + e];
    for (int d : fixed) rhs[d] = 0.0;
    dx.resize(n_dofs + ne);
    dx.head(n_dofs) = f.solve(rhs);
    for (int e = 0; e < ne; ++e)
      dx[n_dofs + e] = F[n_dofs + e] + kappa[e] / geo[e].volume * G[e].dot(gather(dx.head(n_dofs), e));
    stats.solve_seconds += seconds_since(t0);
  }

  // The mixed equations (u and the element pressures of Eq. 5) at one target (p, lz, s) as a nonlinear:: problem
  // (common/newton.h): x = (u, p_e) and F = (r_u, m_e) stacked, n_dofs + elements long. The assembly has side
  // effects the solver's order relies on: residual() assembles, at x, K (with_tangent) and the scratch G and
  // mismatch, so update_jacobian() factorizes the K of the last residual (NewtonSolver evaluates F(x), or takes it
  // from the line search, right before), and solve() and residual_blocks() read the G of the last assembly (they
  // are called at the iterate just evaluated; after a failed line search, restore_scratch() puts the iterate's G
  // and mismatch back).
  struct MixedProblem {
    Impl& m;
    double p, lz;
    const std::vector<InelasticState>& s;
    TangentFactor& f;
    bool with_tangent = true;    // false: chord iterations on a stored factorization
    bool record_history = true;  // the residual of every iterate into stats.last_residual_history
    bool factor_failed = false;  // the last factorization failed (as opposed to a non-finite step)
    Eigen::VectorXd r, rhs, m_lin;
    std::vector<Vec8> G_lin;  // G, mismatch at the last factorization (the iterate of the line search)

    MixedProblem(Impl& model, double p_lumen, double lambda_z_, const std::vector<InelasticState>& state,
                 TangentFactor& factor_)
        : m(model), p(p_lumen), lz(lambda_z_), s(state), f(factor_) {}

    bool residual(const Eigen::VectorXd& x, Eigen::VectorXd& F) {
      ++m.stats.residual_evaluations;
      double pot = 0.0;
      const bool ok = m.assemble(x.head(m.n_dofs), x.data() + m.n_dofs, p, lz, s, r, pot, with_tangent);
      F.resize(x.size());
      F.head(m.n_dofs) = r;
      F.tail(x.size() - m.n_dofs) = m.mismatch;
      return ok;
    }
    bool update_jacobian(const Eigen::VectorXd&) {
      ++m.stats.newton_iterations;
      const auto t0 = Clock::now();
      bool lu_fallback = false;
      const bool factored = f.factorize(m.K, m.options.cholesky, lu_fallback);
      if (lu_fallback) ++m.stats.lu_fallbacks;
      ++m.stats.factorizations;
      m.stats.factor_seconds += seconds_since(t0);
      factor_failed = !factored;
      G_lin = m.G;
      m_lin = m.mismatch;
      return factored;
    }
    void solve(const Eigen::VectorXd& F, Eigen::VectorXd& dx) { m.condensed_step(f, F, rhs, dx); }
    // Increments: the largest displacement component (the round-off test is on the geometry).
    double norm(const Eigen::VectorXd& dx) const { return dx.head(m.n_dofs).lpNorm<Eigen::Infinity>(); }
    // The u-equation over the free dofs and the pressure equations as forces (||G_e|| m_e), both N/m; the merit
    // weight mu/kappa (see TwoBlockNorm, WeightedMerit).
    nonlinear::TwoBlockNorm residual_blocks(const Eigen::VectorXd& F) const {
      nonlinear::TwoBlockNorm n;
      for (int d = 0; d < m.n_dofs; ++d)
        if (!m.is_fixed[d]) n.first += F[d] * F[d];
      for (int e = 0; e < m.mesh.num_elements(); ++e)
        n.second += m.G[e].squaredNorm() * F[m.n_dofs + e] * F[m.n_dofs + e];
      n.first = std::sqrt(n.first);
      n.second = std::sqrt(n.second);
      n.weight = m.merit_weight;
      return n;
    }
    void monitor(double residual) {
      if (record_history) m.stats.last_residual_history.push_back(residual);
    }
    void restore_scratch() {
      m.G = G_lin;
      m.mismatch = m_lin;
    }
  };

  static Eigen::VectorXd stacked(const Eigen::VectorXd& uv, const Eigen::VectorXd& pv) {
    Eigen::VectorXd x(uv.size() + pv.size());
    x << uv, pv;
    return x;
  }
  void unstack(const Eigen::VectorXd& x, Eigen::VectorXd& uv, Eigen::VectorXd& pv) const {
    uv = x.head(n_dofs);
    pv = x.tail(mesh.num_elements());
  }

  // Mixed Newton (u and the element pressures) with the strict-decrease line search on the weighted merit, for
  // the target (p, lz, s), starting from (uv, pv), updated in place (to the last accepted iterate). Returns true on
  // convergence; `why` and `last_residual` describe a failure. Factorizes into `tf` (default: the model's own
  // solver). Policies: nonlinear::WeightedMerit (max_line_search halvings), EveryIteration, ResidualTest on both
  // blocks with the round-off plateau (PlateauRule: 1e3 tol, increment floor increment_tolerance * length_scale;
  // the floor grows with kappa and the number of dofs, on fine meshes it can exceed tol).
  bool newton(Eigen::VectorXd& uv, Eigen::VectorXd& pv, double p, double lz, const std::vector<InelasticState>& s,
              std::string& why, double& last_residual, TangentFactor* tf = nullptr) {
    using Solver =
        nonlinear::NewtonSolver<nonlinear::WeightedMerit, nonlinear::EveryIteration, nonlinear::ResidualTest>;
    MixedProblem prob{*this, p, lz, s, tf ? *tf : factor};
    Solver solver({options.max_iterations}, nonlinear::WeightedMerit(options.max_line_search), {},
                  {residual_tolerance(p), {1e3, options.increment_tolerance * length_scale}});
    Eigen::VectorXd x = stacked(uv, pv);
    stats.last_residual_history.clear();
    const nonlinear::Result res = solver.solve(prob, x);
    unstack(x, uv, pv);
    if (!solver.line_search().accepted) prob.restore_scratch();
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
        why = "no convergence in " + std::to_string(options.max_iterations) + " iterations";
        break;
    }
    return false;
  }

  // ---- Warm starts (solve_warm / store_warm_start); nothing below is called by solve(). ----
  using WarmData = WarmStart::Data;
  static constexpr int chord_max_iterations = 8;
  static constexpr double chord_max_rate = 0.5;  // merit ratio per chord iteration above which it stalls
  // Refactorize at the solution of a chord solve that took more than 4 iterations or a merit ratio above 0.2.
  static constexpr nonlinear::ChordRefreshRule chord_refresh{4, 0.2};

  // Tangent at (uv, pv, p, s) factorized into w. False (w.factored = false) if it cannot be.
  bool factor_into(WarmData& w, const Eigen::VectorXd& uv, const Eigen::VectorXd& pv, double p,
                   const std::vector<InelasticState>& s) {
    w.factored = false;
    Eigen::VectorXd r(n_dofs);
    double pot = 0.0;
    ++stats.residual_evaluations;
    if (!assemble(uv, pv.data(), p, lambda_z, s, r, pot, true)) return false;
    const auto t0 = Clock::now();
    bool lu_fallback = false;
    w.factored = w.factor.factorize(K, options.cholesky, lu_fallback);
    if (lu_fallback) ++stats.lu_fallbacks;
    ++stats.factorizations;
    ++warm.refactorizations;
    stats.factor_seconds += seconds_since(t0);
    return w.factored;
  }

  // Chord iterations for (p, lambda_z, s) from (uv, pv) with w's factorization: the Newton step of
  // newton() with the stored matrix in place of the current tangent, full steps, stopping when a step
  // lowers the merit by less than chord_max_rate (nonlinear::MeritRatioStep, CallerFactored, the two-block
  // ResidualTest without plateau). (uv, pv) end at the last accepted iterate. True when the residual test of
  // newton() is met; `iterations` counts the trial steps, `rate` is the largest merit ratio of an accepted step.
  bool chord(WarmData& w, Eigen::VectorXd& uv, Eigen::VectorXd& pv, double p, const std::vector<InelasticState>& s,
             int& iterations, double& rate) {
    using Solver =
        nonlinear::NewtonSolver<nonlinear::MeritRatioStep, nonlinear::CallerFactored, nonlinear::ResidualTest>;
    MixedProblem prob{*this, p, lambda_z, s, w.factor};
    prob.with_tangent = false;
    prob.record_history = false;
    Solver solver({chord_max_iterations}, nonlinear::MeritRatioStep(chord_max_rate), {},
                  {residual_tolerance(p), {0.0, 0.0}});
    Eigen::VectorXd x = stacked(uv, pv);
    const nonlinear::Result res = solver.solve(prob, x);
    unstack(x, uv, pv);
    if (res.status == nonlinear::Status::NotAdmissible) return false;  // at the start point: nothing counted
    iterations = solver.line_search().trials;
    rate = solver.line_search().worst;
    warm.chord_iterations += iterations;
    return res.converged();
  }

  bool solve_warm(double p1, const std::vector<InelasticState>& s1, WarmData* w, bool newton_fallback) {
    if (static_cast<int>(s1.size()) != mesh.num_elements())
      throw InputError("CrossSectionModel::solve_warm: state has " + std::to_string(s1.size()) + " entries for " +
                       std::to_string(mesh.num_elements()) + " elements");
    if (!w || w->owner != this || !solved || lz_current != lambda_z) return false;
    Eigen::VectorXd uv = w->u, pv = w->pe;
    int iterations = 0;
    double rate = 0.0;
    bool ok = w->factored && chord(*w, uv, pv, p1, s1, iterations, rate);
    const bool refresh = !ok || chord_refresh.refresh(iterations, rate);
    if (ok) {
      ++warm.chord_solves;
    } else if (!newton_fallback) {
      ++warm.failures;
      return false;
    } else {
      // Full Newton (with line search) from where the chord iterations stopped, without continuation.
      std::string why;
      double res = 0.0;
      // Its last factorization (one iterate before the solution) becomes the stored chord matrix.
      const int factorizations = stats.factorizations;
      const bool converged = newton(uv, pv, p1, lambda_z, s1, why, res, &w->factor);
      w->factored = converged && stats.factorizations > factorizations;  // else w->factor may be a failed one
      if (!converged) {
        ++warm.failures;
        return false;
      }
      ++warm.newton_solves;
    }
    u = uv;
    pe = pv;
    pressure = p1;
    lz_current = lambda_z;
    state = s1;
    stale = false;
    secant.valid = false;
    reactions_stale = true;
    w->u = u;
    w->pe = pe;
    if ((ok && refresh) || !w->factored) factor_into(*w, u, pe, pressure, state);
    return true;
  }

  void store_warm_start(WarmData& w) {
    if (!solved) throw InputError("CrossSectionModel::store_warm_start: the model has not been solved yet");
    w.owner = this;
    w.u = u;
    w.pe = pe;
    factor_into(w, u, pe, pressure, state);
  }

  void store_reactions(const Eigen::VectorXd& uv) {
    reactions_stale = false;
    Eigen::VectorXd r(n_dofs);
    double pot = 0.0;
    ++stats.residual_evaluations;
    assemble(uv, nullptr, pressure, lz_current, state, r, pot, false);
    for (int k = 0; k < 3; ++k) reactions[k] = -r[fixed[k]];
  }

  // Same problem at new parameters (set_parameters): one Newton from the old solution, no homotopy
  // (every load step would be the same problem).
  void resolve_at_new_parameters(double p1, const std::vector<InelasticState>& s1) {
    std::string why;
    double res = 0.0;
    Eigen::VectorXd u_try = u, p_try = pe;
    if (!newton(u_try, p_try, p1, lambda_z, s1, why, res))
      throw SolverError("CrossSectionModel: Newton from the solution at the previous parameters failed (" + why +
                        ") at lumen pressure " + fmt("%.4g", p1 / units::mmHg) + " mmHg, residual " + fmt("%.3e", res) +
                        " N/m");
    u = u_try;
    pe = p_try;
    stale = false;
    ++stats.load_steps;
  }

  // Homotopy from the current (pressure, lz_current, state; u, pe) to the target: t in [0, 1],
  // pressure, lambda_z and the state linear in t, on nonlinear::continuation (step doubling after success,
  // halving after failure).
  void homotopy(double p1, const std::vector<InelasticState>& s1) {
    const double p0 = pressure, lz0 = lz_current;
    const std::vector<InelasticState> s0 = state;
    const Eigen::VectorXd u_start = u, p_start = pe;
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
    Eigen::VectorXd u_prev = u, p_prev = pe, u_trial, p_trial;
    // Pressure continuation at a fixed state (a sweep): the secant through the previous call's start
    // and end predicts the first step of this one.
    const bool same_state = std::equal(s0.begin(), s0.end(), s1.begin(), [](const InelasticState& a, const InelasticState& b) {
      return a.lambda_a == b.lambda_a && a.lambda_s == b.lambda_s;
    });
    if (!stale && same_state && lz0 == lambda_z && p1 == p0) return;  // already there
    if (stale && same_state && lz0 == lambda_z && p1 == p0) return resolve_at_new_parameters(p1, s1);
    if (same_state && secant.valid && lz0 == lambda_z && p1 != p0) {
      const double ratio = (p0 - secant.pressure) / (p1 - p0);  // previous increment in this call's t units
      if (ratio > 0.2 && ratio < 5.0) {
        u_prev = secant.u;
        p_prev = secant.pe;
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
      u_trial = u;
      p_trial = pe;
      if (dt_prev > 0.0) {
        u_trial += (u - u_prev) * ((t_new - t) / dt_prev);
        p_trial += (pe - p_prev) * ((t_new - t) / dt_prev);
      }
      bool ok = newton(u_trial, p_trial, p, lz, st, why, res);
      if (!ok && dt_prev > 0.0) {  // retry without the predictor before cutting
        u_trial = u;
        p_trial = pe;
        ok = newton(u_trial, p_trial, p, lz, st, why, res);
      }
      if (!ok) {
        ++stats.step_cuts;
        p_failed = p;
        return false;
      }
      u_prev = u;
      p_prev = pe;
      u = u_trial;
      pe = p_trial;
      dt_prev = t_new - t;
      ++stats.load_steps;
      return true;
    };
    // Step doubling after success (up to the whole homotopy), halving after failure, max_step_cuts cuts.
    const nonlinear::ContinuationResult c = nonlinear::continuation(load_step, {1.0, 1.0, options.max_step_cuts});
    if (!c.converged) {
      u = u_start;  // leave the model at its last converged solution
      pe = p_start;
      throw SolverError("CrossSectionModel: Newton failed (" + why + ") at load step " + std::to_string(c.steps + 1) +
                        " (homotopy t = " + fmt("%.4g", c.t) + " -> " + fmt("%.4g", c.t_failed) + ", lumen pressure " +
                        fmt("%.4g", p_failed / units::mmHg) + " mmHg, target " + fmt("%.4g", p1 / units::mmHg) +
                        " mmHg), residual " + fmt("%.3e", res) + " N/m (tolerance " +
                        fmt("%.3e", residual_tolerance(p_failed)) + "), after " + std::to_string(c.cuts - 1) +
                        " step cuts");
    }
    secant.valid = same_state && lz0 == lambda_z && !stale;
    stale = false;
    secant.u = u_start;
    secant.pe = p_start;
    secant.pressure = p0;
    pressure = p1;
    lz_current = lambda_z;
    state = s1;
  }

  void solve(double p1, const std::vector<InelasticState>& s1) {
    if (static_cast<int>(s1.size()) != mesh.num_elements())
      throw InputError("CrossSectionModel::solve: state has " + std::to_string(s1.size()) + " entries for " +
                       std::to_string(mesh.num_elements()) + " elements");
    if (!solved) {
      // First solve: the reference is stress-free only at lambda_z = 1. Newton from the homogeneous
      // isochoric guess u = (lambda_z^{-1/2} - 1) X at p = 0, first with the target state directly,
      // then with the state (1, 1); if neither converges, the homotopy starts from the exact
      // equilibrium u = 0 at lambda_z = 1, p = 0, state (1, 1).
      Eigen::VectorXd u0(n_dofs);
      const double c = 1.0 / std::sqrt(lambda_z) - 1.0;
      for (int n = 0; n < mesh.num_nodes(); ++n) u0.segment<2>(2 * n) = c * mesh.nodes.col(n);
      pressure = 0.0;
      lz_current = 1.0;
      u.setZero(n_dofs);
      pe.setZero(mesh.num_elements());
      state.assign(mesh.num_elements(), InelasticState{});
      const std::vector<InelasticState> unit(mesh.num_elements());
      for (const std::vector<InelasticState>* s_try : {&s1, &unit}) {
        Eigen::VectorXd u_try = u0, p_try = condensed_pressures(u0, lambda_z);
        std::string why;
        double res;
        if (newton(u_try, p_try, 0.0, lambda_z, *s_try, why, res)) {
          u = u_try;
          pe = p_try;
          lz_current = lambda_z;
          state = *s_try;
          break;
        }
      }
      solved = true;
    }
    homotopy(p1, s1);
    reactions_stale = true;
  }
};

CrossSectionModel::CrossSectionModel(const Parameters& p)
    : CrossSectionModel(p, build_mesh(p.geometry, p.calcification), tissue_laws(p)) {}

CrossSectionModel::CrossSectionModel(const Parameters& p, Mesh mesh, TissueLaws laws)
    : impl_(std::make_unique<Impl>(p, std::move(mesh), std::move(laws))) {}

CrossSectionModel::~CrossSectionModel() = default;

const Mesh& CrossSectionModel::mesh() const { return impl_->mesh; }
const Parameters& CrossSectionModel::parameters() const { return impl_->params; }

void CrossSectionModel::set_parameters(const Parameters& p) {
  Impl& m = *impl_;
  const Mesh other = build_mesh(p.geometry, p.calcification);
  if (other.num_nodes() != m.mesh.num_nodes() || other.num_elements() != m.mesh.num_elements() ||
      other.tissue != m.mesh.tissue || other.elements != m.mesh.elements || !other.nodes.isApprox(m.mesh.nodes, 1e-14))
    throw InputError("CrossSectionModel::set_parameters: the new parameters build another mesh (geometry or "
                     "calcification changed): build a new model");
  TissueLaws laws = tissue_laws(p);
  for (int e = 0; e < m.mesh.num_elements(); ++e) {
    const Tissue t = m.mesh.tissue[e];
    m.law[e] = laws.law[static_cast<int>(t)].get();
    m.kappa[e] = t == Tissue::Adventitia ? p.adventitia.bulk_modulus : p.media.bulk_modulus;
  }
  m.laws = std::move(laws);
  m.params = p;
  m.lambda_z = p.geometry.axial_stretch;
  m.load_on_current_thickness = p.mechanics.lumen_load == LumenLoad::CurrentThickness;
  m.compute_force_scale();
  m.merit_weight = std::min(1.0, p.media.elastin_shear_modulus / p.media.bulk_modulus);
  m.stale = true;
  m.secant.valid = false;
  m.reactions_stale = true;
}
NewtonOptions& CrossSectionModel::newton_options() { return impl_->options; }

void CrossSectionModel::solve(double lumen_pressure, const std::vector<InelasticState>& element_state) {
  impl_->solve(lumen_pressure, element_state);
}

double CrossSectionModel::pressure() const { return impl_->pressure; }
const std::vector<InelasticState>& CrossSectionModel::element_state() const { return impl_->state; }
double CrossSectionModel::axial_stretch() const { return impl_->lz_current; }

Eigen::Matrix2Xd CrossSectionModel::displacement() const {
  return Eigen::Map<const Eigen::Matrix2Xd>(impl_->u.data(), 2, impl_->mesh.num_nodes());
}
Eigen::Matrix2Xd CrossSectionModel::current_nodes() const { return impl_->mesh.nodes + displacement(); }

namespace {
double polygon_area(const Eigen::Matrix2Xd& x, const std::vector<int>& ring) {
  double a2 = 0.0;
  const std::size_t n = ring.size();
  for (std::size_t k = 0; k < n; ++k) {
    const auto p = x.col(ring[k]);
    const auto q = x.col(ring[(k + 1) % n]);
    a2 += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a2;
}
}  // namespace

double CrossSectionModel::lumen_area() const { return polygon_area(current_nodes(), impl_->mesh.intima_nodes); }
double CrossSectionModel::reference_lumen_area() const {
  return polygon_area(impl_->mesh.nodes, impl_->mesh.intima_nodes);
}

Eigen::Matrix2d CrossSectionModel::deformation_gradient(int e, int q) const {
  return element_F2D(impl_->geo[e], q, impl_->gather(impl_->u, e));
}

Eigen::Vector3d CrossSectionModel::reactions() const {
  if (impl_->reactions_stale) impl_->store_reactions(impl_->u);
  return impl_->reactions;
}

ElementFields CrossSectionModel::element_fields() const {
  const Impl& m = *impl_;
  const int ne = m.mesh.num_elements();
  ElementFields f;
  f.lambda_theta.resize(ne);
  f.J.resize(ne);
  f.pressure.resize(ne);
  f.cauchy.resize(ne);
  f.sigma_theta.resize(ne);
  f.sigma_theta_smc.resize(ne);
  const double lz = m.lz_current;
  for (int e = 0; e < ne; ++e) {
    const ElementGeometry& g = m.geo[e];
    const Vec8 ue = m.gather(m.u, e);
    double Jint = 0.0;
    for (int q = 0; q < 4; ++q) Jint += lz * element_F2D(g, q, ue).determinant() * g.JxW[q];
    const double Jbar = Jint / g.volume;
    const double pe = m.kappa[e] * (Jbar - 1.0);
    double lt = 0.0, st = 0.0, ss = 0.0;
    Mat3 sig = Mat3::Zero();
    const bool smc = m.laws.smc && m.mesh.tissue[e] == Tissue::Media && m.params.media.smc;
    for (int q = 0; q < 4; ++q) {
      const Mat3 F = embed_F(element_F2D(g, q, ue), lz);
      const double J = F.determinant();
      const double w = g.JxW[q] / g.volume;
      const Vec3& et = g.basis[q].e_theta;
      const Vec3 Fet = F * et;
      const Vec3 et_cur = Fet.normalized();  // push-forward of e_theta (Fig. 9's e'_theta)
      lt += w * Fet.norm();                  // sqrt(e_theta . C e_theta)
      const MaterialResponse r = m.law[e]->evaluate(F, g.basis[q], m.state[e]);
      const Mat3 s = r.P * F.transpose() / J + pe * Mat3::Identity();
      sig += w * s;
      st += w * et_cur.dot(s * et_cur);
      if (smc) {
        // Fig. 9 prints sigma_theta,smc = (e'_theta . sigma_smc e'_theta)^{1/2}; the square root of a
        // stress is dimensionally inconsistent, so the projection itself is reported (Pa).
        const MaterialResponse rs = m.laws.smc->evaluate(F, g.basis[q], m.state[e]);
        ss += w * et_cur.dot((rs.P * F.transpose() / J) * et_cur);
      }
    }
    f.lambda_theta[e] = lt;
    f.J[e] = Jbar;
    f.pressure[e] = pe;
    f.cauchy[e] = sig;
    f.sigma_theta[e] = st;
    f.sigma_theta_smc[e] = ss;
  }
  return f;
}

CrossSectionModel::Snapshot CrossSectionModel::snapshot() const {
  return {impl_->u, impl_->pressure, impl_->state};
}
void CrossSectionModel::restore(const Snapshot& s) {
  if (s.u.size() != impl_->n_dofs || static_cast<int>(s.state.size()) != impl_->mesh.num_elements())
    throw InputError("CrossSectionModel::restore: snapshot of a different mesh");
  impl_->u = s.u;
  impl_->pressure = s.pressure;
  impl_->state = s.state;
  impl_->lz_current = impl_->lambda_z;
  impl_->pe = impl_->condensed_pressures(impl_->u, impl_->lambda_z);
  impl_->secant.valid = false;
  impl_->solved = true;
  impl_->reactions_stale = true;
}

Eigen::VectorXd CrossSectionModel::residual(const Eigen::VectorXd& u, double lumen_pressure,
                                            const std::vector<InelasticState>& state) const {
  Eigen::VectorXd r;
  double pot;
  if (!impl_->assemble(u, nullptr, lumen_pressure, impl_->lambda_z, state, r, pot, false))
    throw SolverError("CrossSectionModel::residual: inverted element");
  return r;
}

double CrossSectionModel::potential(const Eigen::VectorXd& u, double lumen_pressure,
                                    const std::vector<InelasticState>& state) const {
  Eigen::VectorXd r;
  double pot;
  if (!impl_->assemble(u, nullptr, lumen_pressure, impl_->lambda_z, state, r, pot, false))
    throw SolverError("CrossSectionModel::potential: inverted element");
  return pot;
}

Eigen::MatrixXd CrossSectionModel::dense_tangent(const Eigen::VectorXd& u, double lumen_pressure,
                                                 const std::vector<InelasticState>& state) const {
  // Unconstrained tangent, assembled densely from the same element kernels (tests only).
  const Impl& m = *impl_;
  Eigen::MatrixXd Kd = Eigen::MatrixXd::Zero(m.n_dofs, m.n_dofs);
  ElementOutput out;
  for (int e = 0; e < m.mesh.num_elements(); ++e) {
    if (!q1p0_element(m.geo[e], *m.law[e], state[e], m.kappa[e], m.lambda_z, m.gather(u, e), true, out))
      throw SolverError("CrossSectionModel::dense_tangent: inverted element");
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 8; ++j)
        Kd(2 * m.mesh.elements(i / 2, e) + i % 2, 2 * m.mesh.elements(j / 2, e) + j % 2) += out.tangent(i, j);
  }
  for (const auto& ed : m.edges) {
    const Eigen::Vector2d xa = m.mesh.nodes.col(ed[0]) + u.segment<2>(2 * ed[0]);
    const Eigen::Vector2d xb = m.mesh.nodes.col(ed[1]) + u.segment<2>(2 * ed[1]);
    Eigen::Vector4d fe;
    Eigen::Matrix4d Ke;
    follower_edge(xa, xb, lumen_pressure, m.load_thickness(m.lambda_z), fe, Ke);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) Kd(2 * ed[i / 2] + i % 2, 2 * ed[j / 2] + j % 2) += Ke(i, j);
  }
  return Kd;
}

bool CrossSectionModel::solve_warm(double lumen_pressure, const std::vector<InelasticState>& element_state,
                                   WarmStart& guess, bool newton_fallback) {
  return impl_->solve_warm(lumen_pressure, element_state, guess.d_.get(), newton_fallback);
}
void CrossSectionModel::store_warm_start(WarmStart& w) {
  if (!w.d_) w.d_ = std::make_unique<WarmStart::Data>();
  impl_->store_warm_start(*w.d_);
}
const CrossSectionModel::WarmStats& CrossSectionModel::warm_stats() const { return impl_->warm; }

const CrossSectionModel::Stats& CrossSectionModel::stats() const { return impl_->stats; }
void CrossSectionModel::reset_stats() { impl_->stats = Stats{}; }

}  // namespace vasotone::offline
