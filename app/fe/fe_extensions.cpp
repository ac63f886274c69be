// The FE model's part of the executable: compiled only with the FE target (VASOTONE_WITH_FE, app/CMakeLists.txt).
// It registers the commands that need offline/ (local, calibrate, check, tables build / train) and the hooks the
// other commands use: the full FE local model (`run --full`, the table model's fallback), the surrogate lines of
// a merged table, MPI ranks for `sensitivity` and the table builds of `run --build-tables`.
#include <memory>

#include "app/commands.h"
#include "common/table/table_io.h"
#include "offline/commands/fe_hooks.h"
#include "offline/tables/parallel.h"
#include "offline/tables/surrogate_grid.h"
#include "runtime/analysis/sensitivity_analysis.h"

namespace vasotone::cli {

void register_local(CLI::App& app);      // local_command.cpp
void register_calibrate(CLI::App& app);  // calibrate_command.cpp
void register_check(CLI::App& app);      // check_command.cpp
void register_tables_build(CLI::App* tables);  // tables_build_command.cpp
void register_tables_train(CLI::App* tables);  // tables_build_command.cpp

void add_fe_extensions(FeExtensions& x) {
  x.commands = {register_local, register_calibrate, register_check};  // the --help order
  x.tables_commands = {register_tables_build, register_tables_train};
  x.full_factory = offline::full_local_model_factory();
  x.finish_merged_table = [](table::TableData& t) { offline::refine_surrogate_lines(t); };
  x.build_table = offline::store_table_builder(stderr_line);
  x.distribute_run = [](commands::RunOptions& o) { offline::distribute_run(o, stderr_line); };
  x.distribute = [](sensitivity::AnalysisOptions& ao) {
    std::shared_ptr<offline::Communicator> comm = offline::world_communicator();  // serial unless under mpirun
    ao.rank = comm->rank();
    ao.ranks = comm->size();
    ao.barrier = [comm] { comm->barrier(); };
  };
}

}  // namespace vasotone::cli
