// `vasotone params [--json] [--markdown]`: the effective, fully resolved parameter set
// (runtime/commands/params_command.h).
#include <iostream>

#include "app/commands.h"
#include "runtime/commands/params_command.h"

namespace vasotone::cli {

void register_params(CLI::App& app) {
  auto* sub = app.add_subcommand("params", "print the effective parameters (config units) and derived values");
  auto c = add_command<commands::ParamsOptions>(sub);
  sub->add_flag("--markdown", c->options.markdown, "print docs/parameters.md (the key reference with defaults)");
  sub->callback([c] {
    c->options.input = c->common.input;
    const commands::ParamsResult r = commands::run_params(c->options);
    if (r.markdown)
      std::cout << commands::params_markdown(r);
    else
      emit(c->common, commands::params_json(r), commands::params_text(r));
  });
}

}  // namespace vasotone::cli
