// `vasotone check consistency` end to end, reduced (issue 7): tables built in the test with `tables build` on a coarse
// mesh (32 x (4+2) elements, 6 sweep steps), short scenarios written by the test, few point checks. A table dense in N
// around the tone switch passes against the full FE model; the same table with a coarsened grid fails (exit 1, the
// failing quantities named); a table whose parameter hash differs from the run's is refused (exit 2, the reason and
// the differing key named); the JSON report carries the table's SHA-256 (checked against sha256sum) and parameter
// hash.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include "tests/support/run_cli.h"
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include "support/json_values.h"

using namespace std::string_literals;
namespace fs = std::filesystem;

namespace {
const char* kSets =
    "\"geometry.mesh_circumferential=32\", \"geometry.mesh_radial_media=4\", \"geometry.mesh_radial_adventitia=2\", "
    "\"sweep.steps=6\", \"chemistry.intima_sublayers=2\"";
const char* kCliSets =
    " --set geometry.mesh_circumferential=32 --set geometry.mesh_radial_media=4 --set "
    "geometry.mesh_radial_adventitia=2 --set sweep.steps=6 --set chemistry.intima_sublayers=2";

using Run = vasotone_test::CliResult;
Run run(const std::string& args) { return vasotone_test::run_vasotone(args); }
void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
bool has(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }
using vasotone_test::values_of;  // the values of one JSON key in document order (the run's steps)
// The model that answered each slow step of a run's JSON (steps[k].local_model: "table" | "full"), as JSON text.
std::vector<std::string> step_sources(const std::string& json) {
  std::vector<std::string> out;
  const auto doc = nlohmann::ordered_json::parse(json);  // kept: a range-for over a temporary's member dangles
  for (const auto& step : doc.at("steps")) out.push_back(step.at("local_model").dump());
  return out;
}

// The test files, written once per process; each table is built on first use (ctest runs every test case in its own
// process: the dense table, ~10 s, only where it is needed).
struct Fixture {
  std::string dir, steady, ramp;
  Fixture() {
    dir = "/tmp/vasotone_check_consistency_" + std::to_string(::getpid());
    fs::remove_all(dir);
    fs::create_directories(dir);
    // Dense in N where the tone switches (k_lambda = 100 in Eq. 25a; 0.0125 apart as in the default grid), p_mean
    // around the basal 94 mmHg (at 80 mmHg this coarse mesh's sweep fails at N = 1).
    write(dir + "/fine.toml",
          "no_ratio = [0.8, 0.9, 0.95, 0.9625, 0.975, 0.9875, 1.0, 1.0125, 1.025, 1.0375, 1.05, 1.0625, 1.075, 1.1, "
          "1.2, 1.5]\n"
          "mean_pressure_mmHg = [90, 100, 110]\nvariants = [\"healthy\"]\nset = ["s +
              kSets + "]\n");
    // The same wall with the grid coarsened: three N nodes, one p_mean.
    write(dir + "/coarse.toml",
          "no_ratio = [0.8, 1.0, 1.5]\nmean_pressure_mmHg = [100]\nvariants = [\"healthy\"]\nset = ["s + kSets + "]\n");
    // TAWSS held at +2 %: N ~ 1.02, inside the tone switch and off the grid (Eq. 24); a steady equilibrium.
    steady = dir + "/steady.toml";
    write(steady,
          "[scenario]\nname = \"steady-off-grid\"\nmode = \"local\"\nduration_min = 0\n"
          "tawss_ratio_times_min = [0]\ntawss_ratio = [1.02]\n");
    // A short transient: TAWSS +5 % over 1 min, two slow steps of 1 min.
    ramp = dir + "/ramp.toml";
    write(ramp,
          "[scenario]\nname = \"short-ramp\"\nmode = \"local\"\nduration_min = 2\n"
          "tawss_ratio_times_min = [0, 1]\ntawss_ratio = [1.0, 1.05]\n[coupling]\nslow_time_step_min = 1\n");
  }
  ~Fixture() { fs::remove_all(dir); }
  std::string table(const std::string& name) const {
    const std::string out = dir + "/" + name + ".h5";
    if (!fs::exists(out)) {
      const Run r = run("tables build " + dir + "/" + name + ".toml --out " + out);
      if (r.status != 0) throw std::runtime_error("tables build " + name + " failed: " + r.err);
    }
    return out;
  }
};
Fixture& fixture() {
  static Fixture f;
  return f;
}
}  // namespace

TEST_CASE("check consistency: a table dense around the tone switch passes against the full model") {
  const Fixture& f = fixture();
  const std::string fine = f.table("fine");
  SECTION("a steady equilibrium off the grid and random off-grid points pass") {
    const Run r =
        run("check consistency --table " + fine + " --scenario " + f.steady + " --points 6 --seed 5 --json" + kCliSets);
    INFO(r.err);
    INFO(r.out);
    CHECK(r.status == 0);
    CHECK(has(r.out, "\"pass\": true"));
    CHECK(!has(r.out, "\"pass\": false"));
    CHECK(has(r.out, "\"scenario\": \"steady-off-grid\""));
    CHECK(has(r.out, "\"steady\": true"));
    CHECK(has(r.out, "\"key\": \"tau_Pa\""));
    CHECK(has(r.out, "\"key\": \"r_unloaded_mm\""));
    CHECK(has(r.out, "\"count\": 6"));
    CHECK(has(r.out, "\"source_table\": \"table\""));
    CHECK(!has(r.out, "\"source_table\": \"full\""));
    // Progress per scenario and per point on stderr.
    CHECK(has(r.err, "[1/1] 'steady-off-grid': full path"));
    CHECK(has(r.err, "point 6/6"));
    // The table's SHA-256 is the file's (sha256sum).
    std::string sum;
    if (FILE* pipe = ::popen(("sha256sum " + fine).c_str(), "r")) {
      char buf[65] = {};
      if (std::fread(buf, 1, 64, pipe) == 64) sum = buf;
      ::pclose(pipe);
    }
    if (!sum.empty()) CHECK(has(r.out, "\"sha256\": \"" + sum + "\""));
  }
  SECTION("a transient run is compared step by step, waveforms included") {
    const Run r = run("check consistency --table " + fine + " --scenario " + f.ramp + " --json" + kCliSets);
    INFO(r.err);
    // Pass or fail is the table's business (docs/consistency.md); the report must be complete either way.
    CHECK((r.status == 0 || r.status == 1));
    CHECK(has(r.out, "\"slow_steps\": 3"));
    CHECK(has(r.out, "\"steady\": false"));
    for (const char* k : {"p_mean_mmHg", "pulse_pressure_mmHg", "tawss_Pa", "r_mean_mm", "r_unloaded_mm",
                          "no_endothelial_ratio", "no_media_mean_ratio", "ros_media_mean_ratio", "lambda_a_media_mean",
                          "R_mmHg_s_per_mL", "C_mL_per_mmHg", "tau_b_Pa", "p_mmHg", "q_mL_per_s", "r_mm", "tau_Pa"}) {
      INFO(k);
      CHECK(has(r.out, "\"key\": \""s + k + "\""));
    }
    CHECK(has(r.out, "\"at_t_s\""));
    // The ramp crosses the tone switch: the table path hands those steps to the full model and says so.
    CHECK(has(r.out, "the tone is switching"));
    const auto handed = values_of(r.out, "table_steps_on_full");
    REQUIRE(handed.size() == 1);
    CHECK(std::stoi(handed[0]) > 0);
    // With the switch disabled the table's lag model answers every step.
    const Run lag = run("check consistency --table " + fine + " --scenario " + f.ramp + " --json" + kCliSets +
                        " --set coupling.table_transient_tolerance=1");
    INFO(lag.err);
    CHECK((lag.status == 0 || lag.status == 1));
    // The table covered every query; its one note says that it has no reduced transient model, so the lag model
    // answers the transient steps (issue 27: never without a note).
    const auto notes = vasotone_test::json_values(lag.out, "table_notes");
    REQUIRE(notes.size() == 1);
    REQUIRE(notes[0].size() == 1);
    CHECK(has(notes[0][0].get<std::string>(), "has no reduced transient model"));
    CHECK(has(lag.out, "\"table_steps_on_full\": 0"));
  }
}


TEST_CASE("table path: while the tone switches the steps run on the full model, then back on the table") {
  const Fixture& f = fixture();
  const std::string fine = f.table("fine");
  // TAWSS +5 % over 1 min (N ~ 1 -> 1.05, across the switch), then held: 2-min steps until the wall has settled.
  const std::string sw = f.dir + "/switch.toml";
  write(sw,
        "[scenario]\nname = \"switch\"\nmode = \"local\"\nduration_min = 30\n"
        "tawss_ratio_times_min = [0, 1]\ntawss_ratio = [1.0, 1.05]\n[coupling]\nslow_time_step_min = 2\n");
  const Run def = run("run " + sw + " --table " + fine + " --json --out " + f.dir + "/def" + kCliSets);
  const Run lag = run("run " + sw + " --table " + fine + " --json --out " + f.dir + "/lag" + kCliSets +
                      " --set coupling.table_transient_tolerance=1");
  const Run full = run("run " + sw + " --full --json --out " + f.dir + "/full" + kCliSets);
  INFO(def.err);
  REQUIRE(def.status == 0);
  REQUIRE(lag.status == 0);
  REQUIRE(full.status == 0);
  const auto src = step_sources(def.out), src_lag = step_sources(lag.out);
  REQUIRE(src.size() == 16);
  REQUIRE(src_lag.size() == 16);
  for (const auto& s : src_lag) CHECK(s == "\"table\"");
  CHECK(src[0] == "\"table\"");   // the steady start
  CHECK(src[1] == "\"full\"");    // the first step crosses the switch
  CHECK(src.back() == "\"table\"");  // settled: back on the table
  // Until the hand-back the table path is the full model's run from the same (basal) state: equal answers.
  std::size_t back = 1;
  while (back < src.size() && src[back] == "\"full\"") ++back;
  CHECK(back < src.size());
  for (const char* key : {"r_unloaded_mm", "r_mean_mm", "lambda_a_media_mean", "no_media_mean_ratio"}) {
    INFO(key);
    const auto a = values_of(def.out, key), b = values_of(full.out, key), c = values_of(lag.out, key);
    REQUIRE(a.size() == b.size());
    double worst_def = 0, worst_lag = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      const double x = std::stod(a[k]), y = std::stod(b[k]), z = std::stod(c[k]);
      // steps 1 .. back - 1: the same solves as --full, up to their Newton tolerances (step 0 is the table's)
      if (k >= 1 && k < back) CHECK(std::abs(x / y - 1) < 1e-5);
      worst_def = std::max(worst_def, std::abs(x / y - 1));
      worst_lag = std::max(worst_lag, std::abs(z / y - 1));
    }
    std::printf("%s: max rel. difference to --full: switching %.4f %%, lag model only %.4f %%\n", key,
                100 * worst_def, 100 * worst_lag);
    CHECK(worst_def < 0.005);  // issue 7's radius threshold, the strictest of these
    CHECK(worst_def < worst_lag);
  }
}

TEST_CASE("table path: a coupled study switching its tone passes against the full model, and the error fallback refuses what the lag model cannot vouch for") {
  const Fixture& f = fixture();
  const std::string fine = f.table("fine");
  // Heart rate 60 -> 66 bpm over 2 min (p_mean stays inside the table's 90-110 mmHg) (TAWSS and N rise across the switch with Aitken iterations), 1-min steps.
  const std::string hr = f.dir + "/heart.toml";
  write(hr,
        "[scenario]\nname = \"heart\"\nmode = \"coupled\"\nduration_min = 6\n"
        "heart_rate_times_min = [0, 1, 3]\nheart_rate_bpm = [60, 60, 66]\n[coupling]\nslow_time_step_min = 1\n");
  // The hand-over tolerance 1e-3 (default 5e-3): this 10 % rate rise moves lambda_a by 0.0034 only, and the lag
  // field departs by about 1e-3, so that the hand-over is exercised. (Under a test name with a ';' ctest ran none of
  // this until 2026-12-25: at the default the secant coupling of 2026-12-24 hands nothing over here.)
  const std::string tolerance = " --set coupling.table_transient_tolerance=1e-3";
  const Run r = run("check consistency --table " + fine + " --scenario " + hr + " --json" + kCliSets + tolerance);
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(has(r.out, "\"pass\": true"));
  const auto handed = values_of(r.out, "table_steps_on_full");
  REQUIRE(handed.size() == 1);
  CHECK(std::stoi(handed[0]) > 0);
  // --fallback=error: the table has no /reduced, so the lag model would answer the steps it cannot vouch for (those
  // handed over above): refused, naming the departure. With the hand-over off (tolerance 1) the lag model answers
  // every step, and says so.
  const Run e = run("run " + hr + " --table " + fine + " --fallback error --json --out " + f.dir + "/heart-error" +
                    kCliSets + tolerance);
  INFO(e.err);
  CHECK(e.status == 1);
  CHECK(has(e.err, "cannot vouch for"));
  const Run e1 = run("run " + hr + " --table " + fine +
                     " --fallback error --set coupling.table_transient_tolerance=1 --json --out " + f.dir +
                     "/heart-error1" + kCliSets);
  INFO(e1.err);
  REQUIRE(e1.status == 0);
  CHECK(has(e1.err, "has no reduced transient model"));
  const auto src = step_sources(e1.out);
  REQUIRE(src.size() == 7);
  for (const auto& s : src) CHECK(s == "\"table\"");
}

TEST_CASE("check consistency: the same wall with a coarsened grid fails, naming the quantities") {
  const Fixture& f = fixture();
  const Run r = run("check consistency --table " + f.table("coarse") + " --scenario " + f.steady +
                    " --points 3 --seed 5" + kCliSets);
  INFO(r.err);
  INFO(r.out);
  CHECK(r.status == 1);
  CHECK(has(r.out, "result: FAIL"));
  CHECK(has(r.err, "check consistency: FAIL"));
  // The radius (and A(p) at the points) are off by far more than 0.5 % between N = 1 and 1.5.
  std::istringstream lines(r.out);
  bool radius_fails = false;
  for (std::string l; std::getline(lines, l);)
    if (has(l, "r_unloaded_mm") && has(l, "FAIL")) radius_fails = true;
  CHECK(radius_fails);
  CHECK(has(r.out, "max over the points"));
}

TEST_CASE("check consistency: a table built with other parameters is refused with the reason") {
  const Fixture& f = fixture();
  const std::string coarse = f.table("coarse");
  const Run r =
      run("check consistency --table " + coarse + " --scenario " + f.steady + kCliSets + " --set sweep.steps=5");
  CHECK(r.status == 2);
  INFO(r.err);
  CHECK(has(r.err, "built with other parameters"));
  CHECK(has(r.err, "sweep.steps = 5 (table: 6)"));
  CHECK(has(r.err, f.steady));
  CHECK(r.out.empty());  // refused before anything ran
  // The point checks alone are refused the same way.
  const Run q =
      run("check consistency --table " + coarse + " --points-only --points 2" + kCliSets + " --set sweep.steps=5");
  CHECK(q.status == 2);
  CHECK(has(q.err, "point checks: table"));
  // An incomplete or missing table is refused too.
  const Run m = run("check consistency --table " + f.dir + "/missing.h5 --scenario " + f.steady + kCliSets);
  CHECK(m.status == 2);
  CHECK(has(m.err, "missing.h5"));
}
