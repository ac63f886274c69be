#pragma once
// The FE model's hooks for the FE-free commands (runtime/commands/), made in one place (issue 28 item 4): the full
// FE local model (`run --full`, a table's fallback) and the table builder of `run --build-tables` (steady grid
// with tables build, then tables train, into the store). The executable's FE part (app/fe/fe_extensions.cpp) and
// the Python module's (python/fe/model_hooks.cpp) take them from here.
#include <memory>

#include "offline/tables/parallel.h"
#include "runtime/commands/command_input.h"
#include "runtime/commands/run_command.h"
#include "runtime/local/local_model.h"
#include "runtime/local/table_store.h"

namespace vasotone::offline {

// make_full_local_model (offline/local/full_local_model.h) for every segment's parameters.
LocalModelFactory full_local_model_factory();
// Builds a table of the given --set lines on `grid` into `out`: run_tables_build, then run_tables_train, with
// their progress lines to `log`. With `comm` (the ranks of `mpirun vasotone run --build-tables`): collective, the
// points shared by the ranks, the training on rank 0 while the others wait; without: world_communicator().
TableBuilder store_table_builder(commands::LineSink log, std::shared_ptr<Communicator> comm = nullptr);
// `run` under an MPI launcher (mpirun -np N vasotone run --build-tables ...): the ranks of MPI_COMM_WORLD in
// o.rank / o.ranks and o.build_table collective over them (runtime/commands/run_command.h). Serial: unchanged.
void distribute_run(commands::RunOptions& o, commands::LineSink log);

}  // namespace vasotone::offline
