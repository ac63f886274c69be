// Bad input through the real executable: one line on stderr naming the problem, exit code 2,
// and no output file left behind.
#include <catch2/catch.hpp>

#include "tests/support/run_cli.h"

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {
using Run = vasotone_test::CliResult;
Run run(const std::string& args) { return vasotone_test::run_vasotone(args, vasotone_test::Stderr::IntoStdout); }
std::string tmp_file(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "vasotone_cli_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}
void require_one_line_error(const Run& r, const std::string& needle) {
  INFO(r.out);
  REQUIRE(r.status == 2);
  REQUIRE(r.out.find(needle) != std::string::npos);
  REQUIRE(std::count(r.out.begin(), r.out.end(), '\n') == 1);
}
}  // namespace

TEST_CASE("cli: unknown key", "[cli][errors]") {
  require_one_line_error(run("global --set blood.colour=red"), "unknown key 'colour'");
  require_one_line_error(run("global --config " + tmp_file("unknown.toml", "[heart]\nrate = 60\n")), "heart.rate");
}
TEST_CASE("cli: negative resistance or compliance", "[cli][errors]") {
  require_one_line_error(run("global --set network.segments.upstream.resistance_mmHg_s_per_mL=-0.1"),
                         "resistance_mmHg_s_per_mL");
  require_one_line_error(run("global --set network.segments.downstream.compliance_mL_per_mmHg=-1"),
                         "compliance_mL_per_mmHg");
}
TEST_CASE("cli: non-numeric value and NaN", "[cli][errors]") {
  require_one_line_error(run("global --set heart.rate_bpm=fast"), "heart.rate_bpm: expected a number");
  require_one_line_error(run("global --set heart.rate_bpm=nan"), "must be finite");
  require_one_line_error(run("global --surrogate 1,2,x,4"), "--surrogate");
}
TEST_CASE("cli: missing or unreadable config file", "[cli][errors]") {
  require_one_line_error(run("global --config /nonexistent/x.toml"), "/nonexistent/x.toml");
  const auto dir = std::filesystem::temp_directory_path().string();
  require_one_line_error(run("global --config " + dir), "not a regular file");
}
TEST_CASE("cli: malformed CSV waveform", "[cli][errors]") {
  const std::string csv = tmp_file("bad.csv", "t_s,Q_mL_per_s\n0,0\n0.5,abc\n1,0\n");
  require_one_line_error(run("global --set heart.waveform_csv=" + csv), "bad.csv:3");
  const std::string back = tmp_file("back.csv", "0,0\n0.5,10\n0.4,0\n");
  require_one_line_error(run("global --set heart.waveform_csv=" + back), "time must increase");
}
TEST_CASE("cli: a network with a dangling segment", "[cli][errors]") {
  const std::string cfg = tmp_file("dangling.toml",
                                   "[network.segments.a]\nfrom = \"heart\"\nto = \"venous\"\n"
                                   "resistance_mmHg_s_per_mL = 1\ncompliance_mL_per_mmHg = 0.1\n"
                                   "[network.segments.stub]\nfrom = \"heart\"\nto = \"nowhere\"\n"
                                   "resistance_mmHg_s_per_mL = 1\ncompliance_mL_per_mmHg = 0.1\n");
  require_one_line_error(run("global --config " + cfg), "'nowhere' is a dead end");
}
TEST_CASE("cli: no partial waveform file on failure", "[cli][errors]") {
  const auto out = std::filesystem::temp_directory_path() / "vasotone_cli_test" / "never.csv";
  std::filesystem::remove(out);
  const Run r = run("global --set integration.max_beats=1 --set integration.periodic_acceleration=none --waveform " +
                    out.string());
  INFO(r.out);
  REQUIRE(r.status == 1);  // a solver failure, not an input error
  REQUIRE(!std::filesystem::exists(out));
}
TEST_CASE("cli: global --json prints the documented keys", "[cli]") {
  const Run r = run("global --json");
  REQUIRE(r.status == 0);
  for (const char* key : {"tawss_Pa", "p_mean_mmHg", "p_min_mmHg", "p_max_mmHg", "q_mean_mL_per_s", "r_mean_mm",
                          "r_min_mm", "r_max_mm", "beats_to_periodic"})
    REQUIRE(r.out.find(std::string("\"") + key + "\"") != std::string::npos);
}
TEST_CASE("cli: an integration.periodic_tolerance the integrator cannot reach is refused up front", "[cli][errors]") {
  // Below the beat map's round-off (measured 4e-16 .. 1.4e-14 with backward Euler, 1e3 .. 1e6 steps per beat).
  require_one_line_error(run("global --set integration.method=backward-euler --set integration.periodic_tolerance=1e-13"),
                         "integration.periodic_tolerance");
  require_one_line_error(run("global --set integration.method=sdirk3 --set integration.periodic_tolerance=1e-13"),
                         ">= 1e-12");
  // CVODE at the default absolute tolerance (1e-6 mmHg): 1e-9 with relative_tolerance 1e-10 used to run 200
  // beats and fail (exit 1, cycle-to-cycle change stalled at 1.2e-7); now exit 2 naming the reachable range.
  const Run atol = run("global --set integration.periodic_tolerance=1e-9 --set integration.relative_tolerance=1e-10");
  require_one_line_error(atol, "integration.periodic_tolerance (1e-09)");
  CHECK(atol.out.find("absolute_tolerance_mmHg") != std::string::npos);
  CHECK(atol.out.find("1e-08 .. 0.1") != std::string::npos);
  // The edges of the reachable ranges run and reach them.
  CHECK(run("global --set integration.periodic_tolerance=1e-8 --set integration.relative_tolerance=1e-10").status == 0);
  CHECK(run("global --set integration.method=sdirk3 --set integration.periodic_tolerance=1e-12").status == 0);
  CHECK(run("global --set integration.periodic_tolerance=1e-12 --set integration.relative_tolerance=1e-12 "
            "--set integration.absolute_tolerance_mmHg=1e-10").status == 0);
}
