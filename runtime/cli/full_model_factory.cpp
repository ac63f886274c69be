// The full FE local model for `run --full` and for the table model's fallback. The runtime library never
// links FE code; the executable provides the factory when built with VASOTONE_WITH_FE.
#include "runtime/cli/commands.h"

namespace vasotone::cli {

LocalModelFactory full_model_factory() {
  // Wired to the offline full local model once it exists (issue 5): until then the executable has none,
  // and --full / a needed fallback say so.
  return {};
}

}  // namespace vasotone::cli
