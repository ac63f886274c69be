#pragma once
// tau_b (Eq. 24b) of `local chem` and `local sweep`: by default the global model's basal TAWSS, computed as `run`
// computes it (basal_tawss, runtime/coupling/scenario_runner.h: the basal periodic solve with the table path's local model,
// the full FE model where the table does not cover the parameters); --tau-basal-Pa T overrides it.
#include <limits>
#include <string>

#include "common/parameters.h"
#include "runtime/commands/command_input.h"
#include "runtime/local/local_model.h"

namespace vasotone::commands {

struct TauBasalOptions {
  double given_Pa = std::numeric_limits<double>::quiet_NaN();  // --tau-basal-Pa; NaN: from the global model
  std::string table;                                           // --table; empty: the shipped table
};
struct TauBasal {
  double value = 0;    // Pa
  std::string source;  // where it came from, for the output ("--tau-basal-Pa (given)" or "the global model (...)")
};
// The local model's notes and then "tau_b ... Pa from <source>" go to note (may be empty). InputError for a bad
// --tau-basal-Pa.
TauBasal tau_basal(const Parameters& p, const TauBasalOptions& t, const LocalModelFactory& full_factory,
                   const LineSink& note);

}  // namespace vasotone::commands
