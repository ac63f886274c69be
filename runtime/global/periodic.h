#pragma once
// Periodic steady state of the network on the fast time scale (paper Sect. 2.4.2): run preliminary beats
// until the cycle-to-cycle change of every node pressure is below integration.periodic_tolerance (relative
// to the largest node pressure, floor 1 mmHg), then n_h physical beats sampled for TAWSS (Eq. 4) and the
// waveforms: the first of them is the preliminary beat that passed the test (periodic to the tolerance), the
// others follow it. The paper's fixed n_pre ≈ 5 s is replaced by this test; the number of beats is reported.
#include <vector>

#include <Eigen/Dense>

#include "common/parameters.h"
#include "runtime/global/inflow.h"
#include "runtime/global/network.h"

namespace vasotone {

struct SegmentSummary {
  double tawss = 0;                  // Eq. 4 over the physical beats (active segments)
  double p_mean = 0, p_min = 0, p_max = 0;
  double q_mean = 0;
  double r_mean = 0, r_min = 0, r_max = 0;   // active segments
  double R_mean = 0, C_mean = 0;             // time means of R_s(p_s), C_s(p_s)
};

struct PeriodicSolution {
  int beats_to_periodic = 0;      // preliminary beats run
  double period = 0;
  double periodic_change = 0;     // last cycle-to-cycle change (relative)
  long steps = 0;                 // integrator steps (all beats; the first physical beat is the last preliminary one)
  std::vector<double> t;          // samples over the physical beats, t = 0 at their start
  std::vector<Eigen::VectorXd> y; // node pressures at the samples
  std::vector<Eigen::VectorXd> f; // dy/dt at the samples
  std::vector<SegmentSummary> segments;  // by segment index
  Eigen::VectorXd y_start;        // periodic state at t = 0 mod T (end of the last preliminary beat; the physical
                                  // beats start there to integration.periodic_tolerance): a warm start
};

// y0: initial state (e.g. a previous solution's y_start); empty = the mean-flow steady state.
PeriodicSolution solve_periodic(const Network& net, const Inflow& inflow, const IntegrationParams& ip,
                                const Eigen::VectorXd& y0 = Eigen::VectorXd());

}  // namespace vasotone
