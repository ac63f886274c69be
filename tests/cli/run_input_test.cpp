// `vasotone run` with bad scenario files, through the real executable: one line on stderr naming the key,
// exit code 2, and no results file in --out. And a run with two active segments on the shipped table.
#include <catch2/catch.hpp>

#include "tests/support/run_cli.h"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/h5.h"
#include "common/parameters.h"
#include "common/tone_maps.h"

namespace {
namespace fs = std::filesystem;
namespace h5 = vasotone::h5;

using Run = vasotone_test::CliResult;
Run run_cli(const std::string& args, bool merge_stderr = true) {
  return vasotone_test::run_vasotone(args, merge_stderr ? vasotone_test::Stderr::IntoStdout
                                                         : vasotone_test::Stderr::Discard);
}
fs::path test_dir() {
  const auto dir = fs::temp_directory_path() / "vasotone_run_input_test";
  fs::create_directories(dir);
  return dir;
}
std::string scenario_file(const std::string& name, const std::string& text) {
  const auto path = test_dir() / (name + ".toml");
  std::ofstream(path) << text;
  return path.string();
}
// A scenario that is valid except for `extra` (appended to its [scenario] section) and `tail`.
std::string scenario(const std::string& extra, const std::string& tail = "", const std::string& mode = "coupled",
                     const std::string& duration = "2") {
  return "[scenario]\nname = \"bad\"\nmode = \"" + mode + "\"\nduration_min = " + duration + "\n" + extra + "\n" + tail;
}
void require_refused(const std::string& name, const std::string& text, const std::string& needle,
                     const std::string& more_args = "") {
  const fs::path out = test_dir() / ("out-" + name);
  fs::remove_all(out);
  const Run r = run_cli("run " + scenario_file(name, text) + " --out " + out.string() + " " + more_args);
  INFO(name << ": " << r.out);
  REQUIRE(r.status == 2);
  REQUIRE(r.out.find(needle) != std::string::npos);
  REQUIRE(std::count(r.out.begin(), r.out.end(), '\n') == 1);
  for (const char* f : {"results.h5", "slow.csv", "results-incomplete.h5", "results.h5.partial"})
    REQUIRE(!fs::exists(out / f));
}
}  // namespace

TEST_CASE("cli run: bad scenario files are refused with the key named", "[cli][run][errors]") {
  require_refused("unknown-key", scenario("durration_min = 5"), "durration_min");
  require_refused("unknown-section", scenario("", "[senario]\nname = \"x\"\n"), "senario");
  require_refused("unequal-lengths", scenario("heart_rate_times_min = [0, 5, 10]\nheart_rate_bpm = [60, 120]"),
                  "heart_rate_times_min");
  require_refused("non-increasing", scenario("heart_rate_times_min = [0, 5, 5]\nheart_rate_bpm = [60, 90, 120]"),
                  "heart_rate_times_min: times must increase strictly");
  require_refused("decreasing-tawss", scenario("tawss_ratio_times_min = [0, 2, 1]\ntawss_ratio = [1, 1.5, 1.5]"),
                  "tawss_ratio_times_min");
  require_refused("unknown-mode", scenario("", "", "global"), "scenario.mode");
  require_refused("negative-duration", scenario("", "", "coupled", "-2"), "duration_min");
  require_refused("zero-heart-rate", scenario("heart_rate_times_min = [0]\nheart_rate_bpm = [0]"), "heart_rate_bpm");
  require_refused("negative-tawss", scenario("tawss_ratio_times_min = [0]\ntawss_ratio = [-0.5]"), "tawss_ratio");
  require_refused("wrong-type", scenario("heart_rate_bpm = \"fast\"\nheart_rate_times_min = [0]"), "heart_rate_bpm");
  require_refused("unknown-pathology", scenario(""), "pathology", "--set network.segments.active.pathology=stenosed");
  require_refused("bad-slow-step", scenario("", "[coupling]\nslow_time_step_min = 0\n"), "slow_time_step_min");
  require_refused("table-missing", scenario(""), "/nonexistent/table.h5", "--table /nonexistent/table.h5 --fallback error");
}

TEST_CASE("cli run: a missing scenario file, and --config as a preset before the scenario", "[cli][run][errors]") {
  const Run missing = run_cli("run /nonexistent/scenario.toml");
  INFO(missing.out);
  REQUIRE(missing.status == 2);
  REQUIRE(missing.out.find("/nonexistent/scenario.toml") != std::string::npos);
  REQUIRE(std::count(missing.out.begin(), missing.out.end(), '\n') == 1);
  const std::string ok = scenario_file("ok", scenario(""));
  // A missing preset is refused naming it; an existing one is applied before the scenario.
  const Run missing_preset = run_cli("run " + ok + " --config /nonexistent/preset.toml");
  INFO(missing_preset.out);
  REQUIRE(missing_preset.status == 2);
  REQUIRE(missing_preset.out.find("/nonexistent/preset.toml") != std::string::npos);
  const std::string preset = scenario_file("preset", "[coupling]\nslow_time_step_min = 0\n");
  const Run bad_preset = run_cli("run " + ok + " --config " + preset);
  INFO(bad_preset.out);
  REQUIRE(bad_preset.status == 2);
  REQUIRE(bad_preset.out.find("slow_time_step_min") != std::string::npos);
}

namespace {
// slow.csv as columns by header name.
std::map<std::string, std::vector<double>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  REQUIRE(in);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream h(line);
  for (std::string n; std::getline(h, n, ',');) names.push_back(n);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string v;
    for (std::size_t i = 0; i < names.size() && std::getline(row, v, ','); ++i) cols[names[i]].push_back(std::stod(v));
  }
  return cols;
}
double group_attribute(const fs::path& h5, const std::string& group, const char* name) {
  const h5::File f = h5::File::open(h5.string(), h5::File::Mode::read, {});
  return f.open_group(group).attribute_double(name);
}
}  // namespace

TEST_CASE("cli run: two active segments (healthy and calcified branch) on the shipped table", "[cli][run]") {
  // The bifurcation of docs/user-guide.md with both branches active, one calcified; heart rate 60 -> 120 bpm.
  const std::string toml =
      "[scenario]\nname = \"two-branches\"\nmode = \"coupled\"\nduration_min = 4\n"
      "heart_rate_times_min = [0, 1, 3]\nheart_rate_bpm = [60, 60, 120]\n"
      "[endothelium]\nalpha_dys = 0.5\n"
      "[network.segments.upstream]\nfrom = \"heart\"\nto = \"bifurcation\"\n"
      "resistance_mmHg_s_per_mL = 0.1\ncompliance_mL_per_mmHg = 0.5\n"
      "[network.segments.left]\nfrom = \"bifurcation\"\nto = \"left_bed\"\nactive = true\nlength_cm = 30\n"
      "[network.segments.right]\nfrom = \"bifurcation\"\nto = \"right_bed\"\nactive = true\nlength_cm = 20\n"
      "pathology = \"calcified\"\n"
      "[network.segments.left_runoff]\nfrom = \"left_bed\"\nto = \"venous\"\n"
      "resistance_mmHg_s_per_mL = 2.0\ncompliance_mL_per_mmHg = 0.001\n"
      "[network.segments.right_runoff]\nfrom = \"right_bed\"\nto = \"venous\"\n"
      "resistance_mmHg_s_per_mL = 2.0\ncompliance_mL_per_mmHg = 0.001\n";
  const fs::path out = test_dir() / "out-two-branches";
  fs::remove_all(out);
  // --fallback error: the table must answer every query of both segments (no silent FE time).
  const Run r = run_cli("run " + scenario_file("two-branches", toml) + " --fallback error --out " + out.string());
  INFO(r.out);
  REQUIRE(r.status == 0);
  auto cols = read_csv(out / "slow.csv");
  REQUIRE(cols["t_min"].size() == 5);
  vasotone::Parameters p;
  p.endothelium.alpha_dys = 0.5;
  for (const std::string seg : {"left", "right"}) {
    const double tau_b = group_attribute(out / "results.h5", "/slow/" + seg, "tau_b_Pa");
    const auto& tawss = cols[seg + ".tawss_Pa"];
    const auto& N = cols[seg + ".no_endothelial_ratio"];
    REQUIRE(tawss.size() == 5);
    for (std::size_t k = 0; k < tawss.size(); ++k) {
      INFO(seg << " step " << k);
      // Each segment's endothelium sees its own TAWSS against its own tau_b (Eq. 24b/29), to the Eq. 33 tolerance.
      REQUIRE(std::fabs(N[k] - vasotone::endothelial_no_ratio(p, tawss[k], tau_b, 0.5)) < 1e-3);
    }
    REQUIRE(tawss.back() > tawss.front());  // the doubled heart rate raises the TAWSS of both branches
  }
  // The calcified branch relaxes (higher mean lambda_a) and carries a higher TAWSS, as in calcification.toml.
  REQUIRE(cols["right.lambda_a_media_mean"][0] > cols["left.lambda_a_media_mean"][0] + 0.05);
  REQUIRE(cols["right.tawss_Pa"][0] > cols["left.tawss_Pa"][0]);
  REQUIRE(std::fabs(cols["left.lambda_a_media_mean"][0] - p.tone.lambda_basal) < 1e-3);
}

TEST_CASE("cli run: a fixed point that does not converge exits 1 and leaves only an incomplete result",
          "[cli][run][errors]") {
  const fs::path out = test_dir() / "out-no-convergence";
  fs::remove_all(out);
  const Run r = run_cli("run " + std::string(VASOTONE_SOURCE_DIR) + "/pipelines/scenarios/heart-rate-severe.toml --out " +
                    out.string() + " --set coupling.max_iterations=1 --set coupling.tolerance=1e-12");
  INFO(r.out);
  REQUIRE(r.status == 1);
  REQUIRE(r.out.find("incomplete") != std::string::npos);
  REQUIRE(!fs::exists(out / "results.h5"));
  REQUIRE(!fs::exists(out / "slow.csv"));
  REQUIRE(fs::exists(out / "results-incomplete.h5"));
  REQUIRE(fs::exists(out / "slow-incomplete.csv"));
  const h5::File f = h5::File::open((out / "results-incomplete.h5").string(), h5::File::Mode::read, {});
  REQUIRE(f.attribute_double("complete") == 0.0);
}
