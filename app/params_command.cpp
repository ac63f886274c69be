// `vasotone params [--json] [--markdown]`: the effective, fully resolved parameter set
// (runtime/commands/params_command.h).
#include <iostream>

#include "app/commands.h"
#include "runtime/commands/params_command.h"

namespace vasotone::cli {

void register_params(CLI::App& app) {
  auto* sub = app.add_subcommand("params", "print the effective parameters (config units) and derived values");
  static CommonOptions o;
  static commands::ParamsOptions po;
  add_common_options(sub, o);
  sub->add_flag("--markdown", po.markdown, "print docs/parameters.md (the key reference with defaults)");
  sub->callback([] {
    po.input = {o.config, o.sets};
    const commands::ParamsResult r = commands::run_params(po);
    if (r.markdown)
      std::cout << commands::params_markdown(r);
    else
      emit(o, commands::params_json(r), commands::params_text(r));
  });
}

}  // namespace vasotone::cli
