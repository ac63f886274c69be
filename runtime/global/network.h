#pragma once
// The global 0D model (paper Sect. 2.1, Eq. 1-2, 30): a network of vessel segments between named nodes.
// Each segment s carries its compliance C_s at its upstream node and its resistance R_s between its
// nodes, so for every free node n (all but the outlet, held at P_out):
//     (sum_{s from n} C_s) dP_n/dt = sum_{s to n} Q_s^- - sum_{s from n} Q_s^- + [n = inlet] Q_h(t),
// with Q_s^- = (P_s^+ - P_s^-)/R_s and Q_s^+ = Q_s^- + C_s dP_s^+/dt (the split at a junction).
// Active segments take R_s(p_s), C_s(p_s) from their lumen law A(p_s), p_s = (P_s^+ + P_s^-)/2.
// For the paper's three-segment chain this is exactly Eq. 30.
//
// The network is a network of the elements (runtime/network/, docs/network.md "TOML networks"): the config becomes a
// NetworkModel in SI units whose segments are BloodVesselCRL elements (R, C; the capacitance at the upstream node)
// or ActiveVessel elements (the lumen law, set_surrogate), with a NORMAL_JUNCTION at every node, the heart's inflow
// a FLOW boundary condition at the inlet node's junction (its Q(t) is the study's Inflow, the argument Q_h of
// rhs / jacobian) and the outlet node's junction a PRESSURE boundary condition at P_out. The node ODE above is
// that DAE with its flows eliminated: each segment's rows solved by the element (Element::eliminate, Q^- and Q^+
// from the end pressures), summed by the junctions' flow rows; the element law is nowhere else.
//
// Config example (the default network):
//   [network.segments.upstream]   from = "heart"        to = "active_inlet"  resistance_mmHg_s_per_mL = 0.1
//                                 compliance_mL_per_mmHg = 0.5
//   [network.segments.active]     from = "active_inlet" to = "active_outlet" active = true  length_cm = 30
//   [network.segments.downstream] from = "active_outlet" to = "venous"       resistance_mmHg_s_per_mL = 1
//                                 compliance_mL_per_mmHg = 0.001
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "common/parameters.h"
#include "common/surrogate.h"

namespace vasotone {

// Instantaneous quantities of one segment.
struct SegmentState {
  double p_up, p_down;    // P_s^+, P_s^-
  double q_up, q_down;    // Q_s^+, Q_s^-
  double p, q;            // p_s, q_s (means of the ends)
  double area;            // A_s(p_s)
  double resistance, compliance;
  double radius;          // sqrt(A/pi)
  double tau;             // Eq. 3 wall shear stress
};

class FileNetwork;
namespace network {
class NetworkModel;
class Element;
class ActiveVessel;
}  // namespace network

// With network.file set the network is the file's (runtime/global/file_network.h): its segments are the active vessels
// (p.network.segments order), solve_periodic runs on the element engine, and a sample y of a PeriodicSolution holds
// P_in, P_out, Q_in, Q_out of every active segment (SI) instead of node pressures; rhs, jacobian and steady_state
// are the TOML network's only.
class Network {
 public:
  explicit Network(const Parameters& p);
  // Copies rebuild the elements (each copy holds its own laws).
  Network(const Network& other);
  Network& operator=(const Network& other);
  Network(Network&&) noexcept;
  Network& operator=(Network&&) noexcept;
  ~Network();

  bool from_file() const { return file_ != nullptr; }
  const FileNetwork& file_network() const { return *file_; }

  int num_states() const { return static_cast<int>(free_nodes_.size()); }
  const std::vector<std::string>& node_names() const { return free_nodes_; }
  const std::vector<std::string>& segment_names() const { return names_; }
  std::vector<int> active_segments() const;
  int segment_index(const std::string& name) const;  // InputError if unknown
  double outlet_pressure() const { return p_out_; }

  // Active segment law (Eq. 27). Every active segment needs one before the network is evaluated.
  void set_surrogate(int segment, const Surrogate& s);
  const Surrogate& surrogate(int segment) const;
  void require_laws() const;  // InputError naming the first active segment without a law

  // dy/dt = f(y; Q_h) and its Jacobian df/dy (analytic), y = free-node pressures (Pa).
  void rhs(double inflow, const Eigen::VectorXd& y, Eigen::VectorXd& f) const;
  void jacobian(double inflow, const Eigen::VectorXd& y, Eigen::MatrixXd& J) const;
  // The node flow balances N(y) (m^3/s): f = N / cap, node by node (the steady state's residual).
  void flow_balance(double inflow, const Eigen::VectorXd& y, Eigen::VectorXd& N) const;
  // Segment quantities at a state (f = rhs at that state, needed for Q^+).
  SegmentState segment_state(int segment, const Eigen::VectorXd& y, const Eigen::VectorXd& f) const;
  // The steady state under a constant inflow (dy/dt = 0): plain Newton from P_out, and where it does not converge
  // in 25 iterations, Newton with a backtracking line search on the flow-balance residual norm; SolverError when
  // the search stalls (no decrease down to 1/1024 of the Newton step) or after 100 iterations.
  Eigen::VectorXd steady_state(double inflow) const;
  // A NetworkModel of the TOML network (SI) like the one the node ODE evaluates, its active elements with the
  // current laws (a fresh copy: to check the node ODE against the DAE rows; docs/network.md "TOML networks").
  // InternalError for a network file.
  std::unique_ptr<network::NetworkModel> element_model() const;

 private:
  struct Seg {
    int from = -1, to = -1;  // node indices; -1 = outlet (TOML networks)
    bool active = false, has_law = false;
    const network::Element* element = nullptr;    // its element (the model's; a network file's: its own)
    network::ActiveVessel* law_holder = nullptr;  // the same element where it holds a law (active segments)
  };
  double pressure(const Eigen::VectorXd& y, int node) const { return node < 0 ? p_out_ : y[node]; }
  void build();
  void build_file_segments();
  // N and the node capacitances cap at y (arrays of num_states()); rhs is N / cap.
  void balance(double inflow, const Eigen::VectorXd& y, double* N, double* cap) const;
  std::optional<Eigen::VectorXd> plain_newton(double inflow, int max_iterations) const;
  Eigen::VectorXd line_search_newton(double inflow) const;
  SegmentState file_segment_state(int segment, const Eigen::VectorXd& sample) const;
  NetworkParams spec_;  // what the elements are built from (copies rebuild them)
  std::vector<std::string> free_nodes_, names_;
  std::vector<Seg> seg_;
  std::unique_ptr<network::NetworkModel> model_;                      // TOML networks
  std::vector<std::unique_ptr<network::ActiveVessel>> file_vessels_;  // a network file's active segments (SI)
  std::shared_ptr<const FileNetwork> file_;  // the file's network (shared by copies; it holds no laws)
  int inlet_ = 0;
  double p_out_ = 0, mu_ = 0;
};

}  // namespace vasotone
