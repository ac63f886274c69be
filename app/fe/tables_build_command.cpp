// `vasotone tables build [GRID.toml] [--out FILE.h5 | --tables DIR] [--shard K/N] [--fresh]` (also under mpirun -np N)
// and `vasotone tables train [GRID] [--table FILE | --tables DIR]`: the table commands that run the full FE model (FE builds only,
// registered by fe_extensions.cpp; offline/commands/tables_build_command.h; the others are in app/tables_command.cpp).
#include "app/commands.h"
#include "offline/commands/tables_build_command.h"

namespace vasotone::cli {

void register_tables_build(CLI::App* tables) {
  auto* sub = tables->add_subcommand(
      "build", "run the full local model over a grid (TOML) and write the HDF5 table; resumes from checkpoints");
  auto c = add_command<commands::TablesBuildOptions>(sub);
  commands::TablesBuildOptions& bo = c->options;
  sub->add_option("GRID", bo.grid_file,
                  "grid file (TOML: no_ratio, mean_pressure_mmHg, pathology, regulation, set; default: the table "
                  "store's pipelines/grids/fast.toml)");
  sub->add_option("--out", bo.out, "table to write (FILE.h5; default: the table store's HASH.h5 of these parameters)");
  sub->add_option("--tables", bo.tables, "the table store folder without --out (default: $VASOTONE_TABLES, else tables/)");
  sub->add_option("--shard", bo.shard, "K/N: build only the points with index % N == K (merge the shards afterwards)");
  sub->add_flag("--fresh", bo.fresh, "discard checkpoints of an earlier run of this build instead of resuming");
  sub->callback([c] {
    c->options.input = c->common.input;
    c->options.log = stderr_line;
    const commands::TablesBuildResult r = commands::run_tables_build(c->options);
    if (r.rank == 0) emit(c->common, commands::tables_build_json(r), commands::tables_build_text(r));  // MPI
  });
}

// `tables train GRID --table FILE`: the reduced transient model of a complete table (docs/tables.md section 7.1).
void register_tables_train(CLI::App* tables) {
  auto* sub = tables->add_subcommand(
      "train", "train the reduced transient model of a complete table on full-model transients and add it (/reduced)");
  auto c = add_command<commands::TablesTrainOptions>(sub);
  commands::TablesTrainOptions& to = c->options;
  sub->add_option("GRID", to.grid_file, "the grid file the table was built from (its `set` overrides apply; default: "
                  "the table store's pipelines/grids/fast.toml)");
  sub->add_option("--chemistry-modes", to.chemistry_modes,
                  "POD modes per species (default 30; runs may use fewer: "
                  "coupling.reduced_chemistry_modes)")
      ->check(in_range(1, 100));
  sub->add_option("--table", to.table, "the complete table to add the model to (replaced atomically; default: the "
                  "table store's HASH.h5 of these parameters)");
  sub->add_option("--tables", to.tables, "the table store folder without --table (default: $VASOTONE_TABLES, else tables/)");
  sub->add_option("--threads", to.threads, "training threads (default 2)")->check(in_range(1, 64));
  set_callback(sub, c, commands::run_tables_train, commands::tables_train_json, commands::tables_train_text,
               [](commands::TablesTrainOptions& o, const CommonOptions&) { o.log = stderr_line; });
}

}  // namespace vasotone::cli
