#pragma once
// The table's lag model as the transient part of the composed local model (runtime/local/transient_model.h,
// docs/tables.md section 7). State: the table::kTransientRates first-order lags x_k' = r_k (N(t) - x_k) of the
// endothelial NO level (exact update over a step, lag_update()); the media means come from the tabulated steady
// state at N_eff = sum_k w_k x_k (w: the table's step-response fit), the mechanics from the tabulated state
// with the mean of the reconstructed element lambda_a field (TableInterpolator::transient_lambda_mean).
// Indicator: the max-norm departure of that field from the tabulated steady field with the same mean
// (TableInterpolator::departure_from_steady, lambda_a units); available for tables with per-element lags.
#include <string>
#include <vector>

#include "runtime/local/local_model_table.h"
#include "runtime/local/transient_model.h"

namespace vasotone {

class LagTransientModel final : public TransientModel {
 public:
  // Reads the table through `table` (whose interpolator gains the element fields on the first transient step).
  explicit LagTransientModel(const TableSteadyModel& table) : table_(table) {}

  std::string coverage_gap(int v) const override;
  bool has_indicator(int v) const override;
  bool owns(const ChemistryState& s) const override;
  std::vector<double> rest_state(int v, const LocalQuery& q) const override;  // every lag at q.no_ratio
  // Every lag at the N whose tabulated steady media-mean NO is other's (at q.mean_pressure).
  std::vector<double> state_for(const ChemistryState& other, int v, const LocalQuery& q) const override;
  double steady_no_ratio(const ChemistryState& s, int v) const override;  // N_eff of the lags
  TransientStep advance(const std::vector<double>& state, double n_start, int v, const LocalQuery& q, double dt,
                        bool with_indicator) const override;
  std::string indicator_text(double indicator) const override;
  std::string approximation(int v) const override;  // always: the lags are linear fits of a nonlinear response

 private:
  const TableSteadyModel& table_;
};

}  // namespace vasotone
