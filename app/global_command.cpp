// `vasotone global`: one periodic solve of the network with an Eq. 27 surrogate for the active segments
// (runtime/commands/global_command.h).
#include "app/commands.h"
#include "runtime/commands/global_command.h"

namespace vasotone::cli {

void register_global(CLI::App& app) {
  auto* sub = app.add_subcommand("global", "one periodic solve of the 0D network (active segments from Eq. 27)");
  auto c = add_command<commands::GlobalOptions>(sub);
  commands::GlobalOptions& go = c->options;
  sub->add_option("--surrogate", go.surrogate,
                  "Eq. 27 coefficients a,b,c,d (cm^2, -, mmHg, cm^2) for every active segment; default: Table 4 at "
                  "lambda_a = 0.75 (1.749,1.669,73.509,0.273)");
  sub->add_option("--segment", go.segment, "active segment reported at the top level (default: the first active one)");
  sub->add_option("--waveform", go.waveform, "write t, P±, Q±, p_s, q_s, r_s, tau_s of every segment over the physical beats (CSV)");
  sub->add_flag("--allow-long", go.allow_long,
                "run over 10^5 fixed steps or output samples a beat (integration.*_per_beat) anyway");
  set_callback(sub, c, commands::run_global, commands::global_json, commands::global_text);
}

}  // namespace vasotone::cli
