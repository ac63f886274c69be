// The library side of the thin commands (runtime/commands/): run_* returns a result value, the formatters
// print it. The CLI tests (tests/cli/) check the executable; these check the result values and that the text
// and JSON formatters agree with them.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <string>

#include "common/errors.h"
#include "common/units.h"
#include "runtime/commands/global_command.h"
#include "runtime/commands/params_command.h"
#include "runtime/commands/run_command.h"
#include "runtime/commands/tables_command.h"
#include "support/json_values.h"
#include "support/stand_in_local_model.h"

namespace {
using namespace vasotone;
const std::string kTable = std::string(VASOTONE_SOURCE_DIR) + "/tables/default.h5";
}  // namespace

TEST_CASE("commands: params, JSON and text agree, --markdown reads no config", "[commands]") {
  commands::ParamsOptions o;
  o.input.sets = {"tone.regulation=false"};
  const commands::ParamsResult r = commands::run_params(o);
  CHECK(vasotone_test::has_value(commands::params_json(r).dump(2), "regulation", "false"));
  CHECK(commands::params_text(r) == commands::params_json(r).dump(2) + "\n");
  o.input.sets = {"no_such.key=1"};
  CHECK_THROWS_AS(commands::run_params(o), InputError);
  o.markdown = true;  // the key reference: the bad key is not read
  CHECK(commands::params_markdown(commands::run_params(o)).find("| `regulation` |") != std::string::npos);
}

TEST_CASE("commands: global, the reported segment and the surrogate of the result", "[commands]") {
  commands::GlobalOptions o;
  o.surrogate = "1.749,1.669,73.509,0.273";
  const commands::GlobalResult r = commands::run_global(o);
  REQUIRE(r.report >= 0);
  CHECK(r.active[static_cast<std::size_t>(r.report)]);
  const std::string j = commands::global_json(r).dump(2);
  CHECK(vasotone_test::has_value(j, "segment", nlohmann::json(r.segments[static_cast<std::size_t>(r.report)]).dump()));
  CHECK(r.law.coefficients.c / units::mmHg == Approx(73.509));
  CHECK(commands::global_text(r).find("segment '" + r.segments[static_cast<std::size_t>(r.report)] + "': TAWSS") == 0);
  o.surrogate = "1,2,3";
  CHECK_THROWS_WITH(commands::run_global(o), Catch::Contains("--surrogate"));
  o.surrogate.clear();
  o.segment = "no_such_segment";
  CHECK_THROWS_AS(commands::run_global(o), InputError);
}

TEST_CASE("commands: tables query, the law at the requested pressures and a note above its range", "[commands]") {
  commands::TablesQueryOptions o;
  o.file = kTable;
  o.fallback = Fallback::Error;
  o.pressures_mmHg = {50.0, 100.0, 1000.0};
  int noted = 0;
  o.note = [&noted](const std::string&) { ++noted; };
  const commands::TablesQueryResult r = commands::run_tables_query(o);
  REQUIRE(r.area_cm2.size() == 3);
  for (std::size_t k = 0; k < 3; ++k)
    CHECK(r.area_cm2[k] == Approx(r.response.surrogate.area(r.pressure_mmHg[k] * units::mmHg) / units::cm2));
  CHECK(r.area_cm2[0] < r.area_cm2[1]);
  CHECK(noted == static_cast<int>(r.notes.size()));
  CHECK(r.notes.back().find("1000 mmHg is above the law's range") == 0);
  CHECK(commands::tables_query_json(r).dump(2).find("1000 mmHg is above the law's range") != std::string::npos);
  o.pressures_mmHg = {-1.0};
  CHECK_THROWS_WITH(commands::run_tables_query(o), Catch::Contains("--pressures-mmHg"));
}

TEST_CASE("commands: tables info of the shipped table and of a missing file", "[commands]") {
  commands::TablesInfoOptions o;
  o.file = kTable;
  const commands::TablesInfoResult r = commands::run_tables_info(o);
  CHECK(r.table.complete());
  CHECK(r.sweep_max_pressure > 0);
  const std::string text = commands::tables_info_text(r);
  CHECK(text.find(kTable + ": vasotone table, schema ") == 0);
  CHECK(text.find(" (complete)\n") != std::string::npos);
  CHECK(vasotone_test::has_value(commands::tables_info_json(r).dump(2), "complete", "true"));
  o.file = "/nonexistent/table.h5";
  CHECK_THROWS_WITH(commands::run_tables_info(o), Catch::Contains("/nonexistent/table.h5"));
}

// The run's header names the path the queries take: "table" only when the table answers them; a missing table
// with the full fallback runs on the full FE model (here a stand-in for it) and the header says so.
TEST_CASE("commands: run, the header says full FE when the table is not used", "[commands]") {
  auto header_of = [](const std::string& table) {
    commands::RunOptions o;
    o.scenario = std::string(VASOTONE_SOURCE_DIR) + "/pipelines/scenarios/basal.toml";
    o.table = table;
    o.out_dir = "commands-run-header";
    o.full_factory = [](const Parameters&) {
      auto response = [](double media_no) {
        LocalResponse r;
        r.surrogate = Surrogate::table4_basal();
        r.media.no_ratio = media_no;
        r.unloaded_radius = std::sqrt(r.surrogate.area(0) / units::pi);
        return r;
      };
      return std::make_unique<vasotone_test::StandInLocal>(response, 300.0);
    };
    std::string header;
    o.note = [&header](const std::string& line) { header += line; };
    const commands::RunResult r = commands::run_study(o);
    CHECK(r.exit_code() == 0);
    return header;
  };
  CHECK(header_of(kTable).find("), table") != std::string::npos);
  const std::string missing = header_of("no-such-table.h5");
  CHECK(missing.find("), full FE (the table is not used") != std::string::npos);
  CHECK(missing.find("table") == missing.find("table is not used"));  // "table" only in the explanation
}
