// `vasotone run SCENARIO.toml [--full] [--table FILE | --tables DIR [--build-tables [--build-grid GRID]]] [--fallback
// full|error] [--out DIR] [--json]` (with --build-tables also under mpirun -np N): a paper study on the slow time scale (issue 6), on the tables (fast) or the full FE model
// (runtime/commands/run_command.h).
#include <iostream>

#include "app/commands.h"
#include "common/input_file.h"
#include "runtime/commands/run_command.h"

namespace vasotone::cli {

void register_run(CLI::App& app) {
  auto* sub = app.add_subcommand("run", "run a study (scenario TOML) on the slow time scale, tables or full FE");
  auto c = add_command<commands::RunOptions>(sub);
  commands::RunOptions& ro = c->options;
  sub->add_option("scenario", ro.scenario, "scenario file (a config file with a [scenario] section)")->required();
  sub->add_flag("--full", ro.full, "use the full FE local model at every evaluation (no tables)");
  sub->add_flag("--allow-long", ro.allow_long, "run a study estimated at over an hour or 4 GiB anyway");
  sub->add_option("--table", ro.table,
                  "one local-model table for every active segment (default: each segment's "
                  "table from the table store, found by its parameter hash)");
  sub->add_option("--tables", ro.tables, "the table store folder (default: $VASOTONE_TABLES, else tables/)")
      ->check([](const std::string& v) { return v.empty() ? std::string("an empty folder name") : std::string(); });
  sub->add_flag("--build-tables", ro.build_tables,
                "build the missing tables of the active segments into the store first (minutes each)");
  sub->add_option("--build-grid", ro.build_grid,
                  "the grid file of --build-tables' builds (default: the store's, pipelines/grids/fast.toml)");
  add_choice_option<Fallback>(sub, "--fallback", ro.fallback,
                              "when the table does not cover a query: full (solve it) or error");
  sub->add_option("--out", ro.out_dir, "output directory (default: out/<scenario name>)");
  sub->callback([c] {
    // --config is a preset applied before the scenario file (e.g. pipelines/presets/literal.toml).
    commands::RunOptions& o = c->options;
    o.input = c->common.input;
    o.full_factory = full_model_factory();
    o.build_table = fe_extensions().build_table;
    o.note = note_sink(c->common);
    o.notify = [](const std::string& line) { std::cerr << "vasotone: " << printable_message(line) << "\n"; };
    o.progress = stderr_line;
    if (fe_extensions().distribute_run) fe_extensions().distribute_run(o);  // ranks under mpirun
    const commands::RunResult r = commands::run_study(o);
    if (r.helper_rank) return;  // rank > 0 under mpirun: rank 0 reports
    emit(c->common, commands::run_json(r), commands::run_text(r));
    if (!r.scenario.complete) {
      std::cerr << "vasotone: run incomplete: " << printable_message(r.scenario.failure) << "\n";
      set_exit_code(r.exit_code());
    }
  });
}

}  // namespace vasotone::cli
