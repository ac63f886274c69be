#include "runtime/commands/params_command.h"

namespace vasotone::commands {

ParamsResult run_params(const ParamsOptions& o) {
  ParamsResult r;
  r.markdown = o.markdown;
  if (o.markdown)
    r.markdown_text = parameters_markdown();  // no config is read: the reference of the keys
  else
    r.parameters = parameters_to_json(o.input.load());
  return r;
}

Json params_json(const ParamsResult& r) { return r.parameters; }

std::string params_text(const ParamsResult& r) { return r.parameters.dump(2) + "\n"; }

std::string params_markdown(const ParamsResult& r) { return r.markdown_text; }

}  // namespace vasotone::commands
