// `vasotone network FILE.json`: a network in svZeroDSolver's JSON format (runtime/commands/network_command.h).
#include "runtime/commands/network_command.h"
#include "app/commands.h"

namespace vasotone::cli {

void register_network(CLI::App& app) {
  auto* sub = app.add_subcommand("network", "run a network file in svZeroDSolver's JSON format (docs/network.md)");
  auto c = add_command<commands::NetworkOptions>(sub);
  commands::NetworkOptions& no = c->options;
  sub->add_option("file", no.file,
                  "the network (svZeroDSolver JSON: simulation_parameters, vessels, junctions, "
                  "boundary_conditions)")
      ->required();
  sub->add_option("--csv", no.csv,
                  "write the results in the peer's layout (vessel- or variable-based, as the file "
                  "asks)");
  sub->add_flag("--periodic", no.periodic,
                "converge the periodic state and output its last beat instead of the "
                "file's cycles");
  sub->add_flag("--allow-long", no.allow_long, "run a file estimated at over an hour or 4 GiB anyway");
  sub->add_option("--periodic-tolerance", no.periodic_tolerance,
                  "--periodic: end the beats when the beat-start change max|dy|/(1+|y|) is below it (default 1e-6)")
      ->check(in_range(1e-15, 1.0));
  add_choice_option<network::Method>(
      sub, "--method", no.method,
      "the unsteady run's integrator: radau-iia (the default; order 5, steps at the inputs' sample "
      "times) or generalized-alpha (the peer's scheme at the file's step)");
  set_callback(sub, c, commands::run_network, commands::network_json, commands::network_text,
               [](commands::NetworkOptions& o, const CommonOptions& common) {
                 o.json_results = common.json;
                 o.note = note_sink(common);
               });
}

}  // namespace vasotone::cli
