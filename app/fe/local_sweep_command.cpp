// `vasotone local sweep` — pressure sweep of the FE cross-section and its Eq. 27 fit
// (offline/commands/local_sweep_command.h).
#include "app/commands.h"
#include "offline/commands/local_sweep_command.h"

namespace vasotone::cli {

void register_local_sweep(CLI::App* local) {
  auto* sub = local->add_subcommand("sweep", "pressure sweep of the FE cross-section and its Eq. 27 fit");
  auto c = add_command<commands::LocalSweepOptions>(sub);
  commands::LocalSweepOptions& so = c->options;
  auto* la_opt = sub->add_option(
      "--lambda-a", so.lambda_a,
      "uniform SMC active stretch in the healthy media, lambda_s from Eq. 26 (default: tone.lambda_basal)");
  sub->add_option("--vtu", so.vtu_dir, "write the deformed mesh at every sweep pressure to DIR (VTU + sweep.pvd)");
  // Chemistry-determined lambda_a (issue 4).
  auto* tr = sub->add_option("--tawss-ratio", so.tawss_ratio,
                             "lambda_a field from the steady chemistry at endothelial TAWSS R tau_b (Eq. 22-26)");
  auto* nr = sub->add_option("--no-ratio", so.no_ratio,
                             "lambda_a field from the steady chemistry at endothelial NO ratio N (ROS at basal)");
  tr->excludes(nr);
  tr->excludes(la_opt);
  nr->excludes(la_opt);
  sub->add_option("--tau-basal-Pa", so.tau_basal.given_Pa,
                  "tau_b of Eq. 24b for --tawss-ratio, Pa (default: the global model's basal TAWSS; the paper's is 1.74)");
  sub->add_option("--table", so.tau_basal.table,
                  "local-model table of the basal periodic solve that gives tau_b (default: the shipped table)");
  sub->add_option("--mean-pressure-mmHg", so.mean_pressure_mmHg,
                  "cycle-mean pressure of the wall state the chemistry diffuses in (default 94, the paper's basal mean)");
  set_callback(sub, c, commands::run_local_sweep, commands::local_sweep_json, commands::local_sweep_text,
               [](commands::LocalSweepOptions& o, const CommonOptions& common) {
                 o.full_factory = full_model_factory();
                 o.note = note_sink(common);
               });
}

}  // namespace vasotone::cli
