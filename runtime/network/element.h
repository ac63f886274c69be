#pragma once
// One element of the 0D network (svZeroDSolver's Block is the model; docs/network.md). An element owns a set of
// residual rows of the DAE  E y' + F y + c + c_y = 0  (runtime/network/dae_system.h) and may own internal
// unknowns; its ends are nodes, each with a flow (positive from the upstream block to the downstream one) and a
// pressure. The updates are separate and each writes only the element's own rows:
//   update_constant  once per mode (the steady start or the unsteady run): entries that never change;
//   update_time      once per time step, at the time the residual is taken: time-dependent entries and sources;
//   update_solution  once per Newton iterate, for nonlinear elements: c_y and its derivatives D_y, D_yd.
// The assembler never knows which kinds exist; the factory (runtime/network/factory.h) maps kinds to classes.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "runtime/network/dae_system.h"
#include "runtime/network/time_series.h"

namespace vasotone::network {

// A connection between two blocks, named "UP:DOWN", with its two unknowns.
struct Node {
  std::string name;
  int up = -1, down = -1;        // the blocks it joins (element indices in the model)
  int flow = -1, pressure = -1;  // indices into y
};

// What the updates need to know about the run.
struct Context {
  double time = 0.0;    // the time the residual is taken at (t_n + alpha_f dt in generalized-alpha)
  bool steady = false;  // the steady start: time series at their means, steady rows where a kind has them
  double period = 1.0;  // the cardiac period
};

enum class Category { Vessel, Junction, Boundary };

// The per-element elimination behind the node-pressure ODE (runtime/global/network.h: the TOML networks,
// docs/network.md "TOML networks"). A vessel with its capacitance at the inlet and no inductance or stenosis has, at
// given end pressures, rows linear in its flows and in dP_in/dt:
//   r0 = P_in - P_out - R(p) Q_out = 0,   r1 = Q_in - Q_out - C(p) dP_in/dt = 0,   p = (P_in + P_out)/2,
// solved by the element: Q_out = (P_in - P_out)/R and Q_in = Q_out + C dP_in/dt. With derivatives, in the
// conductance G = 1/R: Q_out = G (P_in - P_out), dQ_out/dP_in = G + (P_in - P_out) G'(p)/2, dQ_out/dP_out =
// -G + (P_in - P_out) G'(p)/2, dC/dP_in = dC/dP_out = C'(p)/2 (the two forms of Q_out agree to round-off; the
// conductance form is the arithmetic of the node ODE's Jacobian, which CVODE's step choices are sensitive to:
// docs/network.md "TOML networks"). The node ODE sums these over the junctions' flow rows.
struct Elimination {  // every field set by Element::eliminate (no initialisers: a scratch array costs nothing)
  double resistance, capacitance;       // R(p), C(p) (the element's units)
  double flow_out;                      // Q_out
  double conductance, dconductance_dp;  // G(p), G'(p) (with derivatives, else 0)
  double dflow_dp_in, dflow_dp_out;     // of Q_out (with derivatives, else 0)
  double dcapacitance_dp;               // C'(p) (with derivatives, else 0)
  double area;                          // the lumen area A(p) (m^2) where the kind has one, else NaN
  double flow_in(double dp_in_dt) const { return flow_out + capacitance * dp_in_dt; }  // Q_in from r1
};
// The elimination of a vessel of that form from R(p), C(p) and, with `derivatives`, G(p) = 1/R(p), G'(p), C'(p)
// (all fields but area).
inline void eliminate_vessel(double p_in, double p_out, double R, double C, double G, double dG, double dC,
                             bool derivatives, Elimination& e) {
  e.resistance = R;
  e.capacitance = C;
  if (!derivatives) {
    e.flow_out = (p_in - p_out) / R;
    e.conductance = e.dconductance_dp = e.dflow_dp_in = e.dflow_dp_out = e.dcapacitance_dp = 0.0;
    return;
  }
  e.conductance = G;
  e.dconductance_dp = dG;
  e.flow_out = (p_in - p_out) * G;
  e.dflow_dp_in = G + 0.5 * (p_in - p_out) * dG;
  e.dflow_dp_out = -G + 0.5 * (p_in - p_out) * dG;
  e.dcapacitance_dp = dC;
}

// Two ends an element holds at one pressure with no resistance, inductance or stenosis between them (a lossless
// junction, a vessel with R = L = S = 0); `key` names the parameter that would make it lossy. A loop of such
// links leaves the flows around it undetermined (NetworkModel::finalize refuses it).
struct Short {
  const Node *a, *b;
  std::string key;
};

class Element {
 public:
  Element(std::string name, std::string kind) : name_(std::move(name)), kind_(std::move(kind)) {}
  virtual ~Element() = default;
  Element(const Element&) = delete;
  Element& operator=(const Element&) = delete;

  const std::string& name() const { return name_; }
  const std::string& kind() const { return kind_; }
  virtual Category category() const = 0;
  // Empty if the element can take `inlets` upstream and `outlets` downstream nodes, else what is wrong.
  virtual std::string check_ends(int inlets, int outlets) const = 0;
  // Rows and internal unknowns (names without the ":<block>" suffix, e.g. "pressure_c").
  virtual int equations() const = 0;
  virtual std::vector<std::string> internal_names() const { return {}; }
  virtual bool nonlinear() const { return false; }

  virtual void update_constant(DaeSystem&, const Context&) const {}
  virtual void update_time(DaeSystem&, const Context&) const {}
  virtual void update_solution(DaeSystem&, const Context&, const Eigen::VectorXd& /*y*/,
                               const Eigen::VectorXd& /*yd*/) const {}
  // Called once with the state the unsteady run starts from (after the steady start): CORONARY's P_cim0.
  virtual void initialise(const Context&, const Eigen::VectorXd& /*y*/, const Eigen::VectorXd& /*yd*/) {}

  // Time series of the element (span checks, the cardiac period) and the RCR time constant Rd C (the cycle count
  // of use_cycle_to_cycle_error); 0 for kinds without one.
  virtual std::vector<const TimeSeries*> series() const { return {}; }
  virtual double windkessel_time_constant() const { return 0.0; }
  // Whether the element's rows fix the pressure level: hold a pressure to a given value (PRESSURE's P(t),
  // RESISTANCE's and RCR's Pd, CORONARY's P_v and Pim), not only differences and derivatives of pressures as the
  // vessels and junctions do. In a connected part of the network without one, a solution shifted by a constant
  // pressure is a solution too (unreferenced_pressure_level, runtime/network/model.h).
  virtual bool fixes_pressure_level() const { return false; }
  virtual std::vector<Short> shorts() const { return {}; }
  // The elimination above: whether the kind's rows have that form (with its parameters), and the solved rows at
  // end pressures P_in, P_out (InternalError for a kind without it); the derivatives only with `derivatives`.
  virtual bool eliminable() const { return false; }
  virtual void eliminate(double p_in, double p_out, bool derivatives, Elimination& e) const;

  // Set by the Network when it is finalised.
  void attach(std::vector<const Node*> inlets, std::vector<const Node*> outlets, int first_row, int first_internal) {
    in_ = std::move(inlets);
    out_ = std::move(outlets);
    row0_ = first_row;
    var0_ = first_internal;
  }
  const std::vector<const Node*>& inlets() const { return in_; }
  const std::vector<const Node*>& outlets() const { return out_; }
  int first_row() const { return row0_; }

 protected:
  int row(int k) const { return row0_ + k; }
  int internal(int k) const { return var0_ + k; }
  // The single node of a boundary element, whichever side it is on.
  const Node& end() const { return in_.empty() ? *out_[0] : *in_[0]; }
  static void set(DaeSystem::Matrix& M, int i, int j, double v) { M.coeffRef(i, j) = v; }

  std::vector<const Node*> in_, out_;

 private:
  std::string name_, kind_;
  int row0_ = -1, var0_ = -1;
};

std::string expect_ends(int inlets, int outlets, int want_in, int want_out);  // "" or the message
std::string expect_one_end(int inlets, int outlets);

}  // namespace vasotone::network
