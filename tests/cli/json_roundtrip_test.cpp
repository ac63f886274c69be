// Every double that `--json` prints parses back to the same bits (issue 16, "a JSON round-trip test"): the
// output of `run pipelines/scenarios/basal.toml --json` against the values in its results.h5, and the output
// of `global --json` against the same periodic solve recomputed through the library. The JSON is parsed by
// nlohmann-json (strtod-exact), and every number of the output is checked: a number the test has no
// reference for fails the test (only wall-clock seconds are exempt).
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/h5.h"
#include "common/parameters.h"
#include "common/units.h"
#include "runtime/global/inflow.h"
#include "runtime/global/network.h"
#include "runtime/global/periodic.h"
#include "tests/support/run_cli.h"

using namespace vasotone;
using nlohmann::json;

namespace {

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// Every number of j with its JSON pointer ("/steps/0/tawss_Pa").
void numbers(const json& j, const std::string& path, std::map<std::string, double>& out) {
  if (j.is_number()) {
    out[path] = j.get<double>();
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) numbers(it.value(), path + "/" + it.key(), out);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) numbers(j[i], path + "/" + std::to_string(i), out);
  }
}

// Each printed number against its reference, bit for bit; numbers without a reference fail unless exempt.
void require_round_trip(const std::map<std::string, double>& printed, const std::map<std::string, double>& expected,
                        const std::vector<std::string>& exempt) {
  int checked = 0;
  for (const auto& [path, x] : printed) {
    bool skip = false;
    for (const auto& e : exempt) skip = skip || path == e;
    if (skip) continue;
    INFO(path);
    const auto it = expected.find(path);
    REQUIRE(it != expected.end());  // every number has a reference
    char buf[96];
    std::snprintf(buf, sizeof buf, "printed %.17g, reference %.17g", x, it->second);
    INFO(buf);
    CHECK(bits(x) == bits(it->second));
    ++checked;
  }
  INFO("numbers checked: " << checked);
  CHECK(checked >= 10);
}

std::vector<double> read_vector(const h5::File& file, const std::string& path) {
  const h5::Dataset ds = file.open(path);
  REQUIRE(ds.dims().size() == 1);
  return ds.read<double>();
}

}  // namespace

TEST_CASE("run --json: every number parses back to the bits of results.h5 (basal study)", "[cli][json]") {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("vasotone_json_roundtrip_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  const vasotone_test::CliResult r = vasotone_test::run_vasotone(
      "run " + std::string(VASOTONE_SOURCE_DIR) + "/pipelines/scenarios/basal.toml --json --out " + out.string());
  INFO(r.err);
  REQUIRE(r.status == 0);
  std::map<std::string, double> printed;
  numbers(json::parse(r.out), "", printed);

  const h5::File f = h5::File::open((out / "results.h5").string(), h5::File::Mode::read, {});
  std::map<std::string, double> expected;
  expected["/tau_b_Pa"] = f.attribute_double("tau_b_Pa");
  const char* step_keys[] = {"t_min", "heart_rate_bpm", "iterations"};
  const char* segment_keys[] = {"p_mean_mmHg",          "pulse_pressure_mmHg", "tawss_Pa",
                                "r_mean_mm",            "r_unloaded_mm",       "no_endothelial_ratio",
                                "no_media_mean_ratio",  "ros_media_mean_ratio", "lambda_a_media_mean",
                                "R_mmHg_s_per_mL",      "C_mL_per_mmHg"};
  std::map<std::string, std::vector<double>> columns;
  for (const char* k : step_keys) columns[k] = read_vector(f, std::string("/slow/") + k);
  for (const char* k : segment_keys) columns[k] = read_vector(f, std::string("/slow/active/") + k);
  for (const auto& [k, v] : columns)
    for (std::size_t s = 0; s < v.size(); ++s) expected["/steps/" + std::to_string(s) + "/" + k] = v[s];
  require_round_trip(printed, expected, {});
  std::filesystem::remove_all(out);
}

TEST_CASE("global --json: every number parses back to the bits of the same solve in the library", "[cli][json]") {
  const vasotone_test::CliResult r = vasotone_test::run_vasotone("global --json");
  INFO(r.err);
  REQUIRE(r.status == 0);
  std::map<std::string, double> printed;
  numbers(json::parse(r.out), "", printed);

  // The command's solve, recomputed: default parameters, Table 4's basal Eq. 27 row on every active segment.
  const Parameters p;
  Network net(p);
  const Surrogate law = Surrogate::table4_basal();
  for (int s : net.active_segments()) net.set_surrogate(s, law);
  const auto inflow = make_inflow(p);
  const PeriodicSolution sol = solve_periodic(net, *inflow, p.integration);
  std::map<std::string, double> expected;
  const auto segment = [&](const std::string& prefix, const SegmentSummary& m, bool active) {
    if (active) {
      expected[prefix + "tawss_Pa"] = m.tawss;
      expected[prefix + "r_mean_mm"] = m.r_mean / units::mm;
      expected[prefix + "r_min_mm"] = m.r_min / units::mm;
      expected[prefix + "r_max_mm"] = m.r_max / units::mm;
    }
    expected[prefix + "p_mean_mmHg"] = m.p_mean / units::mmHg;
    expected[prefix + "p_min_mmHg"] = m.p_min / units::mmHg;
    expected[prefix + "p_max_mmHg"] = m.p_max / units::mmHg;
    expected[prefix + "pulse_pressure_mmHg"] = (m.p_max - m.p_min) / units::mmHg;
    expected[prefix + "q_mean_mL_per_s"] = m.q_mean / units::mL_per_s;
    expected[prefix + "R_mean_mmHg_s_per_mL"] = m.R_mean / units::mmHg_s_per_mL;
    expected[prefix + "C_mean_mL_per_mmHg"] = m.C_mean / units::mL_per_mmHg;
  };
  const std::vector<int> active = net.active_segments();
  REQUIRE(!active.empty());
  segment("/", sol.segments[active.front()], true);
  for (std::size_t s = 0; s < net.segment_names().size(); ++s) {
    const bool is_active = std::find(active.begin(), active.end(), static_cast<int>(s)) != active.end();
    segment("/segments/" + net.segment_names()[s] + "/", sol.segments[s], is_active);
  }
  expected["/beats_to_periodic"] = sol.beats_to_periodic;
  expected["/periodic_change"] = sol.periodic_change;
  expected["/physical_beats"] = p.integration.physical_beats;
  expected["/heart_rate_bpm"] = 60.0 / sol.period;
  expected["/steps"] = static_cast<double>(sol.steps);
  expected["/surrogate/a_cm2"] = law.coefficients.a / units::cm2;
  expected["/surrogate/b"] = law.coefficients.b;
  expected["/surrogate/c_mmHg"] = law.coefficients.c / units::mmHg;
  expected["/surrogate/d_cm2"] = law.coefficients.d / units::cm2;
  require_round_trip(printed, expected, {"/seconds"});
}
