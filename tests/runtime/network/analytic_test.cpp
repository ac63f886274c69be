// Analytic solutions of the network equations (docs/network.md, "Verification"): the RCR's exact periodic response
// to a sinusoidal inflow (with the observed order of generalized-alpha and the periodic mode on a slow outlet), the
// RCR's exact periodic response to a piecewise-linear inflow (the observed order 5 of Radau IIA, with the inflow's
// kinks on and off the output points), Radau IIA's Newton matrix against central differences (stenosis),
// the stenosis's steady pressure drop, the CRL case's exact solution (peer README, section 5).
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "runtime/network/json_reader.h"
#include "runtime/network/output.h"
#include "runtime/network/radau_iia.h"
#include "runtime/network/simulation.h"
#include "support/peer_cases.h"

using namespace vasotone::network;

namespace {

const double kPi = 3.14159265358979323846;

// FLOW Q0 + Q1 sin(2 pi t / T) (samples at the step points) -> BloodVessel(R) -> RCR(Rp, C, Rd, Pd).
std::string rcr_network(int pts, double tau) {
  const double Q0 = 2.0, Q1 = 1.5, T = 1.0;
  std::ostringstream q, t;
  q.precision(17);
  t.precision(17);
  for (int k = 0; k < pts; ++k) {
    const double tk = T * k / (pts - 1.0);
    q << (k ? "," : "") << Q0 + Q1 * std::sin(2 * kPi * tk / T);
    t << (k ? "," : "") << tk;
  }
  std::ostringstream s;
  s.precision(17);
  s << R"({"simulation_parameters": {"number_of_cardiac_cycles": 1, "number_of_time_pts_per_cardiac_cycle": )" << pts
    << R"(, "absolute_tolerance": 1e-10},
  "vessels": [{"vessel_id": 0, "vessel_name": "v", "zero_d_element_type": "BloodVessel",
               "zero_d_element_values": {"R_poiseuille": 50.0}, "boundary_conditions": {"inlet": "IN", "outlet": "OUT"}}],
  "boundary_conditions": [{"bc_name": "IN", "bc_type": "FLOW", "bc_values": {"Q": [)"
    << q.str() << "], \"t\": [" << t.str() << R"(]}},
    {"bc_name": "OUT", "bc_type": "RCR", "bc_values": {"Rp": 100.0, "C": )"
    << tau / 1000.0 << R"(, "Rd": 1000.0, "Pd": 10.0}}]})";
  return s.str();
}

// The exact periodic inlet pressure: P = (R + Rp) Q + P_c, Rd C P_c' = Rd Q - P_c + Pd.
double rcr_exact_pressure(double t, double tau) {
  const double Q0 = 2.0, Q1 = 1.5, w = 2 * kPi, R = 50.0, Rp = 100.0, Rd = 1000.0, Pd = 10.0;
  const double Q = Q0 + Q1 * std::sin(w * t);
  const double Pc = Pd + Rd * Q0 + Rd * Q1 / (1 + w * w * tau * tau) * (std::sin(w * t) - w * tau * std::cos(w * t));
  return (R + Rp) * Q + Pc;
}

// Peak-normalised max error of pressure_in over the periodic beat.
double rcr_error(int pts, double tau, int* beats = nullptr, Method method = Method::GeneralizedAlpha) {
  NetworkFile f = read_network_text(rcr_network(pts, tau), "rcr");
  f.simulation.method = method;
  const Trajectory tr = periodic_state(*f.model, f.simulation, f.initial, 1e-12, 500);
  if (beats) *beats = tr.cycles;
  const OutputTable tab = output_table(*f.model, tr, OutputOptions{});
  double err = 0, peak = 0;
  for (std::size_t r = 0; r < tab.names.size(); ++r) {
    const double exact = rcr_exact_pressure(tab.times[r], tau);
    err = std::max(err, std::abs(tab.values[r][2] - exact));
    peak = std::max(peak, std::abs(exact));
  }
  return err / peak;
}

// The RCR network with its inflow sampled at `samples` points (Q0 + Q1 sin 2 pi t, linear in between) and output
// at `pts` points.
std::string rcr_sampled_network(int samples, int pts, double tau) {
  std::string s = rcr_network(samples, tau);
  const std::string key = "\"number_of_time_pts_per_cardiac_cycle\": ";
  const std::size_t at = s.find(key) + key.size();
  return s.substr(0, at) + std::to_string(pts) + s.substr(s.find(',', at));
}

// The exact periodic capacitor pressure of the RCR for a piecewise-linear inflow: on a segment where
// g = Rd Q + Pd = g0 + g1 s,  P_c(s) = g0 + g1 (s - tau) + (P_c(0) - g0 + g1 tau) e^{-s/tau}; P_c(0) periodic.
struct PiecewiseRcr {
  std::vector<double> t, g, pc;  // sample times, g there, and the exact P_c there
  double tau;
  PiecewiseRcr(int samples, double tau_) : tau(tau_) {
    const double Q0 = 2.0, Q1 = 1.5, Rd = 1000.0, Pd = 10.0;
    for (int k = 0; k < samples; ++k) {
      t.push_back(k / (samples - 1.0));
      g.push_back(Rd * (Q0 + Q1 * std::sin(2 * kPi * t.back())) + Pd);
    }
    double a = 1.0, b = 0.0;  // P_c(T) = a P_c(0) + b
    for (std::size_t k = 0; k + 1 < t.size(); ++k) {
      const double h = t[k + 1] - t[k], g1 = (g[k + 1] - g[k]) / h, e = std::exp(-h / tau);
      a *= e;
      b = (g[k] + g1 * (h - tau)) + (b - g[k] + g1 * tau) * e;
    }
    pc.push_back(b / (1.0 - a));
    for (std::size_t k = 0; k + 1 < t.size(); ++k) pc.push_back(at_segment(k, t[k + 1] - t[k]));
  }
  double at_segment(std::size_t k, double s) const {
    const double g1 = (g[k + 1] - g[k]) / (t[k + 1] - t[k]);
    return g[k] + g1 * (s - tau) + (pc[k] - g[k] + g1 * tau) * std::exp(-s / tau);
  }
  // P_in = (R + Rp) Q + P_c at time r in [0, 1].
  double pressure_in(double r) const {
    std::size_t k = 0;
    while (k + 2 < t.size() && t[k + 1] <= r) ++k;
    const double s = r - t[k], g_r = g[k] + (g[k + 1] - g[k]) / (t[k + 1] - t[k]) * s;
    return 150.0 * (g_r - 10.0) / 1000.0 + at_segment(k, s);
  }
};

// Radau IIA's periodic state (tight tolerance) against the exact one: peak-normalised max error of pressure_in.
double radau_rcr_error(int samples, int pts, double tau) {
  NetworkFile f = read_network_text(rcr_sampled_network(samples, pts, tau), "rcr");
  REQUIRE(f.simulation.method == Method::RadauIIA);  // the default
  const Trajectory tr = periodic_state(*f.model, f.simulation, f.initial, 1e-13, 500);
  const OutputTable tab = output_table(*f.model, tr, OutputOptions{});
  const PiecewiseRcr exact(samples, tau);
  double err = 0, peak = 0;
  for (std::size_t r = 0; r < tab.names.size(); ++r) {
    const double e = exact.pressure_in(tab.times[r]);
    err = std::max(err, std::abs(tab.values[r][2] - e));
    peak = std::max(peak, std::abs(e));
  }
  return err / peak;
}

}  // namespace

TEST_CASE("network: Radau IIA, fifth order on a piecewise-linear inflow, kinks on or off the output points",
          "[network][analytic][radau]") {
  // 11 inflow samples (kinks every 0.1 T); tau = Rd C = 0.1 T. Output points 11, 21, 41: the kinks are output
  // points; 14, 27, 53: most kinks fall inside an output interval, where the integrator splits its step.
  for (const auto& pts : {std::vector<int>{11, 21, 41}, std::vector<int>{14, 27, 53}}) {
    const double e1 = radau_rcr_error(11, pts[0], 0.1), e2 = radau_rcr_error(11, pts[1], 0.1),
                 e3 = radau_rcr_error(11, pts[2], 0.1);
    const double order = std::log(e1 / e2) / std::log((pts[1] - 1.0) / (pts[0] - 1.0));
    INFO("pts " << pts[0] << ": errors " << e1 << " " << e2 << " " << e3 << ", observed order " << order);
    CHECK(order > 4.5);
    CHECK(order < 6.0);
    CHECK(e3 < 5e-8);
  }
}

TEST_CASE("network: Radau IIA's Newton matrix is the exact derivative of its stage residuals (stenosis, C, L)",
          "[network][analytic][radau]") {
  // A BloodVessel with R, C, L and S (its C term holds (R + 2 S |Q|) dQ/dt: derivatives in y and y'), between a
  // pulsatile FLOW and an RCR outlet.
  const std::string text = R"({"simulation_parameters": {"number_of_cardiac_cycles": 1,
      "number_of_time_pts_per_cardiac_cycle": 11},
    "vessels": [{"vessel_id": 0, "vessel_name": "v", "zero_d_element_type": "BloodVessel",
      "zero_d_element_values": {"R_poiseuille": 50.0, "C": 1e-3, "L": 2.0, "stenosis_coefficient": 30.0},
      "boundary_conditions": {"inlet": "IN", "outlet": "OUT"}}],
    "boundary_conditions": [{"bc_name": "IN", "bc_type": "FLOW", "bc_values": {"Q": [1.0, 3.0, -0.5, 1.0],
      "t": [0.0, 0.3, 0.6, 1.0]}},
      {"bc_name": "OUT", "bc_type": "RCR", "bc_values": {"Rp": 100.0, "C": 1e-4, "Rd": 1000.0, "Pd": 10.0}}]})";
  NetworkFile f = read_network_text(text, "stenosis");
  RadauIIA radau(*f.model, 0.1, 1e-10, 30);
  const int n = f.model->size();
  State old{Eigen::VectorXd::Random(n) * 50.0, Eigen::VectorXd::Random(n)};
  const Eigen::VectorXd x = Eigen::VectorXd::Random(3 * n) * 20.0;
  const double t = 0.25, h = 0.07;
  const Eigen::MatrixXd K = Eigen::MatrixXd(radau.newton_matrix(old, t, h, x));
  double worst = 0, scale = 0;
  for (int j = 0; j < 3 * n; ++j) {
    const double eps = 1e-6 * (1.0 + std::abs(x[j]));
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += eps;
    xm[j] -= eps;
    const Eigen::VectorXd fd = (radau.stage_residual(old, t, h, xp) - radau.stage_residual(old, t, h, xm)) / (2 * eps);
    worst = std::max(worst, (fd - K.col(j)).cwiseAbs().maxCoeff());
    scale = std::max(scale, K.col(j).cwiseAbs().maxCoeff());
  }
  INFO("max |K - central differences| = " << worst << " of max |K| = " << scale);
  CHECK(worst <= 1e-6 * scale);
  // And a run converges with few Newton iterations per step (the simplified Newton refreshes this exact matrix).
  NetworkFile g = read_network_text(text, "stenosis");
  const Trajectory tr = periodic_state(*g.model, g.simulation, g.initial, 1e-10, 200);
  INFO(tr.newton_iterations << " Newton iterations in " << tr.steps << " steps");
  CHECK(tr.newton_iterations <= 4 * tr.steps);
}

TEST_CASE("network: RCR periodic response to a sinusoidal inflow, generalized-alpha second order in dt",
          "[network][analytic]") {
  const double e1 = rcr_error(101, 0.1), e2 = rcr_error(201, 0.1), e3 = rcr_error(401, 0.1);
  const double order = std::log2(e2 / e3);
  INFO("errors " << e1 << " " << e2 << " " << e3 << ", observed order " << order);
  CHECK(e3 < 2e-5);
  CHECK(order > 1.8);
  CHECK(order < 2.2);
}

TEST_CASE("network: periodic mode converges a slow outlet (Rd C = 7 T) in few beats", "[network][analytic][periodic]") {
  int beats = 0;
  const double e = rcr_error(401, 7.0, &beats, Method::RadauIIA);
  INFO("error " << e << " after " << beats << " beats");
  CHECK(e < 2e-5);
  CHECK(beats <= 40);  // plain beats would need about 7 ln(1e12) = 190 to reach the same change
}

TEST_CASE("network: stenosis steady pressure drop R Q + S Q^2", "[network][analytic]") {
  const double Q = 3.7, R = 12.0, S = 4.5, P0 = 80.0;
  std::ostringstream s;
  s.precision(17);
  s << R"({"simulation_parameters": {"number_of_cardiac_cycles": 30, "number_of_time_pts_per_cardiac_cycle": 101,
     "absolute_tolerance": 1e-11},
    "vessels": [{"vessel_id": 0, "vessel_name": "v", "zero_d_element_type": "BloodVessel",
      "zero_d_element_values": {"R_poiseuille": )"
    << R << ", \"C\": 1e-4, \"L\": 0.1, \"stenosis_coefficient\": " << S
    << R"(}, "boundary_conditions": {"inlet": "IN", "outlet": "OUT"}}],
    "boundary_conditions": [{"bc_name": "IN", "bc_type": "FLOW", "bc_values": {"Q": [)"
    << Q << ", " << Q << R"(], "t": [0, 1]}},
      {"bc_name": "OUT", "bc_type": "PRESSURE", "bc_values": {"P": [)"
    << P0 << ", " << P0 << "], \"t\": [0, 1]}}]}";
  NetworkFile f = read_network_text(s.str(), "stenosis");
  const Trajectory tr = simulate(*f.model, f.simulation, f.initial);
  const OutputTable tab = output_table(*f.model, tr, OutputOptions{});
  for (const auto& row : tab.values) {
    CHECK(std::abs(row[2] - (P0 + R * Q + S * Q * Q)) <= 1e-10 * P0);
    CHECK(std::abs(row[0] - Q) <= 1e-10);
    CHECK(std::abs(row[1] - Q) <= 1e-10);
  }
}

TEST_CASE("network: the CRL case converges to its exact solution", "[network][analytic]") {
  // Q_in = cos 2t + 0.5 cos t, P_out = 0.5 sin t - cos 2t (peer README, section 5), here at 8x the file's points.
  std::ifstream in(vasotone_test::peer_case("pulsatileFlow_CRL"));
  nlohmann::json j = nlohmann::json::parse(in);
  const int pts = 2400, samples = 24001;
  j["simulation_parameters"]["number_of_time_pts_per_cardiac_cycle"] = pts;
  // The file's own 301 samples of P and Q make C dP/dt a staircase of relative height ~5e-3: resampled finely.
  const double T = j["simulation_parameters"]["cardiac_period"].get<double>();
  std::vector<double> ts, P, Q;
  for (int k = 0; k < samples; ++k) {
    ts.push_back(T * k / (samples - 1.0));
    P.push_back(0.5 * std::sin(ts.back()));
    Q.push_back(std::cos(2 * ts.back()));
  }
  j["boundary_conditions"][0]["bc_values"] = {{"P", P}, {"t", ts}};
  j["boundary_conditions"][1]["bc_values"] = {{"Q", Q}, {"t", ts}};
  NetworkFile f = read_network_text(j.dump(), "crl");
  const Trajectory tr = simulate(*f.model, f.simulation, f.initial);
  const OutputTable tab = output_table(*f.model, tr, OutputOptions{});
  REQUIRE(tab.names.size() == static_cast<std::size_t>(pts));
  double eq = 0, ep = 0;
  for (std::size_t r = 0; r < tab.names.size(); ++r) {
    const double t = tab.times[r];
    eq = std::max(eq, std::abs(tab.values[r][0] - (std::cos(2 * t) + 0.5 * std::cos(t))) / 1.5);
    ep = std::max(ep, std::abs(tab.values[r][3] - (0.5 * std::sin(t) - std::cos(2 * t))) / 1.5);
  }
  INFO("peak-normalised errors: Q_in " << eq << ", P_out " << ep);
  CHECK(eq < 1e-4);
  CHECK(ep < 1e-4);
}

TEST_CASE("network: resistive_junction and BloodVesselCRL steady solution by hand", "[network][analytic]") {
  // IN (Q = 6) -> v0 (BloodVesselCRL, R 10, S 0.5) -> RJ (R 2 | 3, 5) -> v1 (R 20) -> OUT1 (R 100, Pd 10)
  //                                                                 -> v2 (R 30) -> OUT2 (R 200, Pd 50)
  const std::string text =
      R"({"simulation_parameters": {"number_of_cardiac_cycles": 2, "number_of_time_pts_per_cardiac_cycle": 5,
     "absolute_tolerance": 1e-12},
    "vessels": [
     {"vessel_id": 0, "vessel_name": "v0", "zero_d_element_type": "BloodVesselCRL",
      "zero_d_element_values": {"R_poiseuille": 10.0, "C": 1e-3, "stenosis_coefficient": 0.5}, "boundary_conditions": {"inlet": "IN"}},
     {"vessel_id": 1, "vessel_name": "v1", "zero_d_element_type": "BloodVessel", "zero_d_element_values": {"R_poiseuille": 20.0},
      "boundary_conditions": {"outlet": "OUT1"}},
     {"vessel_id": 2, "vessel_name": "v2", "zero_d_element_type": "BloodVessel", "zero_d_element_values": {"R_poiseuille": 30.0},
      "boundary_conditions": {"outlet": "OUT2"}}],
    "junctions": [{"junction_name": "RJ", "junction_type": "resistive_junction", "inlet_vessels": [0], "outlet_vessels": [1, 2],
      "junction_values": {"R": [2.0, 3.0, 5.0]}}],
    "boundary_conditions": [{"bc_name": "IN", "bc_type": "FLOW", "bc_values": {"Q": [6.0, 6.0], "t": [0, 1]}},
     {"bc_name": "OUT1", "bc_type": "RESISTANCE", "bc_values": {"R": 100.0, "Pd": 10.0}},
     {"bc_name": "OUT2", "bc_type": "RESISTANCE", "bc_values": {"R": 200.0, "Pd": 50.0}}]})";
  NetworkFile f = read_network_text(text, "resistive junction");
  const Trajectory tr = simulate(*f.model, f.simulation, f.initial);
  const OutputTable tab = output_table(*f.model, tr, OutputOptions{});
  const double Q = 6.0, Pc = (Q + 10.0 / 123 + 50.0 / 235) / (1.0 / 123 + 1.0 / 235);
  const double Q1 = (Pc - 10) / 123, Q2 = (Pc - 50) / 235;
  const double P0_out = Pc + 2 * Q, P0_in = P0_out + 10 * Q + 0.5 * Q * Q;
  REQUIRE(tab.names.size() == 3 * 5u);
  for (std::size_t r = 0; r < tab.names.size(); ++r) {
    const std::vector<double>& v = tab.values[r];  // flow_in, flow_out, pressure_in, pressure_out
    const std::string& n = tab.names[r];
    INFO(n << " at t = " << tab.times[r]);
    const double q = n == "v0" ? Q : n == "v1" ? Q1 : Q2;
    const double p_in = n == "v0" ? P0_in : n == "v1" ? Pc - 3 * Q1 : Pc - 5 * Q2;
    const double p_out = n == "v0" ? P0_out : n == "v1" ? 10 + 100 * Q1 : 50 + 200 * Q2;
    CHECK(std::abs(v[0] - q) <= 1e-10 * (1 + q));
    CHECK(std::abs(v[1] - q) <= 1e-10 * (1 + q));
    CHECK(std::abs(v[2] - p_in) <= 1e-10 * p_in);
    CHECK(std::abs(v[3] - p_out) <= 1e-10 * p_out);
  }
}
