// The Python module's local-model hooks without the FE model (python/model_hooks.h): none.
#include "python/model_hooks.h"

namespace vasotone::python {

ModelHooks model_hooks() { return {}; }

}  // namespace vasotone::python
