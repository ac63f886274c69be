#include "runtime/reduced/reduced_chemistry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/substeps.h"
#include "common/errors.h"
#include "common/newton.h"

namespace vasotone {

ReducedDiffusion ReducedDiffusion::combine(const std::vector<const ReducedDiffusion*>& parts, const std::vector<double>& w) {
  if (parts.empty() || parts.size() != w.size()) throw InputError("reduced chemistry: bad diffusion combination");
  ReducedDiffusion out{parts[0]->S_u * w[0], parts[0]->S_v * w[0], parts[0]->s_g * w[0]};
  for (std::size_t k = 1; k < parts.size(); ++k) {
    out.S_u += w[k] * parts[k]->S_u;
    out.S_v += w[k] * parts[k]->S_v;
    out.s_g += w[k] * parts[k]->s_g;
  }
  return out;
}

void ReducedChemistryBasis::check() const {
  const int ru = r_u(), rv = r_v();
  const auto n_el = element_no.rows();
  const bool ok = ru > 0 && rv > 0 && T_u.size() == static_cast<std::size_t>(ru) * ru * rv &&
                  T_v.size() == static_cast<std::size_t>(rv) * ru * rv && beta_u.size() == ru && beta_v.size() == rv &&
                  element_no.cols() == ru && element_no_lift.size() == n_el && media_no.size() == ru &&
                  media_ros.size() == rv;
  if (!ok) throw InputError("reduced chemistry: inconsistent basis sizes (r_u = " + std::to_string(ru) + ", r_v = " +
                            std::to_string(rv) + ")");
}

ReducedChemistry::ReducedChemistry(const ReducedChemistryBasis& basis) : B_(basis) { B_.check(); }

// The tensor is read in place as r_out * r_u columns of length r_v (k fastest): every sum is a dense
// matrix-vector product (vectorised by Eigen), the triple loop's arithmetic in another order.
void reduced_bilinear_term(const std::vector<double>& T, int r_out, const Eigen::Ref<const Eigen::VectorXd>& a,
                   const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::VectorXd& t, Eigen::MatrixXd* t_a,
                   Eigen::MatrixXd* t_b) {
  const auto ru = a.size(), rv = b.size();
  const Eigen::Map<const Eigen::MatrixXd> columns(T.data(), rv, r_out * ru);
  thread_local Eigen::VectorXd s;  // scratch, s[i r_u + j] = T_a(i, j): no allocation per call
  s.noalias() = columns.transpose() * b;
  const Eigen::Map<const Eigen::MatrixXd> s_ji(s.data(), ru, r_out);
  t.noalias() = s_ji.transpose() * a;
  if (!t_a) return;
  *t_a = s_ji.transpose();
  t_b->resize(r_out, rv);
  for (int i = 0; i < r_out; ++i) {
    const Eigen::Map<const Eigen::MatrixXd> block(T.data() + static_cast<std::size_t>(i) * ru * rv, rv, ru);
    t_b->row(i).noalias() = (block * a).transpose();
  }
}

void ReducedChemistry::residual(const Eigen::VectorXd& y, double N, double ct, const Eigen::VectorXd& hist,
                                const ReducedDiffusion& d, Eigen::VectorXd& F, Eigen::MatrixXd* J) const {
  const int ru = B_.r_u(), rv = B_.r_v();
  const auto a = y.head(ru), b = y.tail(rv);
  // Bilinear terms T_u(a, b), T_v(a, b) and their Jacobians.
  // Scratch per thread (this runs ~10^4 times a study run): no allocation per call.
  thread_local Eigen::VectorXd tu, tv, Sa, Sb, Cb, Ca;
  thread_local Eigen::MatrixXd tu_a, tu_b, tv_a, tv_b;
  reduced_bilinear_term(B_.T_u, ru, a, b, tu, J ? &tu_a : nullptr, J ? &tu_b : nullptr);
  reduced_bilinear_term(B_.T_v, rv, a, b, tv, J ? &tv_a : nullptr, J ? &tv_b : nullptr);
  Sa.noalias() = d.S_u * a;
  Sb.noalias() = d.S_v * b;
  Cb.noalias() = B_.C * b;
  Ca.noalias() = B_.C.transpose() * a;
  F.resize(ru + rv);
  F.head(ru) = ct * a + hist.head(ru) + B_.D_no * (Sa + (N - 1.0) * d.s_g) + B_.eta * a + B_.K_r * (a + Cb + tu) + B_.beta_u;
  F.tail(rv) = ct * b + hist.tail(rv) + B_.D_ros * Sb + B_.K_n * (Ca + b + tv) + B_.beta_v;
  if (!J) return;
  J->resize(ru + rv, ru + rv);
  J->topLeftCorner(ru, ru) = B_.D_no * d.S_u + B_.K_r * tu_a;
  J->topLeftCorner(ru, ru).diagonal().array() += ct + B_.eta + B_.K_r;
  J->topRightCorner(ru, rv) = B_.K_r * (B_.C + tu_b);
  J->bottomLeftCorner(rv, ru) = B_.K_n * (B_.C.transpose() + tv_a);
  J->bottomRightCorner(rv, rv) = B_.D_ros * d.S_v + B_.K_n * tv_b;
  J->bottomRightCorner(rv, rv).diagonal().array() += ct + B_.K_n;
}

namespace nl = nonlinear;

// The implicit equations F(y) = ct y + hist - f(y, N) = 0 (steady: ct = 0, hist = 0) on the 2r unknowns, dense LU
// of the Jacobian, and their chord Newton: FullStep, Chord (refactorised where the increments fall by less than
// 0.3 per iteration), IncrementPlateau. Increments in coefficient units (the modes are M-normalised: |a| ~ the
// field's rms in ratio units times sqrt(wall area)). Converged at 1e-10 of the state, or where the increments stop
// falling at round-off (the reduced system mixes rates from ~1e-4/s to ~1e3/s: its condition number can keep them
// above 1e-10).
struct ReducedChemistry::StepSolver {
  StepSolver(const ReducedChemistry& c, const ReducedDiffusion& diffusion) : chem(c), d(diffusion) {}
  const ReducedChemistry& chem;
  const ReducedDiffusion& d;
  double N = 0, ct = 0;
  const Eigen::VectorXd* hist = nullptr;
  Eigen::VectorXd F_jac;
  Eigen::MatrixXd J;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  nl::NewtonSolver<nl::FullStep, nl::Chord, nl::IncrementPlateau> newton{{40}, {}, {0.3}, {}};
  bool residual(const Eigen::VectorXd& y, Eigen::VectorXd& F) {
    chem.residual(y, N, ct, *hist, d, F, nullptr);
    return true;
  }
  bool update_jacobian(const Eigen::VectorXd& y) {
    chem.residual(y, N, ct, *hist, d, F_jac, &J);
    lu.compute(J);
    return true;
  }
  void solve(const Eigen::VectorXd& F, Eigen::VectorXd& dy) {
    dy = lu.solve(F);
    dy = -dy;
  }
  double norm(const Eigen::VectorXd& v) const { return v.lpNorm<Eigen::Infinity>(); }
};

bool ReducedChemistry::newton(Eigen::VectorXd& y, StepSolver& s, ReducedStepReport& rep) const {
  const Eigen::VectorXd y0 = y;
  const bool reused = s.newton.reuse().valid;
  if (chord(y, s, rep)) return true;
  if (!reused) return false;
  y = y0;  // the factorization carried from an earlier step did not do: once more with a fresh one
  s.newton.reuse().invalidate();
  return chord(y, s, rep);
}

bool ReducedChemistry::chord(Eigen::VectorXd& y, StepSolver& s, ReducedStepReport& rep) const {
  const nl::Result r = s.newton.solve(s, y);
  rep.newton_iterations += r.iterations;
  rep.factorizations += r.jacobian_updates;
  if (!r.converged()) return false;
  // The residual at the iterate before the last step, as the solver evaluated it: one residual more (two bilinear
  // terms) at the converged state, only for this report, was 9 % of the table path's slow steps (docs/benchmarks.md).
  rep.residual = r.residual;
  return true;
}

ReducedStepReport ReducedChemistry::advance(ReducedChemistryState& s, double n_end, double dt, double h_max,
                                            const ReducedDiffusion& d) const {
  if (!(dt > 0) || !(h_max > 0)) throw InputError("reduced chemistry: dt and h_max must be > 0");
  const int ru = B_.r_u(), rv = B_.r_v();
  if (s.a.size() != ru || s.b.size() != rv) throw InputError("reduced chemistry: state does not fit the basis");
  const int n = substep_count(dt, h_max, "reduced chemistry (coupling.reduced_chemistry_time_step_s)");
  const double h = dt / n, n0 = s.no_ratio;
  Eigen::VectorXd y(ru + rv), y_prev;
  y << s.a, s.b;
  ReducedStepReport rep;
  StepSolver solver(*this, d);  // one factorization for the substeps while the chord iterations contract fast
  for (int k = 0; k < n; ++k) {
    const double N = n0 + (n_end - n0) * (k + 1.0) / n;
    double a0 = 1.0, a1 = -1.0, a2 = 0.0;
    if (k > 0) {  // BDF2 with equal steps (omega = 1) after the backward-Euler start, as the full model
      a0 = 1.5;
      a1 = -2.0;
      a2 = 0.5;
    }
    Eigen::VectorXd hist = (a1 * y + (k > 0 ? (a2 * y_prev).eval() : Eigen::VectorXd::Zero(ru + rv))) / h;
    Eigen::VectorXd y_new = k > 0 ? (2.0 * y - y_prev).eval() : y;
    solver.N = N;
    solver.ct = a0 / h;
    solver.hist = &hist;
    if (!newton(y_new, solver, rep))
      throw SolverError("reduced chemistry: Newton failed in a step of " + std::to_string(h) + " s");
    y_prev = y;
    y = y_new;
    ++rep.steps;
  }
  s.a = y.head(ru);
  s.b = y.tail(rv);
  s.no_ratio = n_end;
  return rep;
}

ReducedStepReport ReducedChemistry::solve_steady(ReducedChemistryState& s, double N, const ReducedDiffusion& d) const {
  const int ru = B_.r_u(), rv = B_.r_v();
  if (s.a.size() != ru || s.b.size() != rv) {
    s.a = Eigen::VectorXd::Zero(ru);
    s.b = Eigen::VectorXd::Zero(rv);
  }
  Eigen::VectorXd y(ru + rv);
  y << s.a, s.b;
  ReducedStepReport rep;
  StepSolver solver(*this, d);
  const Eigen::VectorXd hist = Eigen::VectorXd::Zero(ru + rv);
  solver.N = N;
  solver.hist = &hist;
  if (!newton(y, solver, rep))
    throw SolverError("reduced chemistry: steady Newton failed at N = " + std::to_string(N));
  s.a = y.head(ru);
  s.b = y.tail(rv);
  s.no_ratio = N;
  return rep;
}

Eigen::VectorXd ReducedChemistry::element_no_ratio(const ReducedChemistryState& s) const {
  return (B_.element_no * s.a + (s.no_ratio - 1.0) * B_.element_no_lift).array() + 1.0;
}
double ReducedChemistry::media_no_ratio(const ReducedChemistryState& s) const {
  return 1.0 + B_.media_no.dot(s.a) + (s.no_ratio - 1.0) * B_.media_no_lift;
}
double ReducedChemistry::media_ros_ratio(const ReducedChemistryState& s) const { return 1.0 + B_.media_ros.dot(s.b); }

}  // namespace vasotone
