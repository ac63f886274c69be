#include "runtime/global/network.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>

#include "common/errors.h"
#include "common/newton.h"
#include "runtime/global/file_network.h"

namespace vasotone {

Network::Network(const Parameters& p) : p_out_(p.network.outlet_pressure), mu_(p.blood.viscosity) {
  validate(p);
  if (!p.network.file.empty()) {
    file_ = std::make_shared<const FileNetwork>(p);
    for (std::size_t s = 0; s < file_->active().size(); ++s) {
      Seg g;
      g.from = g.to = -1;
      g.active = true;
      g.R = g.C = 0.0;
      g.length = p.network.segments.at(file_->active()[s]).length;
      seg_.push_back(g);
      names_.push_back(file_->active()[s]);
    }
    return;
  }
  std::map<std::string, int> index;
  auto node = [&](const std::string& n) {
    if (n == p.network.outlet_node) return -1;
    auto it = index.find(n);
    if (it != index.end()) return it->second;
    const int k = static_cast<int>(free_nodes_.size());
    free_nodes_.push_back(n);
    index[n] = k;
    return k;
  };
  node(p.network.inlet_node);  // the inlet is state 0
  for (const auto& [name, s] : p.network.segments) {
    Seg g;
    g.from = node(s.from);
    g.to = node(s.to);
    g.active = s.active;
    g.R = s.resistance;
    g.C = s.compliance;
    g.length = s.length;
    seg_.push_back(g);
    names_.push_back(name);
  }
  inlet_ = 0;
  // Every free node must be reachable from the inlet (validate() checked in/out degrees).
  std::vector<bool> seen(free_nodes_.size(), false);
  std::vector<int> stack{inlet_};
  seen[inlet_] = true;
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    for (const auto& g : seg_)
      if (g.from == n && g.to >= 0 && !seen[g.to]) {
        seen[g.to] = true;
        stack.push_back(g.to);
      }
  }
  for (std::size_t n = 0; n < seen.size(); ++n)
    if (!seen[n]) throw InputError("network: node '" + free_nodes_[n] + "' is not reachable from the inlet node");
}

std::vector<int> Network::active_segments() const {
  std::vector<int> out;
  for (std::size_t s = 0; s < seg_.size(); ++s)
    if (seg_[s].active) out.push_back(static_cast<int>(s));
  return out;
}

int Network::segment_index(const std::string& name) const {
  for (std::size_t s = 0; s < names_.size(); ++s)
    if (names_[s] == name) return static_cast<int>(s);
  throw InputError("network: no segment named '" + name + "'");
}

void Network::set_surrogate(int segment, const Surrogate& s) {
  if (!(s.c > 0) || !std::isfinite(s.a) || !std::isfinite(s.b) || !std::isfinite(s.d))
    throw InputError("segment '" + names_[segment] + "': surrogate needs finite a, b, d and c > 0");
  // A(p) is monotone between the ends of its range: a law whose lumen area is not positive and finite there would
  // give a NaN radius and TAWSS (a crafted or overflowing table), never a result.
  for (double p : {s.p_lo, s.p_hi}) {
    if (!std::isfinite(p)) continue;
    const double A = s.area(p);
    if (!(A > 0) || !std::isfinite(A))
      throw SolverError("segment '" + names_[segment] + "': the A(p) law's lumen area at " +
                        std::to_string(p / units::mmHg) + " mmHg is " +
                        (std::isfinite(A) ? "not positive" : "not finite") + " (" + std::to_string(A / units::cm2) +
                        " cm^2): no radius or TAWSS can follow from it");
  }
  seg_[segment].law = s;
  seg_[segment].has_law = true;
}

void Network::require_laws() const {
  for (std::size_t s = 0; s < seg_.size(); ++s)
    if (seg_[s].active && !seg_[s].has_law)
      throw InputError("segment '" + names_[s] + "' is active but has no A(p) law");
}

void Network::balance(double inflow, const Eigen::VectorXd& y, double* N, double* cap) const {
  const int n = num_states();
  std::fill(N, N + n, 0.0);
  std::fill(cap, cap + n, 0.0);
  N[inlet_] += inflow;
  for (const auto& g : seg_) {
    const double pa = pressure(y, g.from), pb = pressure(y, g.to);
    double R = g.R, C = g.C;
    if (g.active) {
      double A, dA;
      g.law.area_and_slope(0.5 * (pa + pb), A, dA);
      R = segment_resistance(mu_, g.length, A);
      C = segment_compliance(g.length, dA);
    }
    const double q = (pa - pb) / R;
    N[g.from] -= q;
    if (g.to >= 0) N[g.to] += q;
    cap[g.from] += C;
  }
}

void Network::rhs(double inflow, const Eigen::VectorXd& y, Eigen::VectorXd& f) const {
  const int n = num_states();
  f.setZero(n);
  double cap[64];
  std::vector<double> cap_big;
  double* c = cap;
  if (n > 64) {
    cap_big.assign(static_cast<std::size_t>(n), 0.0);
    c = cap_big.data();
  }
  balance(inflow, y, f.data(), c);
  for (int k = 0; k < n; ++k) f[k] /= c[k];
}

void Network::flow_balance(double inflow, const Eigen::VectorXd& y, Eigen::VectorXd& N) const {
  N.setZero(num_states());
  std::vector<double> cap(static_cast<std::size_t>(num_states()));
  balance(inflow, y, N.data(), cap.data());
}

namespace {
// A(p), A'(p), A''(p) of a lumen law: the values of area(), darea_dp() and d2area_dp2(), with one evaluation of a
// PCHIP law instead of three.
void law_values(const Surrogate& law, double p, double& A, double& dA, double& d2A) {
  if (law.pchip) {
    law.pchip->evaluate(p, A, dA, d2A);
    return;
  }
  A = law.area(p);
  dA = law.darea_dp(p);
  d2A = law.d2area_dp2(p);
}
}  // namespace

void Network::jacobian(double inflow, const Eigen::VectorXd& y, Eigen::MatrixXd& J) const {
  // f_r = N_r / cap_r  =>  df_r/dy_c = dN_r/dy_c / cap_r - N_r dcap_r/dy_c / cap_r^2.
  // First pass: N and cap; second pass: add each segment's sparse derivative entries. No allocation
  // beyond J itself (this runs every Newton iteration of the implicit steppers).
  const int n = num_states();
  J.setZero(n, n);
  double N_small[64], cap_small[64];
  std::vector<double> N_big, cap_big;
  double* N = N_small;
  double* cap = cap_small;
  if (n > 64) {
    N_big.assign(static_cast<std::size_t>(n), 0.0);
    cap_big.assign(static_cast<std::size_t>(n), 0.0);
    N = N_big.data();
    cap = cap_big.data();
  }
  std::fill(N, N + n, 0.0);
  std::fill(cap, cap + n, 0.0);
  N[inlet_] += inflow;
  for (const auto& g : seg_) {
    const double pa = pressure(y, g.from), pb = pressure(y, g.to);
    double G = 1.0 / g.R, C = g.C;
    if (g.active) {
      const double ps = 0.5 * (pa + pb);
      double A, Ap, App;
      law_values(g.law, ps, A, Ap, App);
      G = A * A / (8.0 * units::pi * mu_ * g.length);
      C = g.length * Ap;
    }
    const double q = (pa - pb) * G;
    N[g.from] -= q;
    if (g.to >= 0) N[g.to] += q;
    cap[g.from] += C;
  }
  for (const auto& g : seg_) {
    const double pa = pressure(y, g.from), pb = pressure(y, g.to);
    double G = 1.0 / g.R, dG = 0.0, dC = 0.0;  // conductance and derivatives in p_s
    if (g.active) {
      const double ps = 0.5 * (pa + pb);
      double A, Ap, App;
      law_values(g.law, ps, A, Ap, App);
      const double k = 8.0 * units::pi * mu_ * g.length;
      G = A * A / k;
      dG = 2.0 * A * Ap / k;
      dC = g.length * App;
    }
    const double dq_da = G + 0.5 * (pa - pb) * dG, dq_db = -G + 0.5 * (pa - pb) * dG;
    const int a = g.from, b = g.to;
    J(a, a) -= dq_da / cap[a];
    if (b >= 0) {
      J(a, b) -= dq_db / cap[a];
      J(b, a) += dq_da / cap[b];
      J(b, b) += dq_db / cap[b];
    }
    if (dC != 0.0) {  // the upstream node's capacitance depends on p_s = (P_a + P_b)/2
      const double w = -N[a] / (cap[a] * cap[a]) * 0.5 * dC;
      J(a, a) += w;
      if (b >= 0) J(a, b) += w;
    }
  }
}

SegmentState Network::file_segment_state(int s, const Eigen::VectorXd& sample) const {
  const Seg& g = seg_[s];
  const Eigen::Index i = static_cast<Eigen::Index>(FileNetwork::kSampleValues) * s;
  SegmentState st{};
  st.p_up = sample[i];
  st.p_down = sample[i + 1];
  st.q_up = sample[i + 2];
  st.q_down = sample[i + 3];
  st.p = 0.5 * (st.p_up + st.p_down);
  st.q = 0.5 * (st.q_up + st.q_down);
  st.area = g.law.area(st.p);
  st.resistance = segment_resistance(mu_, g.length, st.area);
  st.compliance = segment_compliance(g.length, g.law.darea_dp(st.p));
  st.radius = std::sqrt(st.area / units::pi);
  st.tau = wall_shear_stress(mu_, st.q, st.area);
  return st;
}

SegmentState Network::segment_state(int s, const Eigen::VectorXd& y, const Eigen::VectorXd& f) const {
  if (file_) return file_segment_state(s, y);
  const Seg& g = seg_[s];
  SegmentState st{};
  st.p_up = pressure(y, g.from);
  st.p_down = pressure(y, g.to);
  st.p = 0.5 * (st.p_up + st.p_down);
  st.resistance = g.R;
  st.compliance = g.C;
  st.area = std::numeric_limits<double>::quiet_NaN();
  if (g.active) {
    st.area = g.law.area(st.p);
    st.resistance = segment_resistance(mu_, g.length, st.area);
    st.compliance = segment_compliance(g.length, g.law.darea_dp(st.p));
  }
  st.q_down = (st.p_up - st.p_down) / st.resistance;
  st.q_up = st.q_down + st.compliance * f[g.from];
  st.q = 0.5 * (st.q_up + st.q_down);
  st.radius = g.active ? std::sqrt(st.area / units::pi) : std::numeric_limits<double>::quiet_NaN();
  st.tau = g.active ? wall_shear_stress(mu_, st.q, st.area) : std::numeric_limits<double>::quiet_NaN();
  return st;
}

namespace {
// The steady state dy/dt = f(y) = 0 as a nonlinear::NewtonSolver problem: residual f (node by node N / cap),
// Jacobian df/dy (dense: a handful of nodes), the flow balance ||N||_2 as the line-search merit.
struct SteadyStateProblem {
  SteadyStateProblem(const Network& n, double q) : net(n), inflow(q) {}
  const Network& net;
  double inflow;
  Eigen::MatrixXd J;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  Eigen::VectorXd N;
  bool residual(const Eigen::VectorXd& y, Eigen::VectorXd& f) {
    net.rhs(inflow, y, f);
    return true;  // finiteness is checked by the solver and the line searches
  }
  bool update_jacobian(const Eigen::VectorXd& y) {
    net.jacobian(inflow, y, J);
    lu.compute(J);
    return true;  // a singular J shows as a non-finite step
  }
  void solve(const Eigen::VectorXd& f, Eigen::VectorXd& dy) { dy = lu.solve(-f); }
  double norm(const Eigen::VectorXd& v) const { return v.lpNorm<Eigen::Infinity>(); }
  double merit(const Eigen::VectorXd& y) {
    net.flow_balance(inflow, y, N);
    return N.allFinite() ? N.norm() : std::numeric_limits<double>::infinity();
  }
};
constexpr double kIncrementTolerance = 1e-10;  // alpha |dy|_inf < 1e-10 max(1, |y|_inf)
}  // namespace

// Plain Newton on f from P_out (full steps; a step that leaves the domain where the laws are finite is halved, up
// to 30 times): the steady state if it converges within max_iterations, else std::nullopt.
std::optional<Eigen::VectorXd> Network::plain_newton(double inflow, int max_iterations) const {
  namespace nl = nonlinear;
  Eigen::VectorXd y = Eigen::VectorXd::Constant(num_states(), p_out_);
  SteadyStateProblem problem(*this, inflow);
  nl::NewtonSolver<nl::FiniteBacktracking, nl::EveryIteration, nl::StepIncrement> newton(
      {max_iterations}, nl::FiniteBacktracking(30), {}, {kIncrementTolerance});
  if (newton.solve(problem, y).converged()) return y;
  return std::nullopt;
}

// Newton on f from P_out with a backtracking (Armijo) line search on the residual norm ||N||_2 (ArmijoBacktracking:
// a step s dy is accepted when ||N(y + s dy)|| <= (1 - c s) ||N(y)||, c = 1e-4, else s is halved, down to 1/1024;
// a full step below the convergence test is taken, the residual is at round-off there). The merit is the flow
// balance, not f: f divides by the node capacitances, which differ by orders of magnitude (0.5 and 0.001
// mL/mmHg in the default network), and a search on ||f|| crawls there in steps of 1/256 (measured). For constant
// capacitances the Newton direction of f is a descent direction of ||N||. A step that leaves the domain where the
// laws are finite counts as not decreasing.
Eigen::VectorXd Network::line_search_newton(double inflow) const {
  namespace nl = nonlinear;
  constexpr int kMaxIterations = 100;
  constexpr double kArmijo = 1e-4, kMinStep = 1.0 / 1024.0;
  Eigen::VectorXd y = Eigen::VectorXd::Constant(num_states(), p_out_);
  SteadyStateProblem problem(*this, inflow);
  nl::NewtonSolver<nl::ArmijoBacktracking, nl::EveryIteration, nl::StepIncrement> newton(
      {kMaxIterations}, nl::ArmijoBacktracking(kArmijo, kMinStep), {}, {kIncrementTolerance});
  const nl::Result r = newton.solve(problem, y);
  switch (r.status) {
    case nl::Status::Converged: return y;
    case nl::Status::NotAdmissible:
    case nl::Status::Singular:
      throw SolverError("network steady state: the Newton step is not finite at iteration " +
                        std::to_string(r.iterations) + " (singular Jacobian or non-finite residual)");
    case nl::Status::LineSearchFailed: {
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "network steady state: the Newton line search stalled at iteration %d (flow-balance residual "
                    "%.3e m^3/s not reduced by any step down to %g of the Newton step; largest node pressure "
                    "%.4g mmHg)",
                    r.iterations, r.merit, kMinStep, y.lpNorm<Eigen::Infinity>() / units::mmHg);
      throw SolverError(buf);
    }
    case nl::Status::MaxIterations: break;
  }
  throw SolverError("network steady state: Newton with line search did not converge in " +
                    std::to_string(kMaxIterations) + " iterations");
}

Eigen::VectorXd Network::steady_state(double inflow) const {
  if (file_) throw InternalError("Network::steady_state: a network file's steady state is the element engine's");
  require_laws();
  // dy/dt = 0 <=> N(y) = 0 (the node flow balances; f = N / cap has the same roots). Plain Newton from P_out
  // converges on physiological networks in about 7 iterations although its first step raises the residual
  // (default network: ||N|| x7, ||f|| x2600), so any monotone line search would change their path (and, through
  // CVODE's adaptive steps, the studies' answers at the 1e-5 level: measured). It runs first, as before; where it
  // does not converge in kPlainIterations (a very stiff lumen law, a sigmoid that opens over a few mmHg, makes
  // it cycle between the closed and the open branch), the line-search Newton starts again from P_out.
  constexpr int kPlainIterations = 25;
  if (std::optional<Eigen::VectorXd> y = plain_newton(inflow, kPlainIterations)) return *y;
  return line_search_newton(inflow);
}

}  // namespace vasotone
