#pragma once
// The global model of a study on a network read from a file in svZeroDSolver's format (issue 25 item 4;
// docs/network.md "Studies on a network file"): `[network] file = "model.json"` and `[network.segments.NAME]
// active = true` make the file's vessel NAME an ActiveVessel element (runtime/network/active_vessel.h) whose R(p),
// C(p) follow the segment's lumen law. The slow step's global model (runtime/global/periodic.h solve_periodic) then runs
// on the element engine: the periodic beat of the file's network with the active elements' current laws.
//
// Heart rate: the file's inflow (its FLOW boundary conditions) is the heart's at the file's own period T_0. At
// heart rate f the whole file is time-scaled to the period 1/f (every boundary condition's `t`, and
// simulation_parameters.cardiac_period, times k = f_0/f) and the FLOW values scaled so that the stroke volume
// follows heart.held_constant as for the TOML heart (HeartParams::stroke_volume_at with the file's stroke volume
// V_0 at heart.rate_bpm): "stroke_volume" keeps V_0 (flows x f/f_0), "cardiac_output" keeps V_0 f_h at
// heart.rate_bpm (flows x f_h/f_0).
//
// Integration (integration.method): "backward-euler" is backward Euler on the DAE with steps_per_beat steps,
// aligned with the samples exactly as the TOML networks' backward Euler (runtime/global/backward_euler.cpp), so a file
// holding a TOML network gives its answers to round-off; any other method runs generalized-alpha
// (runtime/network/generalized_alpha.h, rho_infty and absolute_tolerance of the file) with steps_per_beat fixed
// steps (CVODE and SDIRK3 integrate the TOML networks' node ODE, which a DAE does not have).
// The periodic state: beats with Anderson-mixed starts until the beat-start change of the pressures is below
// integration.periodic_tolerance (relative to the largest pressure, floor 1 mmHg), as runtime/global/periodic.h.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "common/parameters.h"
#include "runtime/global/inflow.h"
#include "runtime/network/time_series.h"

namespace vasotone {

class Network;
struct PeriodicSolution;
namespace network {
class NetworkModel;
class ActiveVessel;
struct SimulationParameters;
}  // namespace network

// The integrator a network file runs with integration.method: "backward-euler", else "generalized-alpha".
const char* file_network_integrator(IntegrationMethod method);

// The file's inflow at a heart rate: the sum of its FLOW boundary conditions, time-scaled by k and scaled by a.
class FileInflow : public Inflow {
 public:
  FileInflow(std::vector<network::TimeSeries> flows, double flow_unit, double period0, double time_scale,
             double amplitude);
  double flow(double t) const override;  // m^3/s
  double period() const override { return period0_ * k_; }
  double time_scale() const { return k_; }
  double amplitude() const { return a_; }

 private:
  std::vector<network::TimeSeries> flows_;
  double u_q_, period0_, k_, a_;
};

class FileNetwork {
 public:
  // Reads p.network.file (the bounded reader) and makes p.network.segments' vessels active. InputError naming the
  // file or the segment's key: an unreadable or invalid file, a segment that names no vessel, a vessel that is
  // not a BloodVessel or BloodVesselCRL, a file without a FLOW boundary condition.
  explicit FileNetwork(const Parameters& p);
  ~FileNetwork();

  const std::vector<std::string>& active() const { return active_; }  // p.network.segments order
  // Their lengths l (m), same order: length_cm where given, else the file's vessel_length (file units), else
  // geometry.length_cm.
  const std::vector<double>& lengths() const { return length_; }
  const std::string& path() const { return path_; }
  double period() const { return period0_; }  // the file's cardiac period T_0
  // The file's inflow at heart rate f (Hz), held as heart.held_constant says.
  std::unique_ptr<FileInflow> inflow_at(double f, const HeartParams& heart) const;
  // The periodic state with net's active laws (net.surrogate of each active segment) under `inflow` (a
  // FileInflow of this file), from y0 (a previous solution's y_start) or the steady state. Fills every field of
  // PeriodicSolution except `segments`; its samples y are sample_size() values per sample (segment_state reads
  // them), f is empty at every sample.
  PeriodicSolution solve_periodic(const Network& net, const Inflow& inflow, const IntegrationParams& ip,
                                  const Eigen::VectorXd& y0) const;
  // Values per sample: P_in, P_out, Q_in, Q_out (SI) of every active vessel.
  static constexpr int kSampleValues = 4;

 private:
  struct Built;  // a model of the file at one (time scale, amplitude)
  Built& model_for(double k, double a) const;
  std::unique_ptr<Built> build(double k, double a) const;
  std::string path_, text_;
  std::vector<std::string> active_;
  std::vector<double> length_;
  std::vector<bool> length_given_;  // length_cm given; else the file's vessel_length, if any, is the length
  double viscosity_, u_p_, u_q_, u_l_, period0_ = 1.0;
  std::vector<network::TimeSeries> inflows_;  // the FLOW boundary conditions' Q(t), file units
  mutable std::mutex mutex_;
  mutable std::unique_ptr<Built> built_;
};

}  // namespace vasotone
