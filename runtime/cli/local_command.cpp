// `vasotone local ...` — the offline local model (filled in by the mechanics and chemistry work).
#include "runtime/cli/commands.h"
namespace vasotone::cli {
void register_local(CLI::App& app) {
  auto* local = app.add_subcommand("local", "offline local model: FE cross-section mechanics and chemistry");
  local->require_subcommand(1);
}
}  // namespace vasotone::cli
