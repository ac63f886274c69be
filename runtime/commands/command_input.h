#pragma once
// The library side of the `vasotone` commands (issue 16, "a thin CLI"): each command has an options struct, a
// run_* function returning a result value and formatters (JSON, text) in runtime/commands/; the CLI callbacks in
// app/ only bind options, call run_* and print. ConfigInput is what every command reads its parameters from.
#include <functional>
#include <string>
#include <vector>

#include "common/config.h"
#include "common/parameters.h"

namespace vasotone::commands {

// --config FILE and repeated --set section.key=value (defaults built in).
struct ConfigInput {
  std::string config;
  std::vector<std::string> sets;
  Parameters load() const { return load_parameters(config, sets); }  // defaults + config + --set, validated
  // load() for a command of one wall: a segment's own artery refused (refuse_segment_arteries).
  Parameters load_wall(const std::string& command) const {
    Parameters p = load();
    refuse_segment_arteries(p, command);
    return p;
  }
};

// A line for the user (stderr in the CLI); may be empty.
using LineSink = std::function<void(const std::string&)>;

}  // namespace vasotone::commands
