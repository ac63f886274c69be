#pragma once
// `vasotone params [--json] [--markdown]`: the effective, fully resolved parameter set (app/params_command.cpp).
#include <string>

#include "common/json.h"
#include "runtime/commands/command_input.h"

namespace vasotone::commands {

struct ParamsOptions {
  ConfigInput input;
  bool markdown = false;  // the key reference with defaults (docs/parameters.md) instead of the values
};

struct ParamsResult {
  bool markdown = false;
  std::string markdown_text;  // with markdown
  Json parameters;            // otherwise: parameters_to_json of the loaded set
};

ParamsResult run_params(const ParamsOptions& o);
Json params_json(const ParamsResult& r);
std::string params_text(const ParamsResult& r);      // the JSON, indented (the parameters are the answer)
std::string params_markdown(const ParamsResult& r);  // docs/parameters.md

}  // namespace vasotone::commands
