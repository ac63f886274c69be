// The full FE local model for `run --full` and for the table model's fallback. The runtime library never
// links FE code; the executable provides the factory when built with VASOTONE_WITH_FE.
#include "app/commands.h"

#ifdef VASOTONE_WITH_FE
#include "offline/local/full_local_model.h"
#endif

namespace vasotone::cli {

LocalModelFactory full_model_factory() {
#ifdef VASOTONE_WITH_FE
  return [](const Parameters& p) { return offline::make_full_local_model(p); };
#else
  return {};  // no FE code in this executable: --full / a needed fallback say so
#endif
}

}  // namespace vasotone::cli
