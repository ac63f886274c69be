// Every element kind: the analytic derivatives of its residual rows (dr/dy = F + D_y, dr/dy' = E + D_yd,
// runtime/network/dae_system.h) against central differences of the residual, at random states, in the steady
// start and the unsteady run, at a time inside the beat.
#include <cmath>
#include <random>
#include <string>

#include <catch2/catch.hpp>

#include <algorithm>

#include "runtime/network/factory.h"
#include "runtime/network/json_reader.h"

using namespace vasotone::network;

namespace {

const std::string kSim =
    R"("simulation_parameters": {"number_of_cardiac_cycles": 1, "number_of_time_pts_per_cardiac_cycle": 11},)";
const std::string kInflow =
    R"({"bc_name": "IN", "bc_type": "FLOW", "bc_values": {"Q": [1.0, 3.0, 2.0], "t": [0.0, 0.4, 1.0]}})";

std::string vessel(int id, const std::string& name, const std::string& type, const std::string& values,
                   const std::string& bcs) {
  return "{\"vessel_id\": " + std::to_string(id) + ", \"vessel_name\": \"" + name + "\", \"zero_d_element_type\": \"" +
         type + "\", \"zero_d_element_values\": " + values + ", \"boundary_conditions\": " + bcs + "}";
}

// Networks that hold every kind, with nonzero stenosis coefficients.
std::vector<std::string> networks() {
  const std::string full = R"({"R_poiseuille": 3.0, "C": 0.2, "L": 0.7, "stenosis_coefficient": 1.5})";
  return {
      // FLOW -> BloodVessel -> RCR
      "{" + kSim + "\"vessels\": [" + vessel(0, "v0", "BloodVessel", full, R"({"inlet": "IN", "outlet": "OUT"})") +
          "], \"boundary_conditions\": [" + kInflow +
          R"(, {"bc_name": "OUT", "bc_type": "RCR", "bc_values": {"Rp": 2.0, "C": 0.3, "Rd": 5.0, "Pd": 1.0}}]})",
      // PRESSURE -> BloodVesselCRL -> FLOW
      "{" + kSim + "\"vessels\": [" + vessel(0, "v0", "BloodVesselCRL", full, R"({"inlet": "PIN", "outlet": "QOUT"})") +
          R"(], "boundary_conditions": [{"bc_name": "PIN", "bc_type": "PRESSURE", "bc_values": {"P": [1.0, 2.0], "t": [0.0, 1.0]}},
             {"bc_name": "QOUT", "bc_type": "FLOW", "bc_values": {"Q": [0.5, 1.0, 0.5], "t": [0.0, 0.5, 1.0]}}]})",
      // FLOW -> BloodVessel -> BloodVesselJunction -> {BloodVessel -> RESISTANCE, BloodVessel -> CORONARY}
      "{" + kSim + "\"vessels\": [" + vessel(0, "v0", "BloodVessel", full, R"({"inlet": "IN"})") + ", " +
          vessel(1, "v1", "BloodVessel", full, R"({"outlet": "R1"})") + ", " +
          vessel(2, "v2", "BloodVessel", full, R"({"outlet": "COR"})") +
          R"(], "junctions": [{"junction_name": "J", "junction_type": "BloodVesselJunction", "inlet_vessels": [0], "outlet_vessels": [1, 2],
             "junction_values": {"R_poiseuille": [1.0, 2.0], "L": [0.3, 0.4], "stenosis_coefficient": [0.5, 0.8]}}],
             "boundary_conditions": [)" +
          kInflow + R"(, {"bc_name": "R1", "bc_type": "RESISTANCE", "bc_values": {"R": 4.0, "Pd": 0.5}},
             {"bc_name": "COR", "bc_type": "CORONARY", "bc_values": {"Ra1": 1.0, "Ra2": 2.0, "Rv1": 3.0, "Ca": 0.1, "Cc": 0.2,
              "Pim": [0.0, 2.0, 0.0], "t": [0.0, 0.3, 1.0], "P_v": 0.2}}]})",
      // two FLOW inlets -> NORMAL_JUNCTION -> BloodVessel -> resistive_junction -> {CORONARY_VAR_RES, PRESSURE}
      "{" + kSim + "\"vessels\": [" + vessel(0, "a", "BloodVessel", full, R"({"inlet": "IN"})") + ", " +
          vessel(1, "b", "BloodVessel", full, R"({"inlet": "IN2"})") + ", " +
          vessel(2, "c", "BloodVessel", full, "{}") + ", " +
          vessel(3, "d", "BloodVesselCRL", full, R"({"outlet": "VR"})") + ", " +
          vessel(4, "e", "BloodVessel", full, R"({"outlet": "P"})") +
          R"(], "junctions": [{"junction_name": "J1", "junction_type": "NORMAL_JUNCTION", "inlet_vessels": [0, 1], "outlet_vessels": [2]},
             {"junction_name": "J2", "junction_type": "resistive_junction", "inlet_blocks": ["c"], "outlet_blocks": ["d", "e"],
              "junction_values": {"R": [1.0, 2.0, 3.0]}}],
             "boundary_conditions": [)" +
          kInflow + R"(, {"bc_name": "IN2", "bc_type": "FLOW", "bc_values": {"Q": [2.0, 2.0], "t": [0.0, 1.0]}},
             {"bc_name": "VR", "bc_type": "CORONARY_VAR_RES", "bc_values": {"Ra1": 1.0, "Ra2_min": 0.5, "Ra2_max": 3.0, "T_vc": 0.3,
              "T_vr": 0.4, "Rv1": 3.0, "Ca": 0.1, "Cc": 0.2, "Pim": [1.0, 1.0], "t": [0.0, 1.0], "P_v": 0.2}},
             {"bc_name": "P", "bc_type": "PRESSURE", "bc_values": {"P": [0.3, 0.3], "t": [0.0, 1.0]}}]})",
      // FLOW -> ActiveVessel -> BloodVesselCRL -> RCR: units and law chosen so that R(p), C(p) and their slopes
      // are of order 1 over the random pressures (A from 0.5 to 1.5 m^2 over p = -2 .. 2 Pa)
      "{" + kSim + "\"vessels\": [" +
          vessel(0, "act", "ActiveVessel",
                 R"({"length_m": 1.0, "viscosity_Pa_s": 0.05, "a_m2": 1.0, "b": 3.0, "c_Pa": 1.0, "d_m2": 0.5,
                     "L": 0.7, "stenosis_coefficient": 1.5, "pressure_unit_Pa": 1.0, "flow_unit_m3_per_s": 1.0})",
                 R"({"inlet": "IN"})") +
          ", " + vessel(1, "v1", "BloodVesselCRL", full, R"({"outlet": "OUT"})") +
          R"(], "junctions": [{"junction_name": "J", "junction_type": "NORMAL_JUNCTION", "inlet_vessels": [0], "outlet_vessels": [1]}],
             "boundary_conditions": [)" +
          kInflow + R"(, {"bc_name": "OUT", "bc_type": "RCR", "bc_values": {"Rp": 2.0, "C": 0.3, "Rd": 5.0}}]})",
  };
}

Eigen::VectorXd residual(NetworkModel& m, const Eigen::VectorXd& y, const Eigen::VectorXd& yd) {
  Eigen::VectorXd r;
  m.update_solution(y, yd);
  m.system().residual(y, yd, r);
  return r;
}

// max over the entries of |J - J_fd| / (1 + |J_fd|) for one of the two Jacobians, per row owner reported.
void check_jacobian(NetworkModel& m, const Eigen::VectorXd& y, const Eigen::VectorXd& yd, bool wrt_yd) {
  m.update_solution(y, yd);
  const DaeSystem& s = m.system();
  const Eigen::MatrixXd J = wrt_yd ? Eigen::MatrixXd(s.E + s.D_yd) : Eigen::MatrixXd(s.F + s.D_y);
  const int n = m.size();
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * (1.0 + std::abs(wrt_yd ? yd[j] : y[j]));
    Eigen::VectorXd yp = y, ym = y, ydp = yd, ydm = yd;
    (wrt_yd ? ydp : yp)[j] += h;
    (wrt_yd ? ydm : ym)[j] -= h;
    const Eigen::VectorXd fd = (residual(m, yp, ydp) - residual(m, ym, ydm)) / (2 * h);
    for (const auto& e : m.elements()) {
      for (int k = 0; k < e->equations(); ++k) {
        const int i = e->first_row() + k;
        INFO(e->kind() << " '" << e->name() << "' row " << k << ", d/d" << (wrt_yd ? "y'" : "y") << " of "
                       << m.variables()[j] << (m.steady() ? " (steady)" : ""));
        CHECK(std::abs(J(i, j) - fd[i]) <= 1e-7 * (1.0 + std::abs(fd[i])));
      }
    }
  }
}

}  // namespace

TEST_CASE("network: every element kind's analytic derivatives match central differences", "[network][derivatives]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.2, 2.0), sign(-1.0, 1.0);
  std::vector<std::string> kinds_seen;
  for (const std::string& text : networks()) {
    NetworkFile f = read_network_text(text, "derivative network");
    NetworkModel& m = *f.model;
    for (const auto& e : m.elements()) kinds_seen.push_back(e->kind());
    Eigen::VectorXd y(m.size()), yd(m.size());
    for (int k = 0; k < m.size(); ++k) {  // |values| away from 0 (the stenosis term's kink)
      y[k] = u(rng) * (sign(rng) < 0 ? -1 : 1);
      yd[k] = u(rng) * (sign(rng) < 0 ? -1 : 1);
    }
    m.initialise(State{y, yd}, false);
    for (bool steady : {true, false}) {
      m.set_mode(steady);
      m.update_time(0.37);
      check_jacobian(m, y, yd, false);
      check_jacobian(m, y, yd, true);
    }
  }
  std::sort(kinds_seen.begin(), kinds_seen.end());
  kinds_seen.erase(std::unique(kinds_seen.begin(), kinds_seen.end()), kinds_seen.end());
  std::vector<std::string> all = element_kinds();
  std::sort(all.begin(), all.end());
  CHECK(kinds_seen == all);
}
