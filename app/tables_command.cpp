// `vasotone tables build|info|query|merge` (issue 5): local-model tables in HDF5 (docs/tables.md).
//   build GRID.toml --out FILE.h5 [--shard K/N] [--fresh]    (FE builds only; also under mpirun -np N)
//   info FILE [--json]
//   query FILE --no-ratio N [--pathology P] [--mean-pressure-mmHg P] [--fallback full|error]
//   merge OUT.h5 IN1.h5 IN2.h5 ...
// build and train run the FE model: app/fe/tables_build_command.cpp. info and query: runtime/commands/tables_command.h.
#include <functional>
#include <string>

#include "app/commands.h"
#include "common/errors.h"
#include "common/table_io.h"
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
  static std::string out;
  static std::vector<std::string> inputs;
  add_common_options(sub, o);
  sub->add_option("OUT", out, "merged table (written as OUT.partial, then renamed)")->required();
  sub->add_option("INPUTS", inputs, "shard tables")->required()->expected(1, -1);
  sub->callback([] {
    // Without the FE code the coefficient lines cannot be refined (they need fit_surrogate): say so.
    std::function<void(table::TableData&)> finish = fe_extensions().finish_merged_table;
    if (!finish)
      finish = [](table::TableData&) {
        throw InputError("tables merge: this vasotone has no FE code to finish the table (surrogate lines); "
                         "merge with an FE build");
      };
    const table::TableData m = table::merge_tables(out, inputs, finish);
    Json j = Json::object();
    j["file"] = out;
    j["inputs"] = static_cast<int>(inputs.size());
    j["points_done"] = m.points_done();
    j["points_total"] = m.grid.num_points();
    j["complete"] = m.complete();
    j["parameter_hash"] = m.parameter_hash;
    emit(o, j,
         out + ": " + std::to_string(m.points_done()) + "/" + std::to_string(m.grid.num_points()) + " points from " +
             std::to_string(inputs.size()) + " tables" + (m.complete() ? " (complete)\n" : " (still incomplete)\n"));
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
