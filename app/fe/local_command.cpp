// `vasotone local ...` — the offline local model. Each sub-subcommand lives in its own file; the library side is
// offline/commands/.
#include "app/commands.h"

namespace vasotone::cli {
void register_local_sweep(CLI::App* local);  // local_sweep_command.cpp
void register_local_chem(CLI::App* local);   // local_chem_command.cpp

void register_local(CLI::App& app) {
  auto* local = app.add_subcommand("local", "offline local model: FE cross-section mechanics and chemistry");
  local->require_subcommand(1);
  register_local_sweep(local);
  register_local_chem(local);
}

}  // namespace vasotone::cli
