#pragma once
// The local-model hooks of the Python module: the FE model's (python/fe/model_hooks.cpp, from
// offline/commands/fe_hooks.h) in a build with the FE target, none without (python/no_fe/model_hooks.cpp);
// python/CMakeLists.txt compiles one of the two, as app/ does with app/fe/ and app/no_fe/.
#include "runtime/local/local_model.h"
#include "runtime/local/table_store.h"

namespace vasotone::python {

struct ModelHooks {
  LocalModelFactory full_factory;  // empty without the FE model
  TableBuilder build_table;        // empty without the FE model
};
ModelHooks model_hooks();

}  // namespace vasotone::python
