// The composed table model (runtime/local/composite_local_model.h).
#include "runtime/local/composite_local_model.h"

#include <cmath>

#include "common/errors.h"
#include "common/units.h"
#include "runtime/local/lag_transient_model.h"
#include "runtime/local/reduced_transient_model.h"
#include "runtime/local/table_cache.h"

namespace vasotone {

CompositeLocalModel::CompositeLocalModel(const Parameters& p, const LocalModelOptions& o,
                                         const TransientFactory& make_transient)
    : p_(p),
      o_(o),
      notes_(o.notify),
      table_(p, o, notes_),
      transient_(make_transient ? make_transient(table_) : std::make_unique<LagTransientModel>(table_)),
      policy_(p.coupling.table_transient_tolerance, notes_) {}

LocalResponse CompositeLocalModel::steady(const LocalQuery& q) {
  int v = -1;
  if (table_.usable(q, v)) return table_.steady(v, q);
  return full().steady(q);
}

ChemistryState CompositeLocalModel::steady_state(const LocalQuery& q) {
  int v = -1;
  if (!table_.usable(q, v)) return full().steady_state(q);
  ChemistryState s = table_.steady_state(v, q);
  s.data = transient_->rest_state(v, q);
  return s;
}

StepPlan CompositeLocalModel::plan_step(const ChemistryState& start, const LocalQuery& q, double dt) {
  (void)q;
  StepPlan plan;
  // Only a full-model start is decided here (stay, or hand back); a transient start is judged after the fixed point.
  HandOverPolicy::Decision* d = full_start_decision(start, dt);
  plan.estimate = d && d->full;
  return plan;
}

bool CompositeLocalModel::replan(const ChemistryState& start, const LocalQuery& q, double dt) {
  int v = -1;
  if (!table_.usable(q, v) || !transient_covers(v) || !hand_over_enabled(v)) return false;
  HandOverPolicy::Decision& d = policy_.decision_for(start);
  if (d.full) return false;  // on the full model already: it stays there for the step
  const double indicator =
      HandOverPolicy::measured_at(d, q) ? d.indicator : transient_step(start, v, q, dt, true, false).indicator;
  if (!policy_.switch_in(d, indicator, *transient_)) return false;
  // A transient start passed the test one step earlier: the tabulated steady state at its steady N stands for it.
  // A full-model start (the step after a hand-back) is itself.
  d.full_start = from_full(start) ? start : full_start_for(start, q);
  return true;
}

LocalResponse CompositeLocalModel::advance(const ChemistryState& start, const LocalQuery& q, double dt,
                                           ChemistryState* end) {
  if (!(dt > 0)) throw InputError("local model: a transient step needs dt > 0, got " + note_number(dt) + " s");
  int v = -1;
  if (!table_.usable(q, v) || !transient_covers(v)) return advance_off_table(start, q, dt, end);
  // The element lambda_a fields: for a transient model that reads them, and for judging a full-model start.
  if (transient_->uses_lambda_fields(v) || from_full(start)) table_.load_fields();
  // The model of the step as planned (plan_step, replan): every Aitken iterate of it takes the same one.
  const bool hand_over = hand_over_enabled(v);
  if (hand_over && from_full(start)) full_start_decision(start, dt);  // without plan_step: now
  HandOverPolicy::Decision& d = policy_.decision_for(start);
  if (hand_over && d.full) return full().advance(d.full_start, q, dt, end);
  TransientStep step;
  // Under --fallback=error the indicator is still measured: a step the table cannot vouch for is refused.
  const bool vouch = !hand_over && o_.fallback == Fallback::Error && transient_->has_indicator(v);
  try {
    step = transient_step(start, v, q, dt, hand_over || vouch, true);
  } catch (const SolverError& e) {
    if (hand_over || o_.fallback != Fallback::Error) throw;
    throw SolverError(std::string(e.what()) + "; --fallback=error forbids the full model (--fallback=full hands such steps to it)");
  }
  say_approximation(v, hand_over);
  if (!hand_over) judge_without_hand_over(step, vouch, q);
  if (hand_over) policy_.measured(d, q, step.indicator);  // judged by replan after the fixed point
  if (end) {
    *end = ChemistryState{};
    end->no_ratio = q.no_ratio;
    end->mean_pressure = q.mean_pressure;
    end->pathology = q.pathology;
    end->media = step.response.media;
    end->data = std::move(step.state);
  }
  return step.response;
}

std::optional<LocalResponse> CompositeLocalModel::advance_estimate(const ChemistryState& start, const LocalQuery& q,
                                                                   double dt) {
  // Only a step that stays on the full model is expensive; the policy's judgement is the one advance() uses.
  const HandOverPolicy::Decision* d = full_start_decision(start, dt);
  if (!d || !d->full) return std::nullopt;
  return transient_only(start, q, dt);
}

HandOverPolicy::Decision* CompositeLocalModel::full_start_decision(const ChemistryState& start, double dt) {
  if (!from_full(start) || !table_.in_use()) return nullptr;
  const int v = table_.variant(start.pathology);
  if (v < 0 || !transient_->coverage_gap(v).empty()) return nullptr;
  table_.load_fields();  // a full-model start is judged against the tabulated fields
  if (!hand_over_enabled(v)) return nullptr;
  HandOverPolicy::Decision& d = policy_.decision_for(start);
  if (!d.judged) policy_.judge_full_start(d, start, compare_with_table(start, v), dt);
  return &d;
}

LocalResponse CompositeLocalModel::advance_off_table(const ChemistryState& start, const LocalQuery& q, double dt,
                                                     ChemistryState* end) {
  if (from_full(start)) return full().advance(start, q, dt, end);
  notes_.say("convert-full", "transient continued on the full FE model from the tabulated steady state at N_eff");
  return full().advance(full_start_for(start, q), q, dt, end);
}

TransientStep CompositeLocalModel::transient_step(const ChemistryState& start, int v, const LocalQuery& q, double dt,
                                                  bool with_indicator, bool say_mapping) {
  if (transient_->owns(start)) return transient_->advance(start.data, start.no_ratio, v, q, dt, with_indicator);
  // A state of the full model (not said for the estimates: no state is handed over there).
  if (say_mapping)
    notes_.say("convert-table", "transient state of the full model mapped onto the table by its media-mean NO");
  return transient_->advance(transient_->state_for(start, v, q), start.no_ratio, v, q, dt, with_indicator);
}

LocalResponse CompositeLocalModel::transient_only(const ChemistryState& start, const LocalQuery& q, double dt) {
  if (!(dt > 0)) throw InputError("local model: a transient step needs dt > 0, got " + note_number(dt) + " s");
  int v = -1;
  if (!table_.usable(q, v) || !transient_covers(v)) return advance_off_table(start, q, dt, nullptr);
  if (transient_->uses_lambda_fields(v)) table_.load_fields();
  return transient_step(start, v, q, dt, false, false).response;
}

ChemistryState CompositeLocalModel::full_start_for(const ChemistryState& transient_start, const LocalQuery& q) {
  const double N = transient_->steady_no_ratio(transient_start, table_.variant(q.pathology));
  ChemistryState s = full().steady_state({N, transient_start.mean_pressure, transient_start.pathology});
  s.no_ratio = transient_start.no_ratio;  // the ramp of the step starts where the transient state's did
  return s;
}

HandOverPolicy::SteadyComparison CompositeLocalModel::compare_with_table(const ChemistryState& s, int v) const {
  HandOverPolicy::SteadyComparison c;
  if (full_) c.lambda_a = full_->active_stretch(s);
  c.has_field = c.lambda_a.size() == static_cast<std::size_t>(table_.num_elements());
  if (!c.has_field) return c;
  const TableInterpolator& T = table_.interpolator();
  c.departure = T.departure_from_steady(v, s.mean_pressure, c.lambda_a, s.no_ratio, nullptr);
  const double n_m = T.no_ratio_for_media_mean(v, s.mean_pressure, s.media.no_ratio);
  c.ros_mismatch = std::abs(s.media.ros_ratio - T.evaluate(v, s.mean_pressure, n_m, TableInterpolator::RosMean));
  return c;
}

// A transient step where no hand-over is possible. Outside the transient model's training envelope: below. Under
// --fallback=error a step whose indicator exceeds coupling.table_transient_tolerance (the lag model's lambda_a field
// departing from the tabulated steady field, where the tone switches) is refused: no answer the table cannot vouch
// for (docs/cli.md).
void CompositeLocalModel::judge_without_hand_over(const TransientStep& step, bool vouch, const LocalQuery& q) {
  if (step.outside_envelope) outside_envelope_without_hand_over(q);
  const double tolerance = p_.coupling.table_transient_tolerance;
  if (vouch && step.indicator > tolerance)
    throw SolverError("table " + table_.path() + ": a transient step (N = " + note_number(q.no_ratio) +
                      ", p_mean = " + note_number(q.mean_pressure / units::mmHg) +
                      " mmHg) that the table cannot vouch for: " + transient_->indicator_text(step.indicator) +
                      ", beyond coupling.table_transient_tolerance = " + note_number(tolerance) +
                      ", and --fallback=error forbids the full model (--fallback=full hands "
                      "such steps to it; `vasotone tables train` adds the reduced transient model)");
}

// Once per model: the transient model approximates the moving tone of a regulated wall (the lag model of a table
// without /reduced), and whether the steps it cannot vouch for go to the full model.
void CompositeLocalModel::say_approximation(int v, bool hand_over) {
  if (!p_.tone.regulation || !p_.media.smc) return;  // lambda_a does not move: the lags are exact
  const std::string what = transient_->approximation(v);
  if (what.empty()) return;
  notes_.say(
      "transient-approximation",
      what + (hand_over ? "; the steps where it departs beyond coupling.table_transient_tolerance run on the full model"
              : o_.fallback == Fallback::Error
                  ? "; --fallback=error refuses the steps where it departs beyond "
                    "coupling.table_transient_tolerance"
                  : "; no hand-over to the full model (coupling.table_transient_tolerance >= 1 or no FE "
                    "code): every such step is the lag model's"));
}

// A transient step outside the transient model's training envelope where no hand-over is possible: an error under
// --fallback=error (no answer the table cannot vouch for), a note otherwise (the hand-over switched off by
// coupling.table_transient_tolerance >= 1).
void CompositeLocalModel::outside_envelope_without_hand_over(const LocalQuery& q) {
  if (o_.fallback == Fallback::Error)
    throw SolverError("table " + table_.path() + ": the lambda_a field left the reduced transient model's training envelope (N = " +
                      note_number(q.no_ratio) + ", p_mean = " + note_number(q.mean_pressure / units::mmHg) +
                      " mmHg) and --fallback=error forbids the full model (--fallback=full hands such steps to it)");
  notes_.say("outside-envelope", "slow steps answered by the reduced transient model outside its training envelope "
                                 "(the hand-over to the full model is off: coupling.table_transient_tolerance >= 1)");
}

// The hand-over needs the transient model's indicator and the full model; with --fallback=error the transient
// model answers every transient step instead.
bool CompositeLocalModel::hand_over_enabled(int v) const {
  return policy_.enabled(transient_->has_indicator(v), o_.full_factory && o_.fallback == Fallback::Full);
}

bool CompositeLocalModel::transient_covers(int v) {
  const std::string gap = transient_->coverage_gap(v);
  if (gap.empty()) return true;
  table_.fall_back("transient", gap, ": transients on the full FE model");
  return false;
}

LocalModel& CompositeLocalModel::full() {
  if (!full_) {
    if (!o_.full_factory)
      throw InputError("table " + table_.path() + ": a query needs the full FE model, which this vasotone lacks");
    full_ = o_.full_factory(p_);
  }
  return *full_;
}

// The transient part: the table's reduced transient model where it has one (/reduced, docs/tables.md section 7.1),
// the lag model otherwise.
std::unique_ptr<LocalModel> make_table_local_model(const Parameters& p, const LocalModelOptions& o) {
  return std::make_unique<CompositeLocalModel>(p, o, [&p](const TableSteadyModel& t) -> std::unique_ptr<TransientModel> {
    if (t.in_use()) {
      auto reduced = cached_reduced(t.path(), p.coupling.reduced_chemistry_modes);
      if (!reduced->empty()) return std::make_unique<ReducedTransientModel>(t, p, reduced);
    }
    return std::make_unique<LagTransientModel>(t);
  });
}

}  // namespace vasotone
