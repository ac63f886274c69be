// placeholder, replaced below
#include "runtime/cli/commands.h"
namespace vasotone::cli {
void register_global(CLI::App&) {}
}
