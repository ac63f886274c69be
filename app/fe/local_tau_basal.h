#pragma once
// tau_b (Eq. 24b) of `local chem` and `local sweep` (local_command.cpp): by default the global model's basal
// TAWSS, computed as `run` computes it (basal_tawss, runtime/scenario_runner.h: the basal periodic solve with
// the table path's local model, the full FE model where the table does not cover the parameters);
// --tau-basal-Pa T overrides it.
#include <limits>
#include <string>

#include "app/commands.h"

namespace vasotone::cli {

struct TauBasalOptions {
  double given_Pa = std::numeric_limits<double>::quiet_NaN();  // --tau-basal-Pa; NaN: from the global model
  std::string table;                                           // --table; empty: the shipped table
};
struct TauBasal {
  double value = 0;    // Pa
  std::string source;  // where it came from, for the output ("--tau-basal-Pa (given)" or "the global model (...)")
};
// Prints the value and its source as a note (stderr; silent with --json).
TauBasal tau_basal(const CommonOptions& o, const Parameters& p, const TauBasalOptions& t);

}  // namespace vasotone::cli
