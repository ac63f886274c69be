#pragma once
// The network as a DAE: its elements (in the peer's block order: vessels, boundary conditions, junctions), the
// nodes their connections make, the unknowns (every node's flow and pressure, in connection order, then the
// elements' internal unknowns in element order) and the assembled system (docs/network.md).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "runtime/network/dae_system.h"
#include "runtime/network/element.h"

namespace vasotone::network {

struct State {
  Eigen::VectorXd y, yd;
};

class NetworkModel {
 public:
  // InputError on a duplicate name.
  Element& add(std::unique_ptr<Element> e);
  // A node from block `up` to block `down` (names checked in finalize()).
  void connect(const std::string& up, const std::string& down);
  // Nodes, unknowns, rows and the sparsity pattern. InputError naming the block on a dangling or one-sided
  // connection (an unknown name, ends a kind cannot take).
  void finalize();

  int size() const { return sys_.size(); }
  const std::vector<std::string>& variables() const { return variables_; }
  const std::vector<std::unique_ptr<Element>>& elements() const { return elements_; }
  const Element* find(const std::string& name) const;
  Element* find(const std::string& name);
  int variable(const std::string& name) const;  // -1 if none
  const std::vector<Node>& nodes() const { return nodes_; }

  double period() const { return period_; }
  void set_period(double T) { period_ = T; }
  // The largest RCR time constant Rd C (0 without RCR outlets) and whether there is an RCR outlet.
  double largest_windkessel_time_constant() const;
  bool has_windkessel() const;
  // The connected parts of the network (blocks joined through their nodes), each as its element indices in element
  // order, the parts in the order of their first element.
  std::vector<std::vector<int>> connected_parts() const;

  // The updates (runtime/network/element.h): a mode switch re-assembles the constant entries.
  void set_mode(bool steady);
  bool steady() const { return steady_; }
  void update_time(double t);
  void update_solution(const Eigen::VectorXd& y, const Eigen::VectorXd& yd);
  void initialise(const State& s, bool after_steady_start);
  const DaeSystem& system() const { return sys_; }

 private:
  Context context(double t) const { return Context{t, steady_, period_}; }
  std::vector<std::unique_ptr<Element>> elements_;
  std::map<std::string, int> index_;
  std::vector<std::pair<std::string, std::string>> connections_;
  std::vector<Node> nodes_;
  std::vector<std::string> variables_;
  std::map<std::string, int> variable_index_;
  void refuse_lossless_loops() const;
  std::vector<Element*> nonlinear_;
  DaeSystem sys_;
  double period_ = 1.0;
  bool steady_ = false, finalized_ = false;
};

// Empty if every connected part of the network holds an element that fixes the pressure level
// (Element::fixes_pressure_level), else what is wrong, naming blocks of the first part without one: there every
// solution shifted by a constant pressure is one too, so a run's level follows its initial condition and a
// periodic state's is not determined (probe 2026-12-25, D7: FLOW at every end gave a "periodic" state whose
// pressures followed initial_condition.pressure_all).
std::string unreferenced_pressure_level(const NetworkModel& m);

}  // namespace vasotone::network
