// `vasotone local sweep` — pressure sweep of the FE cross-section and its Eq. 27 fit (issue 3).
#include "runtime/cli/commands.h"
namespace vasotone::cli {
void register_local_sweep(CLI::App* local) {
  local->add_subcommand("sweep", "pressure sweep of the FE cross-section, Eq. 27 fit (not yet implemented)");
}
}  // namespace vasotone::cli
