#include "offline/commands/fe_hooks.h"

#include <utility>

#include "offline/commands/tables_build_command.h"
#include "offline/local/full_local_model.h"

namespace vasotone::offline {

LocalModelFactory full_local_model_factory() {
  return [](const Parameters& p) { return make_full_local_model(p); };
}

TableBuilder store_table_builder(commands::LineSink log, std::shared_ptr<Communicator> comm) {
  return [log = std::move(log), comm = std::move(comm)](const std::vector<std::string>& sets, const std::string& grid,
                                                        const std::string& out) {
    commands::TablesBuildOptions b;
    b.input.sets = sets;
    b.grid_file = grid;
    b.out = out;
    b.log = log;
    b.comm = comm;
    commands::run_tables_build(b);
    commands::TablesTrainOptions t;
    t.input.sets = sets;
    t.grid_file = grid;
    t.table = out;
    t.log = log;
    if (!comm || comm->rank() == 0) commands::run_tables_train(t);
    if (comm) comm->barrier();  // the trained table is in place before any rank looks for it
  };
}

void distribute_run(commands::RunOptions& o, commands::LineSink log) {
  if (!launched_by_mpi()) return;
  const std::shared_ptr<Communicator> comm = world_communicator();  // MPI lives while o.build_table does
  o.rank = comm->rank();
  o.ranks = comm->size();
  o.build_table = store_table_builder(std::move(log), comm);
}

}  // namespace vasotone::offline
