#include "offline/commands/tau_basal.h"

#include <cmath>

#include <fmt/format.h>

#include "common/errors.h"
#include "runtime/coupling/scenario_runner.h"

namespace vasotone::commands {

TauBasal tau_basal(const Parameters& p, const TauBasalOptions& t, const LocalModelFactory& full_factory,
                   const LineSink& note) {
  TauBasal r;
  if (!std::isnan(t.given_Pa)) {
    if (!(t.given_Pa > 0) || !std::isfinite(t.given_Pa)) throw InputError("--tau-basal-Pa must be a finite number > 0");
    r.value = t.given_Pa;
    r.source = "--tau-basal-Pa (given)";
    return r;
  }
  // As `run` computes it: the basal equilibrium of the global model, on the table path (the full FE model where
  // the table does not cover the parameters).
  LocalModelOptions lo;
  lo.table_path = t.table;
  lo.fallback = Fallback::Full;
  lo.full_factory = full_factory;
  lo.notify = [&note](const std::string& line) {
    if (note) note(line);
  };
  const BasalTawss b = basal_tawss(p, [&] { return make_table_local_model(p, lo); });
  r.value = b.tau_b;
  r.source = "the global model (basal periodic solve of segment '" + b.segment + "', local model " + b.local_model +
             ")";
  if (note) note(fmt::format("tau_b {:.4f} Pa from {}", r.value, r.source));
  return r;
}

}  // namespace vasotone::commands
