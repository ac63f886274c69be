// `vasotone local ...` — the offline local model. Each sub-subcommand lives in its own file.
#include <cmath>
#include <cstdio>

#include "common/errors.h"
#include "app/commands.h"
#include "app/fe/local_tau_basal.h"
#include "runtime/scenario_runner.h"

namespace vasotone::cli {
void register_local_sweep(CLI::App* local);  // local_sweep_command.cpp
void register_local_chem(CLI::App* local);   // local_chem_command.cpp

void register_local(CLI::App& app) {
  auto* local = app.add_subcommand("local", "offline local model: FE cross-section mechanics and chemistry");
  local->require_subcommand(1);
  register_local_sweep(local);
  register_local_chem(local);
}

TauBasal tau_basal(const CommonOptions& o, const Parameters& p, const TauBasalOptions& t) {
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
  lo.full_factory = full_model_factory();
  lo.notify = [&o](const std::string& line) { note(o, line); };
  const BasalTawss b = basal_tawss(p, [&] { return make_table_local_model(p, lo); });
  r.value = b.tau_b;
  r.source = "the global model (basal periodic solve of segment '" + b.segment + "', local model " + b.local_model +
             ")";
  char buf[96];
  std::snprintf(buf, sizeof buf, "tau_b %.4f Pa from ", r.value);
  note(o, buf + r.source);
  return r;
}

}  // namespace vasotone::cli
