// The fast-time steppers' sampled advance (TimeStepper::advance_sampled): the samples between steps follow the
// analytic solution with the method's order, and sampling leaves the steps (hence the end state) unchanged.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "common/units.h"
#include "runtime/global/inflow.h"
#include "runtime/global/network.h"
#include "runtime/global/periodic.h"
#include "runtime/global/time_stepper.h"

using namespace vasotone;

namespace {
// Q0 + Q1 sin(2 pi t / T), smooth (the tabulated inflows are piecewise linear).
class SineInflow : public Inflow {
 public:
  SineInflow(double q0, double q1, double T) : q0_(q0), q1_(q1), T_(T) {}
  double flow(double t) const override { return q0_ + q1_ * std::sin(2 * units::pi * t / T_); }
  double period() const override { return T_; }

 private:
  double q0_, q1_, T_;
};

// One RC compartment: C dP/dt = Q(t) - (P - P_out)/R, whose periodic solution is
// P = P_out + R Q0 + R Q1 sin(w t - phi) / sqrt(1 + (w R C)^2), phi = atan(w R C).
struct RcCompartment {
  Parameters p;
  double R = 1.0 * units::mmHg_s_per_mL, C = 0.3 * units::mL_per_mmHg;
  double T = 1.0, Q0 = 80 * units::mL_per_s, Q1 = 40 * units::mL_per_s;
  SineInflow inflow{Q0, Q1, T};
  RcCompartment() {
    p.network.segments.clear();
    SegmentParams s;
    s.name = "rc";
    s.from = "heart";
    s.to = "venous";
    s.resistance = R;
    s.compliance = C;
    p.network.segments["rc"] = s;
  }
  double exact(double t) const {
    const double w = 2 * units::pi / T, amp = R * Q1 / std::sqrt(1 + w * R * C * w * R * C);
    return p.network.outlet_pressure + R * Q0 + amp * std::sin(w * t - std::atan(w * R * C));
  }
};

// Largest error of the state at the step midpoints of one beat of SDIRK3 with n steps, started on the exact
// solution.
double sdirk_midpoint_error(const RcCompartment& rc, int n) {
  Network net(rc.p);
  auto stepper = make_sdirk3(net, rc.inflow, n);
  std::vector<double> at;
  for (int j = 0; j < n; ++j) at.push_back(rc.T * (j + 0.5) / n);
  std::vector<Eigen::VectorXd> samples;
  Eigen::VectorXd y0 = Eigen::VectorXd::Constant(1, rc.exact(0.0)), y;
  stepper->start(0.0, y0);
  stepper->advance_sampled(rc.T, at, samples, y);
  double err = 0;
  for (std::size_t k = 0; k < at.size(); ++k) err = std::max(err, std::fabs(samples[k][0] - rc.exact(at[k])));
  return err;
}
}  // namespace

TEST_CASE("steppers: SDIRK3's dense output between steps converges with order 3 or more", "[stepper][order]") {
  const RcCompartment rc;
  std::vector<double> err;
  for (int n : {16, 32, 64}) err.push_back(sdirk_midpoint_error(rc, n));
  INFO("midpoint errors " << err[0] / units::mmHg << " " << err[1] / units::mmHg << " " << err[2] / units::mmHg
                          << " mmHg");
  CHECK(std::log2(err[0] / err[1]) > 2.8);
  CHECK(std::log2(err[1] / err[2]) > 2.8);
}

TEST_CASE("steppers: SDIRK3's first sampled step does not use the slope of an unrelaxed start", "[stepper]") {
  // tau = R C = 3 us against 20 ms steps, started 1 mmHg off the quasi-static solution: the node relaxes within
  // microseconds, so f at the start (-1 mmHg / tau) says nothing about the step; a cubic Hermite interpolant
  // through it would put ~h / (8 tau) = 800 mmHg into the first step's midpoint.
  RcCompartment rc;
  rc.C = 3e-6 * units::mL_per_mmHg;
  rc.p.network.segments["rc"].compliance = rc.C;
  Network net(rc.p);
  auto stepper = make_sdirk3(net, rc.inflow, 50);
  const double dev = 1 * units::mmHg;
  const std::vector<double> at = {0.5 * rc.T / 50, 1.5 * rc.T / 50};
  std::vector<Eigen::VectorXd> samples;
  Eigen::VectorXd y0 = Eigen::VectorXd::Constant(1, rc.exact(0.0) + dev), y;
  stepper->start(0.0, y0);
  stepper->advance_sampled(rc.T, at, samples, y);
  INFO("first-step midpoint error " << (samples[0][0] - rc.exact(at[0])) / units::mmHg << " mmHg, second "
                                    << (samples[1][0] - rc.exact(at[1])) / units::mmHg << " mmHg");
  // Measured: -0.47 and +0.36 mmHg (the second step's Hermite still sees the leftover of the first step's
  // damping, R(h lambda) dev, times 1/tau in its start slope); 800 mmHg with a Hermite first step.
  CHECK(std::fabs(samples[0][0] - rc.exact(at[0])) < dev);
  CHECK(std::fabs(samples[1][0] - rc.exact(at[1])) < dev);
}

TEST_CASE("steppers: sampling does not change the steps", "[stepper]") {
  const RcCompartment rc;
  Network net(rc.p);
  for (const std::string method : {"sdirk3", "cvode", "backward-euler"}) {
    IntegrationParams ip = rc.p.integration;
    ip.method = parse<IntegrationMethod>(method, "test");
    auto stepper = make_time_stepper(net, rc.inflow, ip);
    const Eigen::VectorXd y0 = Eigen::VectorXd::Constant(1, rc.exact(0.0));
    Eigen::VectorXd plain, sampled;
    stepper->start(0.0, y0);
    stepper->advance(rc.T, plain);
    const long plain_steps = stepper->steps();
    std::vector<double> at;
    // 40 samples: between SDIRK3's 50 steps and CVODE's, on backward Euler's (2000 steps a beat)
    for (int k = 1; k <= 40; ++k) at.push_back(rc.T * k / 40.0);
    std::vector<Eigen::VectorXd> samples;
    stepper->start(0.0, y0);
    stepper->advance_sampled(rc.T, at, samples, sampled);
    INFO(method);
    REQUIRE(samples.size() == at.size());
    if (method == "backward-euler") {  // steps advance to each sample in turn: the same steps up to round-off
      CHECK(sampled[0] == Approx(plain[0]).epsilon(1e-12));
    } else if (method == "cvode") {  // interpolated outputs: the same steps (round-off in CVODE's tstop logic)
      CHECK(sampled[0] == Approx(plain[0]).epsilon(1e-13));
      CHECK(stepper->steps() == plain_steps);
    } else {  // dense output: bit for bit the same steps
      CHECK(sampled[0] == plain[0]);
      CHECK(stepper->steps() == plain_steps);
    }
    double err = 0;
    for (std::size_t k = 0; k < at.size(); ++k) err = std::max(err, std::fabs(samples[k][0] - rc.exact(at[k])));
    CHECK(err < 2e-3 * (rc.exact(0.25) - rc.exact(0.75)));
    CHECK(samples.back()[0] == Approx(sampled[0]).epsilon(1e-12));
  }
}

TEST_CASE("periodic: the first physical beat is the preliminary beat that passed the periodicity test",
          "[periodic]") {
  const RcCompartment rc;
  Network net(rc.p);
  IntegrationParams ip = rc.p.integration;
  ip.method = IntegrationMethod::Sdirk3;
  ip.sdirk_steps_per_beat = 40;
  ip.periodic_tolerance = 1e-8;
  for (int physical : {1, 3}) {
    ip.physical_beats = physical;
    const PeriodicSolution sol = solve_periodic(net, rc.inflow, ip);
    REQUIRE(sol.y.size() == std::size_t(physical * ip.samples_per_beat + 1));
    REQUIRE(sol.t.size() == sol.y.size());
    // SDIRK3's steps: one beat of 40 per preliminary beat, and the physical beats after the first.
    CHECK(sol.steps == 40L * (sol.beats_to_periodic + physical - 1));
    const double scale = sol.y_start.lpNorm<Eigen::Infinity>();
    CHECK((sol.y.front() - sol.y_start).lpNorm<Eigen::Infinity>() < ip.periodic_tolerance * scale);
    CHECK((sol.y[ip.samples_per_beat] - sol.y_start).lpNorm<Eigen::Infinity>() == 0.0);  // end of that beat
    double err = 0;
    for (std::size_t k = 0; k < sol.t.size(); ++k) err = std::max(err, std::fabs(sol.y[k][0] - rc.exact(sol.t[k])));
    INFO("physical beats " << physical << ": max error " << err / units::mmHg << " mmHg");
    CHECK(err < 1e-4 * rc.exact(0.0));
  }
}

TEST_CASE("periodic: every sample is filled when T k / n rounds above the period (72 bpm)", "[periodic]") {
  // 60/72 s: T * 100 / 100 > T in floating point; the last sample used to be left empty (a crash in f(t, y)).
  RcCompartment rc;
  rc.T = 60.0 / 72.0;
  rc.inflow = SineInflow(rc.Q0, rc.Q1, rc.T);
  REQUIRE(rc.T * 100 / 100 > rc.T);
  Network net(rc.p);
  for (const std::string method : {"sdirk3", "cvode", "backward-euler"}) {
    IntegrationParams ip = rc.p.integration;
    ip.method = parse<IntegrationMethod>(method, "test");
    const PeriodicSolution sol = solve_periodic(net, rc.inflow, ip);
    INFO(method);
    REQUIRE(sol.y.size() == std::size_t(ip.physical_beats * ip.samples_per_beat + 1));
    for (std::size_t k = 0; k < sol.y.size(); ++k) REQUIRE(sol.y[k].size() == 1);
    // and the stepper itself, asked for a sample a hair beyond t_end
    auto stepper = make_time_stepper(net, rc.inflow, ip);
    std::vector<Eigen::VectorXd> samples;
    Eigen::VectorXd y;
    stepper->start(0.0, sol.y_start);
    stepper->advance_sampled(rc.T, {0.5 * rc.T, rc.T * (1 + 1e-15)}, samples, y);
    REQUIRE(samples.size() == 2);
    CHECK(samples[1].size() == 1);
  }
}
