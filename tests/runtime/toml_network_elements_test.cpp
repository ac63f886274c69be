// The TOML network as a network of the elements (runtime/global/network.h, docs/network.md "TOML networks"): on a
// branched network with two active segments (one Eq. 27 law, one PCHIP law) and three segments into the outlet,
// the node ODE's f(y) against the node balance written out by hand from the lumen laws (common/surrogate.h), its
// Jacobian against central differences of that hand formula, and the node ODE's state (pressures, the eliminated
// flows, dP/dt = f) against the rows of the element DAE itself (every residual zero).
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "common/units.h"
#include "runtime/global/network.h"
#include "runtime/network/model.h"

using namespace vasotone;

namespace {

SegmentParams segment(const std::string& from, const std::string& to, double R_mmHg_s_per_mL, double C_mL_per_mmHg) {
  SegmentParams s;
  s.from = from;
  s.to = to;
  s.resistance = R_mmHg_s_per_mL * units::mmHg_s_per_mL;
  s.compliance = C_mL_per_mmHg * units::mL_per_mmHg;
  return s;
}

SegmentParams active(const std::string& from, const std::string& to, double length_m) {
  SegmentParams s;
  s.from = from;
  s.to = to;
  s.active = true;
  s.length = length_m;
  return s;
}

//   heart -a-> n1 -b(active)-> n2 -d-> venous
//               \-c(active)-> venous   n2 -e (no compliance)-> venous
Parameters branched() {
  Parameters p;
  p.network.segments.clear();
  p.network.segments["a"] = segment("heart", "n1", 0.1, 0.5);
  p.network.segments["b"] = active("n1", "n2", 0.2);
  p.network.segments["c"] = active("n1", "venous", 0.3);
  p.network.segments["d"] = segment("n2", "venous", 1.5, 0.02);
  p.network.segments["e"] = segment("n2", "venous", 3.0, 0.0);
  for (auto& [name, s] : p.network.segments) s.name = name;
  p.network.outlet_pressure = 7 * units::mmHg;
  return p;
}

// A PCHIP law through an Eq. 27 curve (the runtime's default kind of law).
Surrogate pchip_law(const Surrogate& fit) {
  std::vector<double> p, A;
  for (int k = 0; k <= 40; ++k) {
    p.push_back((10.0 + 5.0 * k) * units::mmHg);
    A.push_back(fit.area(p.back()));
  }
  return make_area_law(fit, p, A, SurrogateLaw::Pchip, "test");
}

// The node balance by hand: f_n = N_n / cap_n, N_n = sum_{s to n} Q_s - sum_{s from n} Q_s + [n = inlet] Q_h,
// cap_n = sum_{s from n} C_s, Q_s = (P_from - P_to) / R_s, R_s = 8 pi mu l / A(p)^2, C_s = l A'(p) (active).
struct HandNetwork {
  const Parameters& p;
  std::map<std::string, int> node;  // free nodes; the outlet is absent
  std::map<std::string, Surrogate> law;
  double pressure(const Eigen::VectorXd& y, const std::string& n) const {
    auto it = node.find(n);
    return it == node.end() ? p.network.outlet_pressure : y[it->second];
  }
  void flow_and_compliance(const std::string& name, const Eigen::VectorXd& y, double& Q, double& C) const {
    const SegmentParams& s = p.network.segments.at(name);
    const double pa = pressure(y, s.from), pb = pressure(y, s.to);
    double R = s.resistance;
    C = s.compliance;
    if (s.active) {
      const double pm = 0.5 * (pa + pb), A = law.at(name).area(pm);
      R = 8 * units::pi * p.blood.viscosity * s.length / (A * A);
      C = s.length * law.at(name).darea_dp(pm);
    }
    Q = (pa - pb) / R;
  }
  Eigen::VectorXd f(double Qh, const Eigen::VectorXd& y) const {
    Eigen::VectorXd N = Eigen::VectorXd::Zero(y.size()), cap = N;
    N[node.at(p.network.inlet_node)] += Qh;
    for (const auto& [name, s] : p.network.segments) {
      double Q, C;
      flow_and_compliance(name, y, Q, C);
      N[node.at(s.from)] -= Q;
      if (node.count(s.to)) N[node.at(s.to)] += Q;
      cap[node.at(s.from)] += C;
    }
    return N.cwiseQuotient(cap);
  }
};

HandNetwork hand(const Parameters& p, const Network& net) {
  HandNetwork h{p, {}, {}};
  for (int k = 0; k < net.num_states(); ++k) h.node[net.node_names()[k]] = k;
  for (int s : net.active_segments()) h.law[net.segment_names()[s]] = net.surrogate(s);
  return h;
}

}  // namespace

TEST_CASE("TOML network on the elements: f(y) and df/dy against the hand formula and its finite differences",
          "[network][elements]") {
  const Parameters p = branched();
  Network net(p);
  REQUIRE(net.num_states() == 3);
  Surrogate stiff = Surrogate::table4_basal();
  stiff.coefficients.a *= 0.6;
  stiff.coefficients.c *= 1.3;
  net.set_surrogate(net.segment_index("b"), Surrogate::table4_basal());
  net.set_surrogate(net.segment_index("c"), pchip_law(stiff));
  const HandNetwork h = hand(p, net);
  const double Qh = 60 * units::mL_per_s;
  for (const Eigen::Vector3d mmHg : {Eigen::Vector3d(110, 95, 40), Eigen::Vector3d(80, 78, 30)}) {
    const Eigen::VectorXd y = mmHg * units::mmHg;
    Eigen::VectorXd f;
    net.rhs(Qh, y, f);
    const Eigen::VectorXd f_hand = h.f(Qh, y);
    for (int k = 0; k < 3; ++k) CHECK(f[k] == Approx(f_hand[k]).epsilon(1e-12).margin(1e-12 * f_hand.norm()));
    Eigen::MatrixXd J;
    net.jacobian(Qh, y, J);
    const double step =
        1e-3 * units::mmHg;  // central differences: error ~ step^2 f''' (smooth laws), round-off ~ 1e-13 f / step
    for (int c = 0; c < 3; ++c) {
      Eigen::VectorXd yp = y, ym = y;
      yp[c] += step;
      ym[c] -= step;
      const Eigen::VectorXd fd = (h.f(Qh, yp) - h.f(Qh, ym)) / (2 * step);
      for (int r = 0; r < 3; ++r) CHECK(J(r, c) == Approx(fd[r]).epsilon(1e-6).margin(1e-7 * J.norm()));
    }
  }
}

TEST_CASE("TOML network on the elements: the node ODE's state satisfies every row of the element DAE",
          "[network][elements]") {
  const Parameters p = branched();
  Network net(p);
  net.set_surrogate(net.segment_index("b"), pchip_law(Surrogate::table4_basal()));
  net.set_surrogate(net.segment_index("c"), Surrogate::table4_basal());
  const HandNetwork h = hand(p, net);
  const double Qh = 45 * units::mL_per_s;
  const Eigen::VectorXd y = Eigen::Vector3d(105, 92, 50) * units::mmHg;
  Eigen::VectorXd f;
  net.rhs(Qh, y, f);
  std::unique_ptr<network::NetworkModel> m = net.element_model();
  // The DAE's unknowns from the node ODE: every connection's pressure is its node's, a segment's outlet flow is
  // (P_from - P_to)/R, its inlet flow that plus C dP_from/dt, the inflow Q_h, the outlet's flow what arrives there.
  auto toml_node = [&](const network::Element& e) {
    const std::string& n = e.name();
    return n.rfind("node/", 0) == 0 ? n.substr(5) : std::string();
  };
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m->size()), ud = u;
  auto node_pressure = [&](const std::string& n, double& P, double& dP) {
    const auto it = h.node.find(n);
    P = it == h.node.end() ? p.network.outlet_pressure : y[it->second];
    dP = it == h.node.end() ? 0.0 : f[it->second];
  };
  auto segment_flows = [&](const std::string& name, double& Q_in, double& Q_out) {
    double C;
    h.flow_and_compliance(name, y, Q_out, C);
    const auto it = h.node.find(p.network.segments.at(name).from);
    Q_in = Q_out + C * f[it->second];
  };
  double to_outlet = 0;
  for (const auto& [name, s] : p.network.segments)
    if (s.to == p.network.outlet_node) {
      double Q_in, Q_out;
      segment_flows(name, Q_in, Q_out);
      to_outlet += Q_out;
    }
  int flow_row = -1;
  for (const network::Node& n : m->nodes()) {
    const network::Element& up = *m->elements()[n.up];
    const network::Element& down = *m->elements()[n.down];
    const std::string junction = toml_node(up).empty() ? toml_node(down) : toml_node(up);
    REQUIRE(!junction.empty());  // every connection has a junction at one end
    node_pressure(junction, u[n.pressure], ud[n.pressure]);
    double Q_in, Q_out;
    if (up.kind() == "FLOW") {
      u[n.flow] = Qh;
      flow_row = up.first_row();
    } else if (down.kind() == "PRESSURE") {
      u[n.flow] = to_outlet;
    } else if (toml_node(up).empty()) {  // segment -> junction
      segment_flows(up.name(), Q_in, Q_out);
      u[n.flow] = Q_out;
    } else {  // junction -> segment
      segment_flows(down.name(), Q_in, Q_out);
      u[n.flow] = Q_in;
    }
  }
  REQUIRE(flow_row >= 0);
  m->update_time(0.0);
  m->update_solution(u, ud);
  const network::DaeSystem& sys = m->system();
  Eigen::VectorXd r;
  sys.residual(u, ud, r);
  const Eigen::VectorXd scale =
      (sys.E.cwiseAbs() * ud.cwiseAbs() + sys.F.cwiseAbs() * u.cwiseAbs()) + (sys.c.cwiseAbs() + sys.c_y.cwiseAbs());
  r[flow_row] -= Qh;  // the FLOW row's Q is the node ODE's argument Q_h (the model holds 0)
  for (int i = 0; i < m->size(); ++i) CHECK(std::abs(r[i]) <= 1e-12 * scale[i] + 1e-300);
}

TEST_CASE("TOML network on the elements: a copy holds its own laws", "[network][elements]") {
  const Parameters p = branched();
  Network net(p);
  const int b = net.segment_index("b"), c = net.segment_index("c");
  net.set_surrogate(b, Surrogate::table4_basal());
  net.set_surrogate(c, Surrogate::table4_basal());
  Network copy = net;
  Surrogate other = Surrogate::table4_basal();
  other.coefficients.a *= 1.5;
  copy.set_surrogate(b, other);
  REQUIRE(net.surrogate(b).coefficients.a == Surrogate::table4_basal().coefficients.a);
  REQUIRE(copy.surrogate(b).coefficients.a == other.coefficients.a);
  REQUIRE(copy.surrogate(c).coefficients.a == net.surrogate(c).coefficients.a);
  const Eigen::VectorXd y = Eigen::Vector3d(100, 90, 45) * units::mmHg;
  Eigen::VectorXd f0, f1;
  net.rhs(1e-4, y, f0);
  copy.rhs(1e-4, y, f1);
  REQUIRE(f0 != f1);
  copy.require_laws();
  REQUIRE_THROWS(Network(p).require_laws());
}
