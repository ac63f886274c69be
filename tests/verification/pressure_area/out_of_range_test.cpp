// No silent extrapolation of the lumen law (docs/model.md section 5): a basal run at 180 bpm on a sweep that
// stops at 250 mmHg (the segment reaches ~333 mmHg) stops by default naming segment, pressure and range; with
// surrogate.out_of_range = "note" it goes on and says so in the progress, in run --json and in results.h5;
// --fallback=error stops whatever the key says. Coarse mesh, full FE path.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include "tests/support/run_cli.h"

namespace {
const std::string kScenario = std::string(VASOTONE_SOURCE_DIR) + "/pipelines/scenarios/basal.toml";
const std::string kCoarse =
    " --set geometry.mesh_circumferential=32 --set geometry.mesh_radial_media=4 --set geometry.mesh_radial_adventitia=2"
    " --set chemistry.intima_sublayers=2 --set heart.rate_bpm=180 --set sweep.max_pressure_mmHg=250 --set sweep.steps=8";
std::string out_dir(const std::string& tag) {
  return (std::filesystem::temp_directory_path() / ("vasotone_range_" + tag + "_" + std::to_string(::getpid()))).string();
}
// stdout of a shell command (h5dump from hdf5-tools, installed by pipelines/setup.sh).
std::string shell(const std::string& cmd) {
  const std::string file = out_dir("shell") + ".txt";
  if (std::system((cmd + " > " + file + " 2>&1").c_str()) == -1) return "";
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::remove(file);
  return text.str();
}
bool has(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }
}  // namespace

TEST_CASE("out of range: the default stops the run naming segment, pressure and range", "[range][cli]") {
  const std::string dir = out_dir("error");
  const auto r = vasotone_test::run_vasotone("run " + kScenario + " --full --json --out " + dir + kCoarse);
  CHECK(r.status == 1);
  CHECK(has(r.out, "\"complete\": false"));
  CHECK(has(r.out, "segment 'active'"));
  CHECK(has(r.out, "outside the range 0.0 .. 250.0 mmHg"));
  CHECK(has(r.out, "sweep.max_pressure_mmHg"));
  CHECK(std::filesystem::exists(dir + "/results-incomplete.h5"));
  CHECK(!std::filesystem::exists(dir + "/results.h5"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("out of range: 'note' goes on and records it everywhere", "[range][cli]") {
  const std::string dir = out_dir("note");
  const auto r = vasotone_test::run_vasotone("run " + kScenario + " --full --json --out " + dir + kCoarse +
                                                 " --set surrogate.out_of_range=note");
  CHECK(r.status == 0);
  CHECK(has(r.out, "\"complete\": true"));
  CHECK(has(r.err, "note: segment 'active'"));             // the progress line
  CHECK(has(r.out, "\"out_of_range\": true"));             // the step
  CHECK(has(r.out, "the law is extrapolated there"));      // run --json notes
  REQUIRE(std::filesystem::exists(dir + "/results.h5"));
  CHECK(has(shell("h5dump -a notes " + dir + "/results.h5"), "outside the range"));
  CHECK(has(shell("h5dump -d /slow/active/out_of_range " + dir + "/results.h5"), "(0): 1"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("out of range: --fallback=error stops even with 'note'", "[range][cli]") {
  const std::string dir = out_dir("strict");
  const auto r = vasotone_test::run_vasotone("run " + kScenario + " --full --fallback error --json --out " + dir + kCoarse +
                                             " --set surrogate.out_of_range=note");
  CHECK(r.status == 1);
  CHECK(has(r.out, "(--fallback=error)"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("out of range: a sweep that covers the beat raises nothing", "[range][cli]") {
  const std::string dir = out_dir("ok");
  const auto r = vasotone_test::run_vasotone("run " + kScenario + " --full --json --out " + dir + kCoarse +
                                             " --set sweep.max_pressure_mmHg=400");
  CHECK(r.status == 0);
  CHECK(has(r.out, "\"notes\": []"));
  CHECK(!has(r.out, "\"out_of_range\": true"));
  std::filesystem::remove_all(dir);
}
