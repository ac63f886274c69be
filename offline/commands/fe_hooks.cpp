#include "offline/commands/fe_hooks.h"

#include "offline/commands/tables_build_command.h"
#include "offline/local/full_local_model.h"

namespace vasotone::offline {

LocalModelFactory full_local_model_factory() {
  return [](const Parameters& p) { return make_full_local_model(p); };
}

TableBuilder store_table_builder(commands::LineSink log) {
  return [log](const std::vector<std::string>& sets, const std::string& grid, const std::string& out) {
    commands::TablesBuildOptions b;
    b.input.sets = sets;
    b.grid_file = grid;
    b.out = out;
    b.log = log;
    commands::run_tables_build(b);
    commands::TablesTrainOptions t;
    t.input.sets = sets;
    t.grid_file = grid;
    t.table = out;
    t.log = log;
    commands::run_tables_train(t);
  };
}

}  // namespace vasotone::offline
