#include "runtime/global/network.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "common/errors.h"
#include "common/newton.h"
#include "runtime/global/file_network.h"
#include "runtime/network/active_vessel.h"
#include "runtime/network/factory.h"
#include "runtime/network/model.h"

namespace vasotone {

namespace nw = network;

namespace {

std::unique_ptr<nw::Element> element(const std::string& name, const std::string& kind,
                                     std::map<std::string, nw::BlockValue> values) {
  nw::BlockValues v(name, kind, std::move(values));
  return nw::make_element(v);
}

// A segment as an element in SI units: an ActiveVessel (its law until set_surrogate: Table 4's basal Eq. 27) or a
// BloodVesselCRL (R, C; the capacitance at the upstream node, as Eq. 2).
std::unique_ptr<nw::Element> segment_element(const std::string& name, const SegmentParams& s, double mu) {
  if (s.active)
    return element(name, "ActiveVessel",
                   {{"length_m", {{s.length}}},
                    {"viscosity_Pa_s", {{mu}}},
                    {"pressure_unit_Pa", {{1.0}}},
                    {"flow_unit_m3_per_s", {{1.0}}}});
  return element(name, "BloodVesselCRL", {{"R_poiseuille", {{s.resistance}}}, {"C", {{s.compliance}}}});
}

std::string junction_name(const std::string& node) { return "node/" + node; }

// The TOML network as a NetworkModel (docs/network.md "TOML networks"): the segments by name, a NORMAL_JUNCTION
// "node/NAME" at every node, the FLOW boundary condition "bc/inflow" into the inlet node's junction (Q = 0 here:
// the node ODE takes Q_h(t) as its argument) and the PRESSURE boundary condition "bc/outlet" at P_out after the
// outlet node's junction. Segment names hold no '/' (validate), so the names cannot clash.
std::unique_ptr<nw::NetworkModel> translate(const NetworkParams& net, double mu) {
  auto m = std::make_unique<nw::NetworkModel>();
  std::set<std::string> nodes;
  for (const auto& [name, s] : net.segments) {
    m->add(segment_element(name, s, mu));
    nodes.insert(s.from);
    nodes.insert(s.to);
  }
  for (const std::string& n : nodes) m->add(element(junction_name(n), "NORMAL_JUNCTION", {}));
  m->add(element("bc/inflow", "FLOW", {{"Q", {{0.0}}}}));
  m->add(element("bc/outlet", "PRESSURE", {{"P", {{net.outlet_pressure}}}}));
  m->connect("bc/inflow", junction_name(net.inlet_node));
  for (const auto& [name, s] : net.segments) {
    m->connect(junction_name(s.from), name);
    m->connect(name, junction_name(s.to));
  }
  m->connect(junction_name(net.outlet_node), "bc/outlet");
  m->finalize();
  return m;
}

}  // namespace

Network::Network(const Parameters& p) : spec_(p.network), p_out_(p.network.outlet_pressure), mu_(p.blood.viscosity) {
  validate(p);
  if (!p.network.file.empty()) {
    file_ = std::make_shared<const FileNetwork>(p);
    build_file_segments();
  } else {
    build();
  }
}

Network::Network(const Network& o) : spec_(o.spec_), file_(o.file_), p_out_(o.p_out_), mu_(o.mu_) {
  if (file_)
    build_file_segments();
  else
    build();
  for (std::size_t s = 0; s < seg_.size(); ++s) {
    seg_[s].has_law = o.seg_[s].has_law;
    if (seg_[s].law_holder) seg_[s].law_holder->set_law(o.seg_[s].law_holder->law());
  }
}

Network& Network::operator=(const Network& o) {
  if (this != &o) *this = Network(o);
  return *this;
}

Network::Network(Network&&) noexcept = default;
Network& Network::operator=(Network&&) noexcept = default;
Network::~Network() = default;

// A network file's active segments: their own ActiveVessel elements in SI (the lumen law; the file's model is
// FileNetwork's), so that segment_state evaluates the same element law.
void Network::build_file_segments() {
  for (std::size_t s = 0; s < file_->active().size(); ++s) {
    const std::string& name = file_->active()[s];
    SegmentParams sp = spec_.segments.at(name);
    sp.length = file_->lengths()[s];
    file_vessels_.emplace_back(static_cast<nw::ActiveVessel*>(segment_element(name, sp, mu_).release()));
    Seg g;
    g.active = true;
    g.element = g.law_holder = file_vessels_.back().get();
    seg_.push_back(g);
    names_.push_back(name);
  }
}

void Network::build() {
  model_ = translate(spec_, mu_);
  std::map<std::string, int> index;
  auto node = [&](const std::string& n) {
    if (n == spec_.outlet_node) return -1;
    auto it = index.find(n);
    if (it != index.end()) return it->second;
    const int k = static_cast<int>(free_nodes_.size());
    free_nodes_.push_back(n);
    index[n] = k;
    return k;
  };
  node(spec_.inlet_node);  // the inlet is state 0
  for (const auto& [name, s] : spec_.segments) {
    Seg g;
    g.from = node(s.from);
    g.to = node(s.to);
    g.active = s.active;
    nw::Element* e = model_->find(name);
    VASOTONE_EXPECT(e && e->eliminable());  // the node ODE needs every segment's rows solved by its element
    g.element = e;
    if (s.active) g.law_holder = dynamic_cast<nw::ActiveVessel*>(e);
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

std::unique_ptr<nw::NetworkModel> Network::element_model() const {
  if (file_) throw InternalError("Network::element_model: a network file's model is FileNetwork's");
  auto m = translate(spec_, mu_);
  for (std::size_t s = 0; s < seg_.size(); ++s)
    if (seg_[s].law_holder) dynamic_cast<nw::ActiveVessel&>(*m->find(names_[s])).set_law(seg_[s].law_holder->law());
  return m;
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

const Surrogate& Network::surrogate(int segment) const {
  static const Surrogate none;  // a passive segment has no lumen law
  const nw::ActiveVessel* a = seg_[segment].law_holder;
  return a ? a->law() : none;
}

void Network::set_surrogate(int segment, const Surrogate& s) {
  const Eq27& k = s.coefficients;
  if (!(k.c > 0) || !std::isfinite(k.a) || !std::isfinite(k.b) || !std::isfinite(k.d))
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
  if (!seg_[segment].law_holder) throw InputError("segment '" + names_[segment] + "' is passive: it has no A(p) law");
  seg_[segment].law_holder->set_law(s);
  seg_[segment].has_law = true;
}

void Network::require_laws() const {
  for (std::size_t s = 0; s < seg_.size(); ++s)
    if (seg_[s].active && !seg_[s].has_law)
      throw InputError("segment '" + names_[s] + "' is active but has no A(p) law");
}

// The junctions' flow rows with every segment's rows solved by its element (Element::eliminate): at node n,
// sum of the segments' Q_in leaving n = sum of their Q_out arriving + [n = inlet] Q_h, with Q_in = Q_out + C dP_n/dt.
void Network::balance(double inflow, const Eigen::VectorXd& y, double* N, double* cap) const {
  const int n = num_states();
  std::fill(N, N + n, 0.0);
  std::fill(cap, cap + n, 0.0);
  N[inlet_] += inflow;
  nw::Elimination e;
  for (const auto& g : seg_) {
    g.element->eliminate(pressure(y, g.from), pressure(y, g.to), false, e);
    N[g.from] -= e.flow_out;
    if (g.to >= 0) N[g.to] += e.flow_out;
    cap[g.from] += e.capacitance;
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

void Network::jacobian(double inflow, const Eigen::VectorXd& y, Eigen::MatrixXd& J) const {
  // f_r = N_r / cap_r  =>  df_r/dy_c = dN_r/dy_c / cap_r - N_r dcap_r/dy_c / cap_r^2, with the segments' eliminated
  // rows and their derivatives (Element::eliminate). First pass: N, cap and every segment's elimination; second
  // pass: its entries. No allocation beyond J itself for up to 64 nodes and segments (this runs every Newton
  // iteration of the implicit steppers).
  const int n = num_states(), m = static_cast<int>(seg_.size());
  J.setZero(n, n);
  double N_small[64], cap_small[64];
  nw::Elimination el_small[64];
  std::vector<double> N_big, cap_big;
  std::vector<nw::Elimination> el_big;
  double* N = N_small;
  double* cap = cap_small;
  nw::Elimination* el = el_small;
  if (n > 64) {
    N_big.assign(static_cast<std::size_t>(n), 0.0);
    cap_big.assign(static_cast<std::size_t>(n), 0.0);
    N = N_big.data();
    cap = cap_big.data();
  }
  if (m > 64) {
    el_big.resize(static_cast<std::size_t>(m));
    el = el_big.data();
  }
  std::fill(N, N + n, 0.0);
  std::fill(cap, cap + n, 0.0);
  N[inlet_] += inflow;
  for (int s = 0; s < m; ++s) {
    const Seg& g = seg_[s];
    g.element->eliminate(pressure(y, g.from), pressure(y, g.to), true, el[s]);
    N[g.from] -= el[s].flow_out;
    if (g.to >= 0) N[g.to] += el[s].flow_out;
    cap[g.from] += el[s].capacitance;
  }
  for (int s = 0; s < m; ++s) {
    const Seg& g = seg_[s];
    const nw::Elimination& e = el[s];
    const int a = g.from, b = g.to;
    J(a, a) -= e.dflow_dp_in / cap[a];
    if (b >= 0) {
      J(a, b) -= e.dflow_dp_out / cap[a];
      J(b, a) += e.dflow_dp_in / cap[b];
      J(b, b) += e.dflow_dp_out / cap[b];
    }
    if (e.dcapacitance_dp != 0.0) {  // the upstream node's capacitance depends on p_s = (P_a + P_b)/2
      const double w = -N[a] / (cap[a] * cap[a]) * 0.5 * e.dcapacitance_dp;
      J(a, a) += w;
      if (b >= 0) J(a, b) += w;
    }
  }
}

SegmentState Network::file_segment_state(int s, const Eigen::VectorXd& sample) const {
  const Eigen::Index i = static_cast<Eigen::Index>(FileNetwork::kSampleValues) * s;
  SegmentState st{};
  st.p_up = sample[i];
  st.p_down = sample[i + 1];
  st.q_up = sample[i + 2];
  st.q_down = sample[i + 3];
  st.p = 0.5 * (st.p_up + st.p_down);
  st.q = 0.5 * (st.q_up + st.q_down);
  nw::Elimination e;
  seg_[s].element->eliminate(st.p_up, st.p_down, false, e);
  st.area = e.area;
  st.resistance = e.resistance;
  st.compliance = e.capacitance;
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
  nw::Elimination e;
  g.element->eliminate(st.p_up, st.p_down, false, e);
  st.area = e.area;  // NaN for a passive segment
  st.resistance = e.resistance;
  st.compliance = e.capacitance;
  st.q_down = e.flow_out;
  st.q_up = e.flow_in(f[g.from]);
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
      throw SolverError(fmt::format(
          "network steady state: the Newton line search stalled at iteration {} (flow-balance residual {:.3e} m^3/s "
          "not reduced by any step down to {:g} of the Newton step; largest node pressure {:.4g} mmHg)",
          r.iterations, r.merit, kMinStep, y.lpNorm<Eigen::Infinity>() / units::mmHg));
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
