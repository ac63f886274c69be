#pragma once
// Scalar outputs of a scenario run for the sensitivity analysis (docs/sensitivity.md, "Outputs"): a small
// expression language over the slow-time series that `vasotone run` writes (slow.csv / --json steps):
//
//   expr     := term { ('+' | '-') term }
//   term     := unary { ('*' | '/') unary }
//   unary    := '-' unary | primary
//   primary  := NUMBER | 'tau_b_Pa' ['.' SEGMENT] | '(' expr ')' | call
//   call     := 'at' '(' series ',' NUMBER ('min' | 's') ')'      value at that slow time (linear between steps)
//             | ('initial' | 'final' | 'min' | 'max' | 'mean') '(' series ')'
//   series   := COLUMN ['.' SEGMENT]        SEGMENT: an active segment's name (default: the first active one)
//   COLUMN   := p_mean_mmHg | pulse_pressure_mmHg | tawss_Pa | r_mean_mm | r_unloaded_mm | no_endothelial_ratio
//             | no_media_mean_ratio | ros_media_mean_ratio | lambda_a_media_mean | R_mmHg_s_per_mL
//             | C_mL_per_mmHg | heart_rate_bpm
// The columns are those of slow.csv, in the units their names carry; `mean` is the time average over the
// slow steps (trapezoidal; the value itself for a single step). Example: "at(tawss_Pa, 60 min) / tau_b_Pa".
#include <memory>
#include <string>
#include <vector>

#include "runtime/coupling/scenario_result.h"

namespace vasotone {

class OutputExpression {
 public:
  // Parses `text`; InputError naming `where` and the position on a syntax error or an unknown name. An
  // at() time after duration_s (the scenario's duration) is refused here too.
  OutputExpression(const std::string& text, const std::string& where, double duration_s);
  ~OutputExpression();
  OutputExpression(OutputExpression&&) noexcept;
  OutputExpression& operator=(OutputExpression&&) noexcept;
  // The value on a complete run; SolverError if the run has no steps or a segment named is not active.
  double evaluate(const ScenarioResult& r) const;
  // The unit when the expression is a single series or tau_b (e.g. "Pa"), "" otherwise.
  const std::string& units() const { return units_; }
  const std::string& text() const { return text_; }
  struct Node;

 private:
  std::string text_, units_;
  std::unique_ptr<Node> root_;
};

// The column names of the grammar, in slow.csv order.
const std::vector<std::string>& output_columns();

}  // namespace vasotone
