// Every active segment its own artery (issue 26): the segment's parameters (an artery file and inline overrides),
// their hash, the table store that finds a table by that hash, and what a run does when a segment has no table.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "common/config.h"
#include "common/errors.h"
#include "common/table/table_io.h"
#include "common/units.h"
#include "runtime/commands/run_command.h"
#include "runtime/local/table_store.h"
#include "support/json_values.h"
#include "support/stand_in_local_model.h"

namespace {
using namespace vasotone;
namespace fs = std::filesystem;
const std::string kArterySource = VASOTONE_SOURCE_DIR;
const std::string kArteryTwoSegments = kArterySource + "/pipelines/scenarios/beyond/two-active-segments.toml";

// A fresh folder under the test's working directory.
fs::path artery_fresh_dir(const std::string& name) {
  const fs::path d = fs::absolute(name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void artery_write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

// The two-segment scenario with extra TOML appended (segment tables may be re-opened as sub-tables).
fs::path artery_scenario_with(const fs::path& dir, const std::string& extra) {
  std::ifstream in(kArteryTwoSegments);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path path = dir / "scenario.toml";
  artery_write(path, text + "\n" + extra);
  return path;
}

LocalModelFactory artery_stand_in_full() {
  return [](const Parameters&) {
    auto response = [](double media_no) {
      LocalResponse r;
      r.surrogate = Surrogate::table4_basal();
      r.media.no_ratio = media_no;
      r.unloaded_radius = std::sqrt(r.surrogate.area(0) / units::pi);
      r.source = LocalSource::Full;  // stands in for the full FE model
      return r;
    };
    return std::make_unique<vasotone_test::StandInLocal>(response, 300.0);
  };
}
}  // namespace

TEST_CASE("segment arteries: a file and inline overrides give each segment its own parameters and hash", "[arteries]") {
  const fs::path dir = artery_fresh_dir("segment-arteries-params");
  artery_write(dir / "carotid.toml", "[geometry]\ninner_radius_mm = 3.0\n[tone]\nk_lambda = 8\n");
  const fs::path scenario = artery_scenario_with(dir,
                                          "[network.segments.left_iliac.geometry]\n"
                                          "[network.segments.right_iliac.tone]\nk_lambda = 8\n");
  // `local` by --set is relative to the working directory; in a file, relative to that file (below).
  const Parameters p =
      load_parameters({scenario.string()}, {"network.segments.left_iliac.local=" + (dir / "carotid.toml").string()});
  const Parameters left = segment_parameters(p, "left_iliac");
  const Parameters right = segment_parameters(p, "right_iliac");
  CHECK(left.geometry.inner_radius == Approx(3.0 * units::mm).epsilon(1e-15));
  CHECK(left.tone.k_lambda == 8.0);
  CHECK(right.tone.k_lambda == 8.0);
  CHECK(right.geometry.inner_radius == p.geometry.inner_radius);
  CHECK(p.tone.k_lambda != 8.0);  // the run's own parameters are untouched
  const std::string h_run = table::parameter_hash(p), h_left = table::parameter_hash(left),
                    h_right = table::parameter_hash(right);
  CHECK(h_left != h_run);
  CHECK(h_right != h_run);
  CHECK(h_left != h_right);
  // The same override on the run's parameters gives the same hash: equal arteries share one table.
  CHECK(table::parameter_hash(load_parameters(std::vector<std::string>{}, {"tone.k_lambda=8"})) == h_right);
  CHECK(segment_artery(p.network.segments.at("left_iliac")) == "carotid");
  CHECK(segment_artery(p.network.segments.at("right_iliac")) == "default + 1 override(s)");

  // A file named in a config file is relative to that file.
  fs::create_directories(dir / "sub");
  artery_write(dir / "sub" / "carotid.toml", "[tone]\nk_lambda = 9\n");
  std::string text(std::istreambuf_iterator<char>(std::ifstream(kArteryTwoSegments).rdbuf()), {});
  const std::string header = "[network.segments.left_iliac]\n";
  text.replace(text.find(header), header.size(), header + "local = \"carotid.toml\"\n");
  artery_write(dir / "sub" / "scenario.toml", text);
  CHECK(
      segment_parameters(load_parameters({(dir / "sub" / "scenario.toml").string()}, {}), "left_iliac").tone.k_lambda ==
      9.0);
}

TEST_CASE("segment arteries: bad artery input names the segment, the file and the key", "[arteries]") {
  const fs::path dir = artery_fresh_dir("segment-arteries-errors");
  const std::string left = "network.segments.left_iliac";
  auto load = [&](const std::string& extra, const std::vector<std::string>& sets = {}) {
    return load_parameters({artery_scenario_with(dir, extra).string()}, sets);
  };
  artery_write(dir / "network.toml", "[network]\noutlet_pressure_mmHg = 5\n");
  CHECK_THROWS_WITH(load("", {left + ".local=" + (dir / "network.toml").string()}),
                    Catch::Contains("[network] is not a local-model section"));
  CHECK_THROWS_WITH(load("", {left + ".local=" + (dir / "missing.toml").string()}), Catch::Contains("missing.toml"));
  CHECK_THROWS_WITH(load("[network.segments.right_iliac.tone]\nno_such_key = 1\n"),
                    Catch::Contains("network.segments.right_iliac.tone.no_such_key") && Catch::Contains("unknown key"));
  CHECK_THROWS_WITH(load("[network.segments.right_iliac.tone]\nk_lambda = -1\n"),
                    Catch::Contains("network.segments.right_iliac.tone.k_lambda"));
  CHECK_THROWS_WITH(load("", {"network.segments.aorta.tone.k_lambda=8"}), Catch::Contains("active segments only"));
  CHECK_THROWS_WITH(load("", {left + ".tone.k_lambda=oops"}), Catch::Contains(left + ".tone.k_lambda"));
  CHECK_THROWS_AS(load("", {left + ".local="}), InputError);
  artery_write(dir / "bad-radius.toml", "[geometry]\ninner_radius_mm = -2\n");
  CHECK_THROWS_WITH(load("", {left + ".local=" + (dir / "bad-radius.toml").string()}),
                    Catch::Contains("inner_radius_mm"));
}

TEST_CASE("table store: a table is found by the parameter hash it was built with", "[arteries][store]") {
  const fs::path dir = artery_fresh_dir("segment-arteries-store");
  const std::string shipped = kArterySource + "/tables/default.h5";
  fs::create_symlink(shipped, dir / "aorta.h5");
  artery_write(dir / "junk.h5", "not an HDF5 file");
  const TableStore store(dir.string());
  const std::string hash = table::parameter_hash(Parameters{});
  CHECK(store.find(hash) == (dir / "aorta.h5").string());
  CHECK(store.find("0123456789abcdef").empty());
  CHECK(store.path_for(hash) == (dir / (hash + ".h5")).string());
  // DIR/HASH.h5 is taken first.
  fs::create_symlink(shipped, dir / (hash + ".h5"));
  CHECK(store.find(hash) == (dir / (hash + ".h5")).string());
  // A missing store finds nothing (and does not throw).
  CHECK(TableStore((dir / "none").string()).find(hash).empty());
}

TEST_CASE("run: segments with different arteries use different tables, a missing one falls back or refuses",
          "[arteries][store]") {
  const fs::path dir = artery_fresh_dir("segment-arteries-run");
  const fs::path store = artery_fresh_dir("segment-arteries-run-store");
  fs::create_symlink(kArterySource + "/tables/default.h5", store / "aorta.h5");
  const fs::path scenario = artery_scenario_with(dir, "[network.segments.right_iliac.tone]\nk_lambda = 8\n");
  commands::RunOptions o;
  o.scenario = scenario.string();
  o.input.sets = {"scenario.duration_min=2"};
  o.tables = store.string();
  o.out_dir = (dir / "out").string();
  o.full_factory = artery_stand_in_full();
  std::string notes;
  o.notify = [&notes](const std::string& line) { notes += line + "\n"; };

  SECTION("--fallback error refuses the segment without a table, naming the command that builds it") {
    o.fallback = Fallback::Error;
    CHECK_THROWS_WITH(commands::run_study(o),
                      Catch::Contains("segment 'right_iliac'") && Catch::Contains("no table for its parameters") &&
                          Catch::Contains("vasotone tables build") && Catch::Contains("--set 'tone.k_lambda=8'"));
  }
  SECTION("the default falls back to the full model for that segment only, with a note") {
    const commands::RunResult r = commands::run_study(o);
    REQUIRE(r.exit_code() == 0);
    REQUIRE(r.scenario.local_models.size() == 2);
    const SegmentLocalModel& l = r.scenario.local_models[0];
    const SegmentLocalModel& rr = r.scenario.local_models[1];
    CHECK(l.segment == "left_iliac");
    CHECK(l.source == LocalSource::Table);
    CHECK(l.table == (store / "aorta.h5").string());
    CHECK(rr.segment == "right_iliac");
    CHECK(rr.source == LocalSource::Full);
    CHECK(rr.table.empty());
    CHECK(l.parameter_hash != rr.parameter_hash);
    CHECK(notes.find("segment 'right_iliac' (artery default + 1 override(s)): no table") != std::string::npos);
    CHECK(notes.find("segment 'left_iliac'") == std::string::npos);
    const auto json = nlohmann::ordered_json::parse(commands::run_json(r).dump(2));
    const auto& lm_left = json["segments"]["left_iliac"]["local_model"];
    const auto& lm_right = json["segments"]["right_iliac"]["local_model"];
    CHECK(lm_left["artery"] == "default");
    CHECK(lm_left["parameter_hash"] == l.parameter_hash);
    CHECK(lm_left["table"] == l.table);
    CHECK(lm_left["source"] == "table");
    CHECK(lm_right["table"].is_null());
    CHECK(lm_right["source"] == "full");
    for (const auto& s : r.scenario.steps) {
      CHECK(s.segments[0].local_source == LocalSource::Table);
      CHECK(s.segments[1].local_source == LocalSource::Full);
    }
  }
  SECTION("equal arteries share one table") {
    const fs::path same = artery_scenario_with(dir, "");
    o.scenario = same.string();
    const commands::RunResult r = commands::run_study(o);
    REQUIRE(r.exit_code() == 0);
    CHECK(r.scenario.local_models[0].table == r.scenario.local_models[1].table);
    CHECK(r.scenario.local_models[0].parameter_hash == r.scenario.local_models[1].parameter_hash);
    CHECK(notes.find("no table") == std::string::npos);
  }
}
