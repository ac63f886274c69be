// `vasotone tables build|info|query|merge` (issue 5): local-model tables in HDF5 (docs/tables.md).
//   build GRID.toml --out FILE.h5 [--shard K/N] [--fresh]    (FE builds only; also under mpirun -np N)
//   info FILE [--json]
//   query FILE --no-ratio N [--pathology P] [--mean-pressure-mmHg P] [--fallback full|error]
//   merge OUT.h5 IN1.h5 IN2.h5 ...
// build and train run the FE model: app/fe/tables_build_command.cpp (offline/commands/tables_build_command.h).
// info, query and merge: runtime/commands/tables_command.h.
#include <functional>
#include <string>

#include "app/commands.h"
#include "runtime/commands/tables_command.h"

namespace vasotone::cli {

namespace {

void register_info(CLI::App* tables) {
  auto* sub = tables->add_subcommand("info", "axes, ranges, points, parameter hash and completeness of a table");
  auto c = add_command<commands::TablesInfoOptions>(sub);
  sub->add_option("FILE", c->options.file, "table (HDF5)")->required();
  set_callback(sub, c, commands::run_tables_info, commands::tables_info_json, commands::tables_info_text);
}

void register_query(CLI::App* tables) {
  auto* sub = tables->add_subcommand("query", "the interpolated Eq. 27 surrogate and media means at one point");
  auto c = add_command<commands::TablesQueryOptions>(sub);
  commands::TablesQueryOptions& qo = c->options;
  sub->add_option("FILE", qo.file, "table (HDF5)")->required();
  sub->add_option("--pressures-mmHg", qo.pressures_mmHg,
                  "pressures at which to evaluate the runtime lumen law (comma-separated; default: the sweep pressures)")
      ->delimiter(',');
  sub->add_option("--no-ratio", qo.no_ratio, "endothelial NO ratio N = C_NO,e / C_NO^b")->required();
  add_choice_option<Pathology>(sub, "--pathology", qo.pathology, "healthy | calcified");
  sub->add_option("--mean-pressure-mmHg", qo.mean_pressure_mmHg, "cycle-mean segment pressure (default 100 mmHg)");
  add_choice_option<Fallback>(sub, "--fallback", qo.fallback,
                              "when the table cannot answer: full (solve with the FE model) or error");
  set_callback(sub, c, commands::run_tables_query, commands::tables_query_json, commands::tables_query_text,
               [](commands::TablesQueryOptions& o, const CommonOptions& common) {
                 o.full_factory = full_model_factory();
                 o.note = note_sink(common, "vasotone: note: ");
               });
}

void register_merge(CLI::App* tables) {
  auto* sub = tables->add_subcommand("merge", "join shard tables of one build (--shard K/N) into one table");
  auto c = add_command<commands::TablesMergeOptions>(sub);
  sub->add_option("OUT", c->options.out, "merged table (written as OUT.partial, then renamed)")->required();
  sub->add_option("INPUTS", c->options.inputs, "shard tables")->required()->expected(1, -1);
  sub->callback([c] {
    c->options.finish = fe_extensions().finish_merged_table;  // empty without the FE model: the merge says so
    const commands::TablesMergeResult r = commands::run_tables_merge(c->options);
    emit(c->common, commands::tables_merge_json(r), commands::tables_merge_text(r));
  });
}

}  // namespace

void register_tables(CLI::App& app) {
  auto* tables = app.add_subcommand("tables", "local-model tables: build, info, query, merge (docs/tables.md)");
  tables->require_subcommand(1);
  for (const auto& add : fe_extensions().tables_commands) add(tables);  // build, train (FE builds)
  register_info(tables);
  register_query(tables);
  register_merge(tables);
}

}  // namespace vasotone::cli
