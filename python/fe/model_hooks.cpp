// The Python module's local-model hooks with the FE model (python/model_hooks.h).
#include <iostream>

#include "offline/commands/fe_hooks.h"
#include "python/model_hooks.h"

namespace vasotone::python {

ModelHooks model_hooks() {
  return {offline::full_local_model_factory(),
          offline::store_table_builder([](const std::string& line) { std::cerr << line << "\n"; })};
}

}  // namespace vasotone::python
