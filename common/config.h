#pragma once
// Loading the effective parameter set: built-in defaults, then a TOML config file, then repeated
// `--set section.key=value` overrides. Every value is checked (known key, type, finite, range) and
// converted to SI once, here. Any mistake throws InputError with a message naming the key.
#include <string>
#include <vector>

#include "common/json.h"
#include "common/parameters.h"

namespace vasotone {

Parameters load_parameters(const std::string& config_path, const std::vector<std::string>& overrides);
// Several config files applied in order (a preset, then a scenario), then the overrides.
Parameters load_parameters(const std::vector<std::string>& config_paths, const std::vector<std::string>& overrides);

// Apply one TOML document's text (used for files and tests); `origin` names it in messages.
void apply_toml_text(Parameters& p, const std::string& text, const std::string& origin);
// Apply one "section.key=value" override.
void apply_override(Parameters& p, const std::string& assignment);

// The effective parameters in config units (key names carry units), plus derived values.
Json parameters_to_json(const Parameters& p);
// docs/parameters.md, generated from the key descriptions.
std::string parameters_markdown();
// Canonical text of all parameters (config units, full precision): what a hash is taken of.
std::string parameters_canonical(const Parameters& p, const std::vector<std::string>& sections);

}  // namespace vasotone
