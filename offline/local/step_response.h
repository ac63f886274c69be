#pragma once
// Step response of the wall chemistry, reduced to first-order lags, for slow-time transients from a
// table (common/table/table_io.h kTransientRates, runtime/local/table_interpolator.h, docs/tables.md).
//
// For a linear chemistry the media-mean NO ratio m(t) responds to the endothelial ratio N(t) through a
// convolution whose normalised step response y(t) = (m(t) - m(0)) / (m(inf) - m(0)) is a sum of decaying
// modes. Fitting y(t) ~ sum_k w_k (1 - exp(-r_k t)) with fixed log-spaced rates r_k and w_k >= 0,
// sum w_k = 1, gives lags x_k' = r_k (N - x_k) whose mix N_eff = sum w_k x_k makes m_ss(N_eff) track
// m(t) (exactly for a linear chemistry, approximately for Eq. 22's bilinear reaction).
#include <array>
#include <vector>

#include "common/parameters.h"
#include "common/table/table_io.h"

namespace vasotone::offline {

struct LagFit {
  std::array<double, table::kTransientRates> weights{};  // on table::transient_rates()
  double rms = 0;                                        // rms of the fitted minus the given y
};
// Non-negative least squares (Lawson-Hanson) with sum w = 1 enforced by a heavily weighted row.
LagFit fit_lags(const std::vector<double>& t, const std::vector<double>& y);

struct StepResponse {
  std::vector<double> t;   // s, chemistry steps after the step
  std::vector<double> y;   // normalised media-mean NO response (0 before, -> 1)
  double m0 = 1, m_inf = 1;  // media-mean NO ratio before and at the new steady state
  LagFit fit;
  // Per radial row j of healthy media elements (j = 0 at the intima): normalised row-mean NO response
  // and its lag fit (rows whose NO does not respond are given the media-mean fit).
  std::vector<std::vector<double>> row_y;
  std::vector<LagFit> row_fit;
};
// Steady state at N and p_mean, then a step N -> N + dN at t = 0 held for `duration` s, with the
// transient of WallChemistry::advance (deformation updated every coupling.slow_time_step). Throws
// SolverError if a solve fails.
StepResponse no_step_response(const Parameters& p, double no_ratio, double mean_pressure, double dN, double duration);

}  // namespace vasotone::offline
