// The 0D network against closed-form solutions: steady chain, sinusoidally driven RC compartment,
// junction mass balance, and the analytic Jacobian against finite differences.
#include <catch2/catch.hpp>

#include <cmath>

#include "common/units.h"
#include "runtime/global/inflow.h"
#include "runtime/global/network.h"
#include "runtime/global/periodic.h"

using namespace vasotone;

namespace {
// A sampled inflow Q0 + Q1 sin(2 pi t / T) (tabulated finely; linear interpolation error ~ (dt)^2).
TabulatedInflow sine_inflow(double Q0, double Q1, double T, int n = 20000) {
  std::vector<double> t(n + 1), q(n + 1);
  for (int i = 0; i <= n; ++i) {
    t[i] = T * i / n;
    q[i] = Q0 + Q1 * std::sin(2 * units::pi * t[i] / T);
  }
  return TabulatedInflow(t, q);
}

Parameters chain(double R1, double C1, double R2, double C2) {
  Parameters p;
  p.network.segments.clear();
  SegmentParams a, b;
  a.name = "a";
  a.from = "heart";
  a.to = "mid";
  a.resistance = R1;
  a.compliance = C1;
  b.name = "b";
  b.from = "mid";
  b.to = "venous";
  b.resistance = R2;
  b.compliance = C2;
  p.network.segments["a"] = a;
  p.network.segments["b"] = b;
  p.network.outlet_pressure = 5 * units::mmHg;
  return p;
}
// The analytic Jacobian of the network's rhs against central differences with step h (relative tolerance eps,
// absolute margin rel_margin ||J||).
void require_jacobian_matches_fd(const Network& net, double q, const Eigen::VectorXd& y, double h, double eps,
                                 double rel_margin) {
  Eigen::MatrixXd J;
  net.jacobian(q, y, J);
  for (int c = 0; c < y.size(); ++c) {
    Eigen::VectorXd yp = y, ym = y, fp, fm;
    yp[c] += h;
    ym[c] -= h;
    net.rhs(q, yp, fp);
    net.rhs(q, ym, fm);
    const Eigen::VectorXd fd = (fp - fm) / (2 * h);
    for (int r = 0; r < y.size(); ++r) REQUIRE(J(r, c) == Approx(fd[r]).epsilon(eps).margin(rel_margin * J.norm()));
  }
}
}  // namespace

TEST_CASE("network: steady inflow through a passive chain gives P = P_out + Q sum(R)", "[network][analytic]") {
  const double R1 = 0.1 * units::mmHg_s_per_mL, R2 = 1.0 * units::mmHg_s_per_mL;
  Parameters p = chain(R1, 0.5 * units::mL_per_mmHg, R2, 0.01 * units::mL_per_mmHg);
  Network net(p);
  const double Q = 90 * units::mL_per_s;
  TabulatedInflow steady({0.0, 1.0}, {Q, Q});
  for (const std::string method : {"cvode", "backward-euler", "sdirk3"}) {
    p.integration.method = parse<IntegrationMethod>(method, "test");
    const PeriodicSolution sol = solve_periodic(net, steady, p.integration);
    const double p_in = sol.y.back()[0];
    const double expected = p.network.outlet_pressure + Q * (R1 + R2);
    REQUIRE(p_in == Approx(expected).epsilon(1e-8));
    const int sa = net.segment_index("a");
    REQUIRE(sol.segments[sa].q_mean == Approx(Q).epsilon(1e-8));
  }
}

TEST_CASE("network: sinusoidal inflow into one RC compartment has the analytic amplitude and phase",
          "[network][analytic]") {
  // C dP/dt = Q0 + Q1 sin(w t) - (P - P_out)/R  =>  P = P_out + R Q0 + R Q1 sin(w t - phi)/sqrt(1 + (w R C)^2),
  // phi = atan(w R C).
  Parameters p;
  p.network.segments.clear();
  SegmentParams s;
  s.name = "rc";
  s.from = "heart";
  s.to = "venous";
  s.resistance = 1.0 * units::mmHg_s_per_mL;
  s.compliance = 0.3 * units::mL_per_mmHg;
  p.network.segments["rc"] = s;
  Network net(p);
  const double T = 1.0, Q0 = 80 * units::mL_per_s, Q1 = 40 * units::mL_per_s, w = 2 * units::pi / T;
  const TabulatedInflow inflow = sine_inflow(Q0, Q1, T);
  const double R = s.resistance, C = s.compliance;
  const double amp = R * Q1 / std::sqrt(1 + w * R * C * w * R * C), phi = std::atan(w * R * C);
  for (const std::string method : {"cvode", "backward-euler", "sdirk3"}) {
    p.integration.method = parse<IntegrationMethod>(method, "test");
    p.integration.steps_per_beat = 20000;  // BE phase error ~ w dt / 2
    p.integration.samples_per_beat = 400;
    const PeriodicSolution sol = solve_periodic(net, inflow, p.integration);
    double max_err = 0;
    for (std::size_t k = 0; k < sol.t.size(); ++k) {
      const double exact = p.network.outlet_pressure + R * Q0 + amp * std::sin(w * sol.t[k] - phi);
      max_err = std::max(max_err, std::fabs(sol.y[k][0] - exact));
    }
    INFO(method << ": max error " << max_err / units::mmHg << " mmHg of amplitude " << amp / units::mmHg);
    REQUIRE(max_err < 2e-3 * amp);
  }
}

TEST_CASE("network: flow splits at a bifurcation conserve mass at every instant", "[network][conservation]") {
  Parameters p;
  p.network.segments.clear();
  auto seg = [&](const std::string& n, const std::string& f, const std::string& t, double R, double C, bool active) {
    SegmentParams s;
    s.name = n;
    s.from = f;
    s.to = t;
    s.resistance = R * units::mmHg_s_per_mL;
    s.compliance = C * units::mL_per_mmHg;
    s.active = active;
    p.network.segments[n] = s;
  };
  seg("aorta", "heart", "bif", 0.05, 0.5, false);
  seg("left", "bif", "l_out", 0, 0, true);
  seg("right", "bif", "r_out", 0.5, 0.05, false);
  seg("left_bed", "l_out", "venous", 1.5, 0.001, false);
  seg("right_bed", "r_out", "venous", 2.0, 0.001, false);
  Network net(p);
  net.set_surrogate(net.segment_index("left"), Surrogate::table4_basal());
  const auto inflow = make_inflow(p);
  const PeriodicSolution sol = solve_periodic(net, *inflow, p.integration);
  const int a = net.segment_index("aorta"), l = net.segment_index("left"), r = net.segment_index("right");
  double worst = 0;
  for (std::size_t k = 0; k < sol.t.size(); ++k) {
    const auto sa = net.segment_state(a, sol.y[k], sol.f[k]);
    const auto sl = net.segment_state(l, sol.y[k], sol.f[k]);
    const auto sr = net.segment_state(r, sol.y[k], sol.f[k]);
    worst = std::max(worst, std::fabs(sa.q_down - sl.q_up - sr.q_up) / (units::mL_per_s));
    REQUIRE(sa.q_up == Approx(inflow->flow(sol.t[k])).margin(1e-12));  // inlet takes Q_h
  }
  REQUIRE(worst < 1e-9);  // mL/s
  // Over a period, what enters leaves: mean outflows of the beds add up to the mean inflow.
  const double out = sol.segments[net.segment_index("left_bed")].q_mean + sol.segments[net.segment_index("right_bed")].q_mean;
  REQUIRE(out == Approx(inflow->mean_flow()).epsilon(1e-4));
}

TEST_CASE("network: analytic Jacobian matches central differences", "[network][jacobian]") {
  Parameters p;
  Network net(p);
  net.set_surrogate(net.segment_index("active"), Surrogate::table4_basal());
  Eigen::VectorXd y(3);
  y << 120 * units::mmHg, 95 * units::mmHg, 93 * units::mmHg;
  require_jacobian_matches_fd(net, 200 * units::mL_per_s, y, 1e-3 * units::mmHg, 1e-6, 1e-9);
}

namespace {
// The active segment's PCHIP law through Table 4's basal curve on 20 graded sweep points to 450 mmHg.
Surrogate pchip_basal_law() {
  const Surrogate fit = Surrogate::table4_basal();
  SweepParams sw;
  sw.max_pressure = 450 * units::mmHg;
  sw.steps = 20;
  sw.grading = 4;
  std::vector<double> p, A;
  for (int k = 0; k <= sw.steps; ++k) {
    p.push_back(sw.pressure(k));
    A.push_back(fit.area(p.back()));
  }
  return make_area_law(fit, p, A, SurrogateLaw::Pchip, "test");
}
}  // namespace

TEST_CASE("network: analytic Jacobian matches central differences with the PCHIP law", "[network][jacobian]") {
  Parameters p;
  Network net(p);
  net.set_surrogate(net.segment_index("active"), pchip_basal_law());
  const double q = 200 * units::mL_per_s;
  // Inside sweep intervals (the law's second derivative jumps at its nodes).
  for (double base : {83.0, 121.0, 233.0}) {
    Eigen::VectorXd y(3);
    y << (base + 25) * units::mmHg, (base + 1.3) * units::mmHg, base * units::mmHg;
    require_jacobian_matches_fd(net, q, y, 1e-4 * units::mmHg, 1e-5, 1e-8);
  }
}

TEST_CASE("network: Newton on the steady network with the PCHIP law converges quadratically", "[network][order]") {
  // f(y) = 0 of the steady network under a constant inflow, Newton with the analytic Jacobian: the observed
  // order q of e_{j+1} ~ C e_j^q (the law is C^2 inside its intervals, where the iterates end up).
  Parameters p;
  Network net(p);
  net.set_surrogate(net.segment_index("active"), pchip_basal_law());
  const double q = 93.33 * units::mL_per_s;
  Eigen::VectorXd y = Eigen::VectorXd::Constant(3, 60 * units::mmHg), f;
  Eigen::MatrixXd J;
  std::vector<double> res;
  for (int it = 0; it < 12; ++it) {
    net.rhs(q, y, f);
    res.push_back(f.norm());
    if (f.norm() < 1e-300) break;
    net.jacobian(q, y, J);
    y -= J.partialPivLu().solve(f);
  }
  const Eigen::VectorXd y_net = net.steady_state(q);
  CHECK((y - y_net).norm() < 1e-9 * y.norm());
  // Best observed order over consecutive triples above round-off.
  double best = 0;
  for (std::size_t j = 2; j < res.size(); ++j)
    if (res[j] > 1e-12 * res[0] && res[j - 1] < 1e-2 * res[0])
      best = std::max(best, std::log(res[j] / res[j - 1]) / std::log(res[j - 1] / res[j - 2]));
  INFO("residual norms: " << res[0] << " ... , best observed order " << best);
  CHECK(best > 1.8);
}

TEST_CASE("network: the periodic solve with the PCHIP law through a sigmoid converges to the sigmoid's",
          "[network][order]") {
  // Nodes sampled from Table 4's basal Eq. 27 row; the periodic mean pressure and TAWSS of the active segment
  // approach those of the Eq. 27 law itself as the nodes double (observed order > 2.5).
  Parameters p;
  p.integration.method = IntegrationMethod::Sdirk3;
  p.integration.sdirk_steps_per_beat = 400;
  p.integration.periodic_tolerance = 1e-10;
  const Surrogate fit = Surrogate::table4_basal();
  CosinePulse inflow(2.0, 93.33 * units::mL);
  auto tawss_with = [&](const Surrogate& law) {
    Network net(p);
    net.set_surrogate(net.segment_index("active"), law);
    return solve_periodic(net, inflow, p.integration).segments[net.segment_index("active")].tawss;
  };
  const double ref = tawss_with(fit);
  std::vector<double> err;
  for (int n : {8, 16, 32}) {
    SweepParams sw;
    sw.max_pressure = 450 * units::mmHg;
    sw.steps = n;
    std::vector<double> pk, Ak;
    for (int k = 0; k <= n; ++k) {
      pk.push_back(sw.pressure(k));
      Ak.push_back(fit.area(pk.back()));
    }
    err.push_back(std::fabs(tawss_with(make_area_law(fit, pk, Ak, SurrogateLaw::Pchip, "test")) - ref) / ref);
  }
  INFO("relative TAWSS errors " << err[0] << " " << err[1] << " " << err[2]);
  CHECK(err[2] < err[1]);
  CHECK(std::log2(err[1] / err[2]) > 2.5);
  CHECK(err[2] < 1e-4);
}

namespace {
// One free node (the inlet) drained to the outlet by an active segment whose lumen law opens over a few mmHg
// (Eq. 27 with b = 10 around c = 75 mmHg: the closed lumen has 1 % of the open one's area) and by a passive
// reservoir segment (large resistance, the node's compliance). Under a steady inflow of 50 mL/s the plain
// Newton from P_out = 0 cycles between the closed branch (0.38 mmHg) and the open branch (2388 mmHg).
struct StiffLawNetwork {
  Parameters p;
  Surrogate law = Surrogate::from_paper_units(1.7, 10.0, 75.0, 0.02);
  StiffLawNetwork() {
    p.network.segments.clear();
    SegmentParams a, r;
    a.name = "stiff";
    a.from = "heart";
    a.to = "venous";
    a.active = true;
    a.length = 0.3;
    r.name = "reservoir";
    r.from = "heart";
    r.to = "venous";
    r.resistance = 1000 * units::mmHg_s_per_mL;
    r.compliance = 0.5 * units::mL_per_mmHg;
    p.network.segments["stiff"] = a;
    p.network.segments["reservoir"] = r;
    p.network.outlet_pressure = 0.0;
  }
  // The node balance N(P) = Q - q_stiff(P) - q_reservoir(P) written out independently of the network code.
  double balance(double Q, double P) const {
    const double A = law.area(0.5 * P);
    return Q - P * A * A / (8 * units::pi * p.blood.viscosity * 0.3) - P / (1000 * units::mmHg_s_per_mL);
  }
};
}  // namespace

TEST_CASE("network: the steady-state line search converges where plain Newton cycles (stiff lumen law)",
          "[network][newton]") {
  StiffLawNetwork s;
  Network net(s.p);
  net.set_surrogate(net.segment_index("stiff"), s.law);
  const double Q = 50 * units::mL_per_s;
  // Plain Newton (full steps) from P_out, as the cold start was before the line search: a 2-cycle.
  Eigen::VectorXd y = Eigen::VectorXd::Constant(1, 0.0), f;
  Eigen::MatrixXd J;
  std::vector<double> iterates;
  for (int it = 0; it < 100; ++it) {
    net.rhs(Q, y, f);
    net.jacobian(Q, y, J);
    y -= J.partialPivLu().solve(f);
    iterates.push_back(y[0]);
  }
  const std::size_t n = iterates.size();
  INFO("plain Newton's last iterates " << iterates[n - 2] / units::mmHg << ", " << iterates[n - 1] / units::mmHg
                                       << " mmHg");
  CHECK(std::fabs(iterates[n - 1] - iterates[n - 3]) < 1e-9 * std::fabs(iterates[n - 1]));  // period 2 ...
  CHECK(std::fabs(iterates[n - 1] - iterates[n - 2]) > 100 * units::mmHg);                   // ... far apart
  // The root by bisection of the monotone node balance.
  double lo = 0, hi = 1000 * units::mmHg;
  REQUIRE(s.balance(Q, lo) > 0);
  REQUIRE(s.balance(Q, hi) < 0);
  for (int k = 0; k < 200 && hi - lo > 1e-12 * hi; ++k) (s.balance(Q, 0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
  const Eigen::VectorXd ys = net.steady_state(Q);
  INFO("line-search Newton " << ys[0] / units::mmHg << " mmHg, bisection " << lo / units::mmHg << " mmHg");
  REQUIRE(ys[0] == Approx(0.5 * (lo + hi)).epsilon(1e-9));
  CHECK(ys[0] / units::mmHg == Approx(105.536).epsilon(1e-4));  // the Python model of the same balance
}

TEST_CASE("network: a lumen law that is not positive and finite over its range is refused, naming it", "[network]") {
  // issue 27: a surrogate with negative area gave exit 0 with null TAWSS; one overflowing gave inf.
  Parameters p;
  Network net(p);
  const int s = net.active_segments().front();
  Surrogate negative = Surrogate::table4_basal();
  negative.coefficients.d = -2 * negative.coefficients.a;  // A(0) = a / (1 + e^b) + d < 0
  CHECK_THROWS_WITH(net.set_surrogate(s, negative), Catch::Contains("at 0.000000 mmHg is not positive"));
  Surrogate huge = Surrogate::table4_basal();
  huge.coefficients.a = huge.coefficients.d = 1.7e308;  // a / (1 + e^b) + d = 1.5 a > DBL_MAX
  huge.coefficients.b = 1e-3;
  CHECK_THROWS_WITH(net.set_surrogate(s, huge), Catch::Contains("is not finite"));
  Surrogate ranged = Surrogate::table4_basal();
  ranged.p_hi = 400 * units::mmHg;  // within its range the basal law is positive and finite: accepted
  CHECK_NOTHROW(net.set_surrogate(s, ranged));
}
