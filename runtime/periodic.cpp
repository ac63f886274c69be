#include "runtime/periodic.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "common/errors.h"
#include "common/units.h"
#include "runtime/time_stepper.h"

namespace vasotone {

PeriodicSolution solve_periodic(const Network& net, const Inflow& inflow, const IntegrationParams& ip,
                                const Eigen::VectorXd& y0) {
  PeriodicSolution sol;
  const double T = inflow.period();
  sol.period = T;
  Eigen::VectorXd y = y0.size() == net.num_states() ? y0 : net.steady_state(inflow.mean_flow());
  auto stepper = make_time_stepper(net, inflow, ip);

  // Preliminary beats until periodic: each beat maps its start state x to its end state Phi(x); we stop when
  // |Phi(x) - x| is below tolerance. With acceleration, the start of the next beat is chosen by Anderson
  // mixing of the previous beats (for a linear network the beat map is affine and this converges in about
  // as many beats as there are slow modes); without it, x_{k+1} = Phi(x_k) as in the paper.
  const bool anderson = ip.periodic_acceleration == "anderson";
  const int m_max = std::max(1, std::min(net.num_states(), 6));
  std::vector<Eigen::VectorXd> X, G;  // history of beat starts and residuals g = Phi(x) - x
  Eigen::VectorXd x = y, phi;
  int beats = 0;
  for (;;) {
    stepper->start(0.0, x);
    stepper->advance(T, phi);
    sol.steps += stepper->steps();
    ++beats;
    const Eigen::VectorXd g = phi - x;
    const double scale = std::max(phi.lpNorm<Eigen::Infinity>(), units::mmHg);
    sol.periodic_change = g.lpNorm<Eigen::Infinity>() / scale;
    if (!phi.allFinite()) throw SolverError("periodic steady state: non-finite pressures after beat " + std::to_string(beats));
    if (sol.periodic_change < ip.periodic_tolerance) break;
    if (beats >= ip.max_beats) {
      char detail[160];
      std::snprintf(detail, sizeof detail, " beats (cycle-to-cycle change %.3g > integration.periodic_tolerance %.3g)",
                    sol.periodic_change, ip.periodic_tolerance);
      throw SolverError("periodic steady state not reached after " + std::to_string(beats) + detail);
    }
    if (!anderson) {
      x = phi;
      continue;
    }
    X.push_back(x);
    G.push_back(g);
    if (static_cast<int>(X.size()) > m_max + 1) {
      X.erase(X.begin());
      G.erase(G.begin());
    }
    const int m = static_cast<int>(X.size()) - 1;
    if (m == 0) {
      x = phi;
      continue;
    }
    Eigen::MatrixXd dG(x.size(), m), dX(x.size(), m);
    for (int j = 0; j < m; ++j) {
      dG.col(j) = G[j + 1] - G[j];
      dX.col(j) = X[j + 1] - X[j];
    }
    const Eigen::VectorXd gamma = dG.colPivHouseholderQr().solve(g);
    Eigen::VectorXd next = x + g - (dX + dG) * gamma;
    if (!next.allFinite()) {  // degenerate history: restart from plain iteration
      X.clear();
      G.clear();
      next = phi;
    }
    x = next;
  }
  y = phi;
  sol.beats_to_periodic = beats;
  sol.y_start = y;

  // Physical beats, sampled (time restarts at 0: the inflow is T-periodic).
  stepper->start(0.0, y);
  const double t0 = 0.0;
  const int n = ip.physical_beats * ip.samples_per_beat;
  sol.t.resize(n + 1);
  sol.y.resize(n + 1);
  sol.f.resize(n + 1);
  for (int k = 0; k <= n; ++k) {
    const double tk = t0 + T * k / ip.samples_per_beat;
    if (k > 0) stepper->advance(tk, y);
    sol.t[k] = tk - t0;
    sol.y[k] = y;
    net.rhs(inflow.flow(tk), y, sol.f[k]);
  }
  sol.steps += stepper->steps();

  // Time averages by the trapezoidal rule (periodic integrands: spectrally accurate where smooth).
  const int ns = static_cast<int>(net.segment_names().size());
  sol.segments.resize(ns);
  for (int s = 0; s < ns; ++s) {
    SegmentSummary& m = sol.segments[s];
    m.p_min = m.r_min = std::numeric_limits<double>::infinity();
    m.p_max = m.r_max = -std::numeric_limits<double>::infinity();
    double wsum = 0;
    for (int k = 0; k <= n; ++k) {
      const SegmentState st = net.segment_state(s, sol.y[k], sol.f[k]);
      const double w = (k == 0 || k == n) ? 0.5 : 1.0;
      wsum += w;
      m.tawss += w * st.tau;
      m.p_mean += w * st.p;
      m.q_mean += w * st.q;
      m.r_mean += w * st.radius;
      m.R_mean += w * st.resistance;
      m.C_mean += w * st.compliance;
      m.p_min = std::min(m.p_min, st.p);
      m.p_max = std::max(m.p_max, st.p);
      m.r_min = std::min(m.r_min, st.radius);
      m.r_max = std::max(m.r_max, st.radius);
    }
    m.tawss /= wsum;
    m.p_mean /= wsum;
    m.q_mean /= wsum;
    m.r_mean /= wsum;
    m.R_mean /= wsum;
    m.C_mean /= wsum;
  }
  return sol;
}

}  // namespace vasotone
