#pragma once
// When the composed local model (runtime/local/composite_local_model.h) hands slow steps to the full FE model and when
// it hands them back: the rules of docs/tables.md section 7, with the tolerance coupling.table_transient_tolerance.
//   - Switch in: a slow step whose accepted transient answer (the one at the step's fixed point) has an indicator
//     (TransientModel, e.g. the lag model's lambda_a departure) beyond the tolerance is solved again on the full
//     model (LocalModel::replan), and so are the slow steps after it.
//   - Stay: a start state of the full model stays on it until settled().
//   - Hand back: settled() is true; the composed model maps the state onto the transient model and that step is
//     judged like any other.
// A decision is kept per start state (all Aitken iterates of one slow step share the start): made before the step's
// fixed point (LocalModel::plan_step: a full-model start stays or is handed back), changed at most once after it
// (LocalModel::replan: switch in), so every evaluation of one fixed point is answered by one model
// (runtime/coupling/slow_step.h). The policy holds no model: the composed model measures, the policy decides and
// says so.
#include <string>
#include <vector>

#include "runtime/local/local_model.h"
#include "runtime/local/model_notes.h"
#include "runtime/local/transient_model.h"

namespace vasotone {

class HandOverPolicy {
 public:
  // The decision about the slow step from one start state.
  struct Decision {
    double no_ratio = 0, mean_pressure = 0;  // the start state it is about (N, p_mean, data)
    std::vector<double> data;
    bool judged = false;        // a full-model start: judged once; a transient-model start: after the fixed point
    bool full = false;          // the step runs on the full model
    ChemistryState full_start;  // from this state (the start itself, or the full model's stand-in for it)
    // The transient model's latest step from this start: its query and indicator (what replan judges).
    bool measured = false;
    LocalQuery measured_at;
    double indicator = 0;
  };
  // What the hand-back rule measures on a state of the full model against the table's steady states.
  struct SteadyComparison {
    bool has_field = false;   // the state carries its lambda_a field (one value per mechanics element)
    double departure = 0;     // max-norm departure of that field from the tabulated steady field with its mean
    double ros_mismatch = 0;  // |media-mean ROS - the tabulated steady value at the state's media-mean NO|
    std::vector<double> lambda_a;  // the state's lambda_a field (LocalModel::active_stretch of the full model)
  };

  HandOverPolicy(double tolerance, ModelNotes& notes) : tolerance_(tolerance), notes_(notes) {}

  // The hand-over is on: tolerance < 1, the transient model reports its indicator, and a full model may be used.
  bool enabled(bool has_indicator, bool full_model_allowed) const;
  // The decision for the step from `start` (a fresh one when the start differs from the last one's).
  Decision& decision_for(const ChemistryState& start);
  // Stay or hand back: judges a not yet judged full-model start (d from decision_for(start)) once, from the
  // comparison c and the step dt (s); says "back on the table" once.
  void judge_full_start(Decision& d, const ChemistryState& start, const SteadyComparison& c, double dt);
  // Remembers the indicator of a transient step from d's start at q (the latest one is what switch_in judges).
  void measured(Decision& d, const LocalQuery& q, double indicator) const;
  // Whether d's latest transient step was at q (then d.indicator is its indicator).
  static bool measured_at(const Decision& d, const LocalQuery& q);
  // Switch in: judges a step of `model` whose indicator is `indicator`; true (d.full, said once with
  // model.indicator_text) when it exceeds the tolerance. The caller then sets d.full_start.
  bool switch_in(Decision& d, double indicator, const TransientModel& model);

 private:
  // A state of the full model is settled when its lambda_a field departs from the tabulated steady field with its
  // mean by at most half the tolerance (hysteresis against switching back and forth) and its media-mean ROS
  // is within the same margin of the tabulated steady value at its media-mean NO. Or, since the comparison
  // includes the table's own interpolation error, when the full model's field has stopped moving while within
  // the tolerance: it changed by at most a tenth of the tolerance per minute over the last step (the table's
  // steady states are then what the point checks of `check consistency` verify).
  bool settled(const SteadyComparison& c, double dt);

  double tolerance_;
  ModelNotes& notes_;
  Decision decision_;                     // the latest start's
  std::vector<double> last_full_lambda_;  // lambda_a of the last full-model start judged to stay (settled())
};

}  // namespace vasotone
