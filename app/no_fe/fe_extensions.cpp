// An executable without the FE model (-DVASOTONE_WITH_FE=OFF, e.g. the sanitizer build): no FE commands and no
// FE hooks. `run --full`, a table's fallback and `tables merge` then say that they need the FE model.
#include "app/commands.h"

namespace vasotone::cli {

void add_fe_extensions(FeExtensions& /*x*/) {}

}  // namespace vasotone::cli
