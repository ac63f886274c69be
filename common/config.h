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

// The parameters of active segment `segment`'s own local model: p with the segment's artery file (local-model
// sections only, local_model_sections()) and then its inline overrides applied, validated; p itself when the
// segment names neither. InputError naming the segment's key.
Parameters segment_parameters(const Parameters& p, const std::string& segment);
// segment_parameters of every segment that names an artery (and refuses one on a passive segment): what
// load_parameters checks after validate().
void check_segment_arteries(const Parameters& p);
// The commands of one wall (tables build / train / query / info, local, calibrate): InputError when a segment names
// its own artery (network.segments.NAME.local or .SECTION.key), which only a study (`run`) uses; they were ignored
// there (probe 2026-12-25, D5). `command` names the command in the message.
void refuse_segment_arteries(const Parameters& p, const std::string& command);
// A study's local models calcify by segment: InputError when a segment's own parameters (segment_parameters) set
// calcification.enabled = true on a segment whose pathology is healthy (probe 2026-12-25, D3: it was ignored).
void check_segment_pathologies(const Parameters& p);
// The artery of a segment for reports: its file's stem ("common-carotid"), or "default" (the run's parameters),
// with "+ N override(s)" when it has inline overrides.
std::string segment_artery(const SegmentParams& s);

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
