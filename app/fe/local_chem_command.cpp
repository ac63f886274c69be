// `vasotone local chem` — NO/ROS reaction-diffusion in the wall and its control of tone
// (offline/commands/local_chem_command.h).
#include "app/commands.h"
#include "offline/commands/local_chem_command.h"

namespace vasotone::cli {

void register_local_chem(CLI::App* local) {
  auto* sub = local->add_subcommand("chem", "NO/ROS reaction-diffusion in the wall and tone (Eq. 22-26), transient or steady");
  auto c = add_command<commands::LocalChemOptions>(sub);
  commands::LocalChemOptions& co = c->options;
  auto* tr = sub->add_option("--tawss-ratio", co.tawss_ratio, "endothelial TAWSS target as a multiple of tau_b (Eq. 24b, 29)");
  auto* nr = sub->add_option("--no-ratio", co.no_ratio, "endothelial NO target C_NO,e / C_NO^b (ROS at basal, Eq. 24a)");
  tr->excludes(nr);
  sub->add_option("--ramp-min", co.ramp_min, "linear ramp from basal to the target, min (default 2, paper Sect. 3.1)");
  sub->add_option("--duration-min", co.duration_min, "end time of the transient, min (default 30)");
  sub->add_flag("--steady", co.steady, "solve the steady state at the target directly");
  sub->add_flag("--allow-long", co.allow_long, "run a transient estimated to take over an hour anyway");
  sub->add_option("--tau-basal-Pa", co.tau_basal.given_Pa,
                  "basal TAWSS tau_b of Eq. 24b, Pa (default: the global model's basal TAWSS; the paper's is 1.74)");
  sub->add_option("--table", co.tau_basal.table,
                  "local-model table of the basal periodic solve that gives tau_b (default: the shipped table)");
  sub->add_option("--mean-pressure-mmHg", co.mean_pressure_mmHg,
                  "cycle-mean lumen pressure of the wall state the diffusion uses (default 94, the paper's basal "
                  "segment mean; MODEL.md §2)");
  sub->add_option("--profile-times-min", co.profile_times_min, "also report the radial profile at these times, min")
      ->delimiter(',');
  sub->add_option("--profile-theta-deg", co.profile_theta_deg, "polar angle of the radial profile line (default 0)");
  sub->add_flag("--element-fields", co.element_fields,
                "JSON: reference mesh, per-element centroids, tissue, lambda_a, NO and ROS ratios (for plots)");
  sub->add_option("--vtu", co.vtu_dir, "write the wall at the mean pressure with C_NO, C_ROS, dNO, dROS, lambda_a (VTU)");
  set_callback(sub, c, commands::run_local_chem, commands::local_chem_json, commands::local_chem_text,
               [](commands::LocalChemOptions& o, const CommonOptions& common) {
                 o.full_factory = full_model_factory();
                 o.note = note_sink(common);
               });
}

}  // namespace vasotone::cli
