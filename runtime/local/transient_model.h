#pragma once
// The transient part of the composed local model (runtime/local/composite_local_model.h): a cheap model of how the
// local wall moves between the tabulated steady states within a slow step (the NO/ROS field and the tone after a
// change of the endothelial NO level, paper Sect. 3.1, 3.3). Today the table's lag model
// (runtime/local/lag_transient_model.h); a reduced-order model can take its place behind this interface.
//
// Its state is a vector of doubles that the composed model carries in ChemistryState::data (told from the full
// model's states by its size or tag: owns()). Every
// step can report an a-posteriori indicator: how far the step leaves what this model carries faithfully (the lag
// model: the departure of its reconstructed lambda_a field from the tabulated steady field with its mean; a
// reduced model: its distance from the training envelope, +inf outside it). The HandOverPolicy
// (runtime/local/hand_over_policy.h) compares it with coupling.table_transient_tolerance and hands the step to the full
// FE model when it exceeds the tolerance. Table variants are the indices of TableInterpolator::variant().
#include <string>
#include <vector>

#include "runtime/local/local_model.h"

namespace vasotone {

struct TransientStep {
  LocalResponse response;      // at the end of the step (source Table)
  std::vector<double> state;   // this model's state at the end of the step (ChemistryState::data)
  double indicator = 0;        // only when asked for (0 otherwise): in the units of coupling.table_transient_tolerance
  bool outside_envelope = false;  // always reported: the state left what the model was trained on (reduced model)
};

class TransientModel {
 public:
  virtual ~TransientModel() = default;
  // Empty when this model carries the transients of variant v; otherwise why not (one line, for the note that
  // sends them to the full model).
  virtual std::string coverage_gap(int v) const = 0;
  // Whether steps of variant v can report the indicator (without it the hand-over to the full model is off).
  virtual bool has_indicator(int v) const = 0;
  // Whether s is a state of this model (else it is mapped onto one with state_for()).
  virtual bool owns(const ChemistryState& s) const = 0;
  // The state at rest in the tabulated steady state at q (N = q.no_ratio, at q.mean_pressure).
  virtual std::vector<double> rest_state(int v, const LocalQuery& q) const = 0;
  // A state of this model standing for a state of another model (the full model's), for a step at q.
  virtual std::vector<double> state_for(const ChemistryState& other, int v, const LocalQuery& q) const = 0;
  // N of the tabulated steady state that stands for s (a state this model made), the full model's start when a
  // step is handed over; s.no_ratio when there is none (v < 0: no usable table variant).
  virtual double steady_no_ratio(const ChemistryState& s, int v) const = 0;
  // The step over dt > 0 from `state`, the endothelial N ramping linearly from n_start to q.no_ratio (as
  // LocalModel::advance); the indicator is computed only if with_indicator.
  virtual TransientStep advance(const std::vector<double>& state, double n_start, int v, const LocalQuery& q,
                                double dt, bool with_indicator) const = 0;
  // What an indicator value means, for the hand-over note ("the transient lambda_a field departs 0.012 from ...").
  virtual std::string indicator_text(double indicator) const = 0;
  // Empty when this model carries the moving tone of variant v (a regulated wall) as faithfully as the table's
  // steady states; otherwise what it approximates (one line, for the note the composed model says once).
  virtual std::string approximation(int v) const {
    (void)v;
    return {};
  }
  // Whether steps of variant v read the table's element lambda_a fields (TableSteadyModel::load_fields): the
  // composed model reads them (about a third of a table path run's start-up) only for the variants that do.
  virtual bool uses_lambda_fields(int v) const {
    (void)v;
    return true;
  }
};

}  // namespace vasotone
