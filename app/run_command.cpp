// `vasotone run SCENARIO.toml [--full] [--table FILE] [--fallback full|error] [--out DIR] [--json]`:
// a paper study on the slow time scale (issue 6), on the tables (fast) or the full FE model
// (runtime/commands/run_command.h).
#include <iostream>

#include "app/commands.h"
#include "runtime/commands/run_command.h"

namespace vasotone::cli {

void register_run(CLI::App& app) {
  auto* sub = app.add_subcommand("run", "run a study (scenario TOML) on the slow time scale, tables or full FE");
  static CommonOptions o;
  static commands::RunOptions ro;
  add_common_options(sub, o);
  sub->add_option("scenario", ro.scenario, "scenario file (a config file with a [scenario] section)")->required();
  sub->add_flag("--full", ro.full, "use the full FE local model at every evaluation (no tables)");
  sub->add_option("--table", ro.table, "local-model table (default: the shipped tables/default.h5)");
  sub->add_option("--fallback", ro.fallback, "when the table does not cover a query: full (solve it) or error")
      ->check(CLI::IsMember({"full", "error"}));
  sub->add_option("--out", ro.out_dir, "output directory (default: out/<scenario name>)");
  sub->callback([] {
    // --config is a preset applied before the scenario file (e.g. pipelines/presets/literal.toml).
    ro.input = {o.config, o.sets};
    ro.full_factory = full_model_factory();
    ro.note = [](const std::string& line) { note(o, line); };
    ro.notify = [](const std::string& line) { std::cerr << "vasotone: " << line << "\n"; };
    ro.progress = [](const std::string& line) { std::cerr << line << "\n"; };
    const commands::RunResult r = commands::run_study(ro);
    emit(o, commands::run_json(r), commands::run_text(r));
    if (!r.scenario.complete) {
      std::cerr << "vasotone: run incomplete: " << r.scenario.failure << "\n";
      set_exit_code(r.exit_code());
    }
  });
}

}  // namespace vasotone::cli
