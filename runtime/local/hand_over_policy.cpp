// The hand-over rules of the composed local model (runtime/local/hand_over_policy.h, docs/tables.md section 7).
#include "runtime/local/hand_over_policy.h"

#include <algorithm>
#include <cmath>

#include "common/units.h"

namespace vasotone {

bool HandOverPolicy::enabled(bool has_indicator, bool full_model_allowed) const {
  return tolerance_ < 1.0 && has_indicator && full_model_allowed;
}

HandOverPolicy::Decision& HandOverPolicy::decision_for(const ChemistryState& s) {
  Decision& d = decision_;
  if (d.no_ratio == s.no_ratio && d.mean_pressure == s.mean_pressure && d.data == s.data) return d;
  d = Decision{};
  d.no_ratio = s.no_ratio;
  d.mean_pressure = s.mean_pressure;
  d.data = s.data;
  return d;
}

void HandOverPolicy::judge_full_start(Decision& d, const ChemistryState& start, const SteadyComparison& c, double dt) {
  if (d.judged) return;
  d.judged = true;
  d.full = !settled(c, dt);
  if (d.full) {
    d.full_start = start;
    last_full_lambda_ = c.lambda_a;
  } else {
    notes_.say("settled", "the transient has settled: back on the table (said once)");
    last_full_lambda_.clear();
  }
}

void HandOverPolicy::measured(Decision& d, const LocalQuery& q, double indicator) const {
  d.measured = true;
  d.measured_at = q;
  d.indicator = indicator;
}

bool HandOverPolicy::measured_at(const Decision& d, const LocalQuery& q) {
  const LocalQuery& m = d.measured_at;
  return d.measured && m.no_ratio == q.no_ratio && m.mean_pressure == q.mean_pressure && m.pathology == q.pathology;
}

bool HandOverPolicy::switch_in(Decision& d, double indicator, const TransientModel& model) {
  // Judged after the step's fixed point (also the first step after a hand-back).
  d.judged = true;
  if (!(indicator > tolerance_)) return false;
  notes_.say("switching", "the tone is switching (" + model.indicator_text(indicator) + ", coupling.table_transient_tolerance = " +
                              note_number(tolerance_) +
                              "): slow steps on the full FE model until the state settles (said once)");
  d.full = true;
  last_full_lambda_.clear();  // a new switching episode: no previous full field to compare with
  return true;
}

bool HandOverPolicy::settled(const SteadyComparison& c, double dt) {
  if (!c.has_field) {
    notes_.say("no-field", "a state of the full model without its lambda_a field: mapped back onto the table at once");
    return true;
  }
  if (last_full_lambda_.size() == c.lambda_a.size() && c.departure <= tolerance_) {
    double change = 0;
    for (std::size_t e = 0; e < c.lambda_a.size(); ++e)
      change = std::max(change, std::abs(c.lambda_a[e] - last_full_lambda_[e]));
    if (change * units::minute / dt <= 0.1 * tolerance_) return true;
  }
  if (c.departure > 0.5 * tolerance_) return false;
  return c.ros_mismatch <= 0.5 * tolerance_;
}

}  // namespace vasotone
