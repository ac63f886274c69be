// `vasotone tables build|info|query|merge` (issue 5): local-model tables in HDF5 (docs/tables.md).
//   build GRID.toml --out FILE.h5 [--shard K/N] [--fresh]    (FE builds only; also under mpirun -np N)
//   info FILE [--json]
//   query FILE --no-ratio N [--pathology P] [--mean-pressure-mmHg P] [--fallback full|error]
//   merge OUT.h5 IN1.h5 IN2.h5 ...
// build and train run the FE model: app/fe/tables_build_command.cpp. info, query and merge:
// runtime/commands/tables_command.h.
#include <functional>
#include <string>

#include "app/commands.h"
#include "runtime/commands/tables_command.h"

namespace vasotone::cli {

namespace {

void register_info(CLI::App* tables) {
  auto* sub = tables->add_subcommand("info", "axes, ranges, points, parameter hash and completeness of a table");
  static CommonOptions o;
  static commands::TablesInfoOptions io;
  add_common_options(sub, o);
  sub->add_option("FILE", io.file, "table (HDF5)")->required();
  sub->callback([] {
    io.input = {o.config, o.sets};
    const commands::TablesInfoResult r = commands::run_tables_info(io);
    emit(o, commands::tables_info_json(r), commands::tables_info_text(r));
  });
}

void register_query(CLI::App* tables) {
  auto* sub = tables->add_subcommand("query", "the interpolated Eq. 27 surrogate and media means at one point");
  static CommonOptions o;
  static commands::TablesQueryOptions qo;
  add_common_options(sub, o);
  sub->add_option("FILE", qo.file, "table (HDF5)")->required();
  sub->add_option("--pressures-mmHg", qo.pressures_mmHg,
                  "pressures at which to evaluate the runtime lumen law (comma-separated; default: the sweep pressures)")
      ->delimiter(',');
  sub->add_option("--no-ratio", qo.no_ratio, "endothelial NO ratio N = C_NO,e / C_NO^b")->required();
  sub->add_option("--pathology", qo.pathology, "healthy | calcified")->check(CLI::IsMember({"healthy", "calcified"}));
  sub->add_option("--mean-pressure-mmHg", qo.mean_pressure_mmHg, "cycle-mean segment pressure (default 100 mmHg)");
  sub->add_option("--fallback", qo.fallback, "when the table cannot answer: full (solve with the FE model) or error")
      ->check(CLI::IsMember({"full", "error"}));
  sub->callback([] {
    qo.input = {o.config, o.sets};
    qo.full_factory = full_model_factory();
    qo.note = [](const std::string& s) { note(o, "vasotone: note: " + s); };
    const commands::TablesQueryResult r = commands::run_tables_query(qo);
    emit(o, commands::tables_query_json(r), commands::tables_query_text(r));
  });
}

void register_merge(CLI::App* tables) {
  auto* sub = tables->add_subcommand("merge", "join shard tables of one build (--shard K/N) into one table");
  static CommonOptions o;
  static commands::TablesMergeOptions mo;
  add_common_options(sub, o);
  sub->add_option("OUT", mo.out, "merged table (written as OUT.partial, then renamed)")->required();
  sub->add_option("INPUTS", mo.inputs, "shard tables")->required()->expected(1, -1);
  sub->callback([] {
    mo.finish = fe_extensions().finish_merged_table;  // empty without the FE model: the merge says so
    const commands::TablesMergeResult r = commands::run_tables_merge(mo);
    emit(o, commands::tables_merge_json(r), commands::tables_merge_text(r));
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
