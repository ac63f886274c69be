// `vasotone check consistency [--table FILE] [--scenario FILE ...] [--points K] [--seed S] [--json|--markdown]`
// (issue 7; offline/commands/check_command.h): exit 0 when every comparison passes, 1 otherwise, 2 when it refuses.
// FE builds only, like the local commands.
#include <cstdlib>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "offline/commands/check_command.h"

namespace vasotone::cli {

namespace {

void register_consistency(CLI::App* check) {
  auto* sub = check->add_subcommand(
      "consistency", "run scenarios on the table and on the full FE model and compare (docs/consistency.md)");
  auto c = add_command<commands::ConsistencyOptions>(sub);
  auto markdown = std::make_shared<bool>(false);
  commands::ConsistencyOptions& co = c->options;
  sub->add_option("--table", co.table_file, "local-model table (default: the shipped tables/default.h5)");
  sub->add_option("--scenario", co.scenarios, "scenario file (repeatable; default: every pipelines/scenarios/*.toml)")
      ->take_all();
  sub->add_option("--points", co.points, "random off-grid point checks of the table against full FE solves (default 0)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--seed", co.seed, "seed of the point checks (default 1)");
  sub->add_flag("--points-only", co.points_only, "run the point checks only (no scenarios)");
  sub->add_flag("--allow-long", co.allow_long, "run more than 2000 point checks (over an hour) anyway");
  add_choice_option<Fallback>(sub, "--fallback", co.fallback,
                              "table path: full (solve uncovered queries with the FE model, noted) or error");
  sub->add_flag("--markdown", *markdown, "print the report as Markdown tables (docs/consistency.md)");
  sub->callback([c, markdown] {
    commands::ConsistencyOptions& o = c->options;
    o.input = c->common.input;
    o.full_factory = full_model_factory();
    o.log = stderr_line;
    if (std::getenv("VASOTONE_VERBOSE")) o.progress = o.log;
    const commands::ConsistencyResult r = commands::run_consistency(o);
    emit(c->common, commands::consistency_json(r),
         *markdown ? commands::consistency_markdown(r) : commands::consistency_text(r));
    std::cerr << "check consistency: " << (r.all_pass ? "PASS" : "FAIL") << std::endl;
    set_exit_code(r.exit_code());
  });
}

}  // namespace

void register_check(CLI::App& app) {
  auto* check = app.add_subcommand("check", "checks of the tables against the full model: consistency");
  check->require_subcommand(1);
  register_consistency(check);
}

}  // namespace vasotone::cli
