// The table's lag model (runtime/local/lag_transient_model.h).
#include "runtime/local/lag_transient_model.h"

#include <algorithm>
#include <array>

namespace vasotone {

std::string LagTransientModel::coverage_gap(int v) const {
  if (table_.interpolator().has_transient(v)) return {};
  return "table " + table_.path() + " has no transient (step-response) fit for " +
         table_.interpolator().variant_info(v).name();
}

std::string LagTransientModel::approximation(int v) const {
  return "table " + table_.path() + " has no reduced transient model for " +
         table_.interpolator().variant_info(v).name() +
         " (/reduced: `vasotone tables train` adds it): its transient steps use the lag model (docs/tables.md section "
         "7), up to 7 % off the full model in A(p) while the tone switches";
}

bool LagTransientModel::has_indicator(int v) const { return table_.interpolator().has_element_fields(v); }

bool LagTransientModel::owns(const ChemistryState& s) const {
  return s.data.size() == static_cast<std::size_t>(table::kTransientRates);
}

std::vector<double> LagTransientModel::rest_state(int v, const LocalQuery& q) const {
  (void)v;
  return std::vector<double>(table::kTransientRates, q.no_ratio);
}

std::vector<double> LagTransientModel::state_for(const ChemistryState& other, int v, const LocalQuery& q) const {
  LocalQuery at = q;
  at.no_ratio = table_.interpolator().no_ratio_for_media_mean(v, q.mean_pressure, other.media.no_ratio);
  return rest_state(v, at);
}

double LagTransientModel::steady_no_ratio(const ChemistryState& s, int v) const {
  if (v < 0 || s.data.size() != static_cast<std::size_t>(table::kTransientRates)) return s.no_ratio;
  if (!table_.interpolator().has_transient(v)) return s.no_ratio;
  const auto w = table_.interpolator().transient_weights(v, s.mean_pressure);
  double n = 0;
  for (int k = 0; k < table::kTransientRates; ++k) n += w[k] * s.data[k];
  return n;
}

TransientStep LagTransientModel::advance(const std::vector<double>& state, double n_start, int v, const LocalQuery& q,
                                         double dt, bool with_indicator) const {
  const TableInterpolator& T = table_.interpolator();
  std::array<double, table::kTransientRates> x{};
  std::copy(state.begin(), state.end(), x.begin());
  const auto& rates = table::transient_rates();
  for (int k = 0; k < table::kTransientRates; ++k) x[k] = lag_update(x[k], rates[k], n_start, q.no_ratio, dt);
  const auto w = T.transient_weights(v, q.mean_pressure);
  double n_eff = 0;
  for (int k = 0; k < table::kTransientRates; ++k) n_eff += w[k] * x[k];
  TransientStep out;
  // With the lambda_a fields the mechanics (and so the lumen law) come from n_lambda below: build it once.
  out.response = T.response(v, q.mean_pressure, n_eff, table_.pchip_law() && !T.has_lambda_fields(v));
  if (with_indicator) {
    const std::vector<double> field = T.transient_lambda_elements(v, q.mean_pressure, x.data(), table_.num_elements());
    out.indicator = T.departure_from_steady(v, q.mean_pressure, field, n_eff, nullptr);
  }
  if (T.has_lambda_fields(v)) {
    // Mechanics from the tabulated state with the transient field's mean lambda_a; NO/ROS from N_eff.
    const double lambda_mean = T.transient_lambda_mean(v, q.mean_pressure, x.data());
    const double n_lambda = T.no_ratio_for_lambda_mean(v, q.mean_pressure, lambda_mean, n_eff);
    const LocalResponse m = T.response(v, q.mean_pressure, n_lambda, table_.pchip_law());
    out.response.surrogate = m.surrogate;
    out.response.unloaded_radius = m.unloaded_radius;
    out.response.fit_rms = m.fit_rms;
    out.response.media.lambda_a = lambda_mean;
  }
  out.state.assign(x.begin(), x.end());
  return out;
}

std::string LagTransientModel::indicator_text(double indicator) const {
  return "the transient lambda_a field departs " + note_number(indicator) +
         " from the tabulated steady field with its mean";
}

}  // namespace vasotone
