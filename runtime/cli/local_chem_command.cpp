// `vasotone local chem` — NO/ROS reaction-diffusion in the wall and tone (issue 4).
#include "runtime/cli/commands.h"
namespace vasotone::cli {
void register_local_chem(CLI::App* local) {
  local->add_subcommand("chem", "NO/ROS chemistry of the wall (not yet implemented)");
}
}  // namespace vasotone::cli
