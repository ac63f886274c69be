#pragma once
// Fast-time integrators of dy/dt = f(t, y) for the network: backward Euler (the paper's, Sect. 2.4.2,
// Newton on each implicit step with the analytic Jacobian), SUNDIALS CVODE BDF (variable order and
// step, error-controlled) and a fixed-step third-order L-stable SDIRK (fast, for the coupling loops).
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "common/parameters.h"
#include "runtime/global/inflow.h"
#include "runtime/global/network.h"

namespace vasotone {

class TimeStepper {
 public:
  virtual ~TimeStepper() = default;
  virtual void start(double t0, const Eigen::VectorXd& y0) = 0;
  // Advance from the current time to t_end; y receives the state at t_end.
  virtual void advance(double t_end, Eigen::VectorXd& y) = 0;
  // Advance to t_end as advance() does, and return the states at the ascending times `at` (each in
  // [current time, t_end]) in `samples`. The sampling must not change the trajectory: the steppers whose
  // steps would stop at every sample time (CVODE's stop times, SDIRK3's fixed steps) interpolate with their
  // dense output instead. The default advances to each sample time in turn (backward Euler: its steps are
  // finer than the samples and aligned with them).
  virtual void advance_sampled(double t_end, const std::vector<double>& at, std::vector<Eigen::VectorXd>& samples,
                               Eigen::VectorXd& y);
  virtual long steps() const = 0;  // steps taken since start
};

// Backward Euler with fixed step period/steps_per_beat (adjusted so each advance takes whole steps).
std::unique_ptr<TimeStepper> make_backward_euler(const Network& net, const Inflow& inflow, int steps_per_beat);
// Fixed-step L-stable SDIRK of order 3 (steps_per_beat steps, aligned with the half beats).
std::unique_ptr<TimeStepper> make_sdirk3(const Network& net, const Inflow& inflow, int steps_per_beat);
// CVODE BDF with dense direct linear solver and the analytic Jacobian.
std::unique_ptr<TimeStepper> make_cvode(const Network& net, const Inflow& inflow, double rtol, double atol);
// The one the parameters select (integration.method).
std::unique_ptr<TimeStepper> make_time_stepper(const Network& net, const Inflow& inflow, const IntegrationParams& ip);

}  // namespace vasotone
