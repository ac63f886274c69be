// `vasotone params [--json] [--markdown]`: the effective, fully resolved parameter set.
#include <iostream>

#include "common/config.h"
#include "app/commands.h"

namespace vasotone::cli {

void register_params(CLI::App& app) {
  auto* sub = app.add_subcommand("params", "print the effective parameters (config units) and derived values");
  static CommonOptions o;
  static bool markdown = false;
  add_common_options(sub, o);
  sub->add_flag("--markdown", markdown, "print docs/parameters.md (the key reference with defaults)");
  sub->callback([] {
    if (markdown) {
      std::cout << parameters_markdown();
      return;
    }
    const Parameters p = o.load();
    const Json j = parameters_to_json(p);
    emit(o, j, j.dump(2) + "\n");
  });
}

}  // namespace vasotone::cli
