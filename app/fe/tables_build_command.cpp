// `vasotone tables build GRID.toml --out FILE.h5 [--shard K/N] [--fresh]` (also under mpirun -np N) and
// `vasotone tables train GRID --table FILE`: the table commands that run the full FE model (FE builds only,
// registered by fe_extensions.cpp; offline/commands/tables_build_command.h; the others are in app/tables_command.cpp).
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "offline/commands/tables_build_command.h"

namespace vasotone::cli {

namespace {
void log_line(const std::string& s) { std::cerr << s << std::endl; }
}  // namespace

void register_tables_build(CLI::App* tables) {
  auto* sub = tables->add_subcommand(
      "build", "run the full local model over a grid (TOML) and write the HDF5 table; resumes from checkpoints");
  struct Cli {
    CommonOptions common;
    commands::TablesBuildOptions options;
  };
  auto c = std::make_shared<Cli>();
  commands::TablesBuildOptions& bo = c->options;
  add_common_options(sub, c->common);
  sub->add_option("GRID", bo.grid_file, "grid file (TOML: no_ratio, mean_pressure_mmHg, pathology, regulation, set)")
      ->required();
  sub->add_option("--out", bo.out, "table to write (FILE.h5)")->required();
  sub->add_option("--shard", bo.shard, "K/N: build only the points with index % N == K (merge the shards afterwards)");
  sub->add_flag("--fresh", bo.fresh, "discard checkpoints of an earlier run of this build instead of resuming");
  sub->callback([c] {
    c->options.input = {c->common.config, c->common.sets};
    c->options.log = log_line;
    const commands::TablesBuildResult r = commands::run_tables_build(c->options);
    if (r.rank == 0) emit(c->common, commands::tables_build_json(r), commands::tables_build_text(r));
  });
}

// `tables train GRID --table FILE`: the reduced transient model of a complete table (docs/tables.md section 7.1).
void register_tables_train(CLI::App* tables) {
  auto* sub = tables->add_subcommand(
      "train", "train the reduced transient model of a complete table on full-model transients and add it (/reduced)");
  struct Cli {
    CommonOptions common;
    commands::TablesTrainOptions options;
  };
  auto c = std::make_shared<Cli>();
  commands::TablesTrainOptions& to = c->options;
  add_common_options(sub, c->common);
  sub->add_option("GRID", to.grid_file, "the grid file the table was built from (its `set` overrides apply)")->required();
  sub->add_option("--chemistry-modes", to.chemistry_modes, "POD modes per species (default 30; runs may use fewer: "
                  "coupling.reduced_chemistry_modes)")->check(CLI::Range(1, 100));
  sub->add_option("--table", to.table, "the complete table to add the model to (replaced atomically)")->required();
  sub->add_option("--threads", to.threads, "training threads (default 2)")->check(CLI::Range(1, 64));
  sub->callback([c] {
    c->options.input = {c->common.config, c->common.sets};
    c->options.log = log_line;
    const commands::TablesTrainResult r = commands::run_tables_train(c->options);
    emit(c->common, commands::tables_train_json(r), commands::tables_train_text(r));
  });
}

}  // namespace vasotone::cli
