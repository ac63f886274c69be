#pragma once
// The table path's local model (make_table_local_model, runtime/local/local_model.h): one LocalModel composed of plain
// parts, each with its own state (docs/tables.md section 7):
//   - TableSteadyModel (runtime/local/local_model_table.h): the table's steady interpolation; which queries it covers;
//   - a TransientModel (runtime/local/transient_model.h; today LagTransientModel, runtime/local/lag_transient_model.h):
//   the
//     slow transient between the tabulated steady states, with its a-posteriori indicator;
//   - the full FE model (LocalModelOptions::full_factory), made on the first query that needs it;
//   - a HandOverPolicy (runtime/local/hand_over_policy.h): when a slow step goes to the full model and when it comes
//     back (coupling.table_transient_tolerance).
// Who answers a query:
//   steady(q), steady_state(q): the table if it covers q, else the full model;
//   plan_step(start, q, dt), before a slow step's fixed point: a full-model start stays on the full model (an
//     estimate offered) or is handed back to the transient model, by the policy; a transient start stays;
//   advance(start, q, dt): the full model if the table or the transient model does not cover q (a transient
//     state is continued from the tabulated steady state that stands for it); else the model of the plan (the
//     transient model measuring its indicator, or the full model);
//   replan(start, q, dt), after the fixed point: the policy judges the transient model's indicator at the
//     accepted q (switch in: the step is solved again on the full model, and the slow steps after it run there);
//   advance_estimate(start, q, dt): while a step runs on the full model, the transient model's answer (the
//     coupling's initial guess, runtime/coupling/slow_step.h); std::nullopt otherwise.
// A state of the full model is mapped onto the transient model by its media-mean NO (said once), a transient
// state onto the full model by the tabulated steady state at its steady_no_ratio().
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "runtime/local/hand_over_policy.h"
#include "runtime/local/local_model.h"
#include "runtime/local/local_model_table.h"
#include "runtime/local/model_notes.h"
#include "runtime/local/transient_model.h"

namespace vasotone {

class CompositeLocalModel final : public LocalModel {
 public:
  // Makes the transient part over the table part (empty: the table's lag model, LagTransientModel).
  using TransientFactory = std::function<std::unique_ptr<TransientModel>(const TableSteadyModel&)>;
  // InputError as make_table_local_model.
  CompositeLocalModel(const Parameters& p, const LocalModelOptions& o, const TransientFactory& make_transient = {});
  CompositeLocalModel(const CompositeLocalModel&) = delete;  // the parts refer to each other
  CompositeLocalModel& operator=(const CompositeLocalModel&) = delete;

  LocalResponse steady(const LocalQuery& q) override;
  ChemistryState steady_state(const LocalQuery& q) override;
  LocalResponse advance(const ChemistryState& start, const LocalQuery& q, double dt, ChemistryState* end) override;
  StepPlan plan_step(const ChemistryState& start, const LocalQuery& q, double dt) override;
  bool replan(const ChemistryState& start, const LocalQuery& q, double dt) override;
  std::optional<LocalResponse> advance_estimate(const ChemistryState& start, const LocalQuery& q, double dt) override;
  std::string describe() const override { return table_.describe(); }
  bool uses_table() const override { return table_.in_use(); }
  std::string table_file() const override { return table_.in_use() ? table_.path() : std::string(); }

 private:
  // The step when the table does not cover q or the transient model not its variant: on the full model.
  LocalResponse advance_off_table(const ChemistryState& start, const LocalQuery& q, double dt, ChemistryState* end);
  // The transient model's step from `start` (a full-model state mapped onto it first; said if say_mapping).
  TransientStep transient_step(const ChemistryState& start, int v, const LocalQuery& q, double dt, bool with_indicator,
                               bool say_mapping);
  // The transient model's answer alone (never handed over): the estimate of advance_estimate().
  LocalResponse transient_only(const ChemistryState& start, const LocalQuery& q, double dt);
  // The full model's start standing for a transient state: its steady state at the state's steady N.
  ChemistryState full_start_for(const ChemistryState& transient_start, const LocalQuery& q);
  // The policy's decision for a full-model start, judged once (stay or hand back); null for a transient start or
  // where no hand-over is possible.
  HandOverPolicy::Decision* full_start_decision(const ChemistryState& start, double dt);
  // What the policy's hand-back rule measures on a full-model state s (variant v).
  HandOverPolicy::SteadyComparison compare_with_table(const ChemistryState& s, int v) const;
  bool hand_over_enabled(int v) const;
  void judge_without_hand_over(const TransientStep& step, bool vouch, const LocalQuery& q);
  void say_approximation(int v, bool hand_over);
  void outside_envelope_without_hand_over(const LocalQuery& q);
  bool transient_covers(int v);  // notes / refuses as the table does when it does not
  LocalModel& full();
  // Whether s is a state of the full model (made only once the full model is).
  bool from_full(const ChemistryState& s) const { return full_ && full_->owns(s); }

  Parameters p_;
  LocalModelOptions o_;
  ModelNotes notes_;  // shared by the parts: each note once per model
  TableSteadyModel table_;
  std::unique_ptr<TransientModel> transient_;
  HandOverPolicy policy_;
  std::unique_ptr<LocalModel> full_;  // made on first use
};

}  // namespace vasotone
