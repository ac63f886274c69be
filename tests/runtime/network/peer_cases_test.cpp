// svZeroDSolver's 22 test cases (../shared/peers/svzerodsolver/README.md, read in place: tests/support/peer_cases.h):
// each input run with the file's own simulation_parameters (generalized-alpha at the file's dt, the peer's steady
// start) and compared with the peer's stored result at every stored row under the peer's rule |y - y_ref| <= 1e-7 (1 +
// |y_ref|); and the pulsatile ones with the default integrator (Radau IIA) within the README's section 7 bounds
// (peak-normalised).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "runtime/network/json_reader.h"
#include "runtime/network/output.h"
#include "runtime/network/simulation.h"
#include "support/peer_cases.h"

using namespace vasotone::network;

namespace {


// The largest |y - y_ref| / (1 + |y_ref|) over every stored row and column, and the row count check.
double max_normalised_error(const std::string& name) {
  NetworkFile f = read_network_file(vasotone_test::peer_case(name));
  f.simulation.method = Method::GeneralizedAlpha;
  const Trajectory t = simulate(*f.model, f.simulation, f.initial);
  const OutputTable table = output_table(*f.model, t, output_options(f.simulation));
  std::ifstream in(vasotone_test::peer_result(name));
  const nlohmann::json ref = nlohmann::json::parse(in);
  const std::size_t rows = ref["name"].size();
  REQUIRE(table.names.size() == rows);
  double worst = 0.0;
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    const nlohmann::json& col = ref[table.columns[c]];
    REQUIRE(col.size() == rows);
    for (std::size_t r = 0; r < rows; ++r) {
      const std::string key = std::to_string(r);
      REQUIRE(ref["name"][key].get<std::string>() == table.names[r]);
      const double b = col[key].get<double>(), a = table.values[r][c];
      worst = std::max(worst, std::abs(a - b) / (1.0 + std::abs(b)));
    }
  }
  std::printf("peer case %-56s rows %5zu  max |y - y_ref| / (1 + |y_ref|) = %.3g\n", name.c_str(), rows, worst);
  return worst;
}

// The default integrator's run of a case against the stored rows: per column, the largest over vessels of
// max_t |y - y_ref| / max_t |y_ref| (the README's section 7 "peak-normalised" error).
std::map<std::string, double> peak_errors(const std::string& name) {
  NetworkFile f = read_network_file(vasotone_test::peer_case(name));
  REQUIRE(f.simulation.method == Method::RadauIIA);
  const Trajectory t = simulate(*f.model, f.simulation, f.initial);
  const OutputTable table = output_table(*f.model, t, output_options(f.simulation));
  std::ifstream in(vasotone_test::peer_result(name));
  const nlohmann::json ref = nlohmann::json::parse(in);
  const std::size_t rows = ref["name"].size();
  REQUIRE(table.names.size() == rows);
  std::map<std::string, double> worst;
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    std::map<std::string, std::pair<double, double>> by_vessel;  // max |a - b|, max |b|
    for (std::size_t r = 0; r < rows; ++r) {
      const double b = ref[table.columns[c]][std::to_string(r)].get<double>(), a = table.values[r][c];
      auto& e = by_vessel[table.names[r]];
      e.first = std::max(e.first, std::abs(a - b));
      e.second = std::max(e.second, std::abs(b));
    }
    for (const auto& [v, e] : by_vessel)
      worst[table.columns[c]] = std::max(worst[table.columns[c]], e.first / e.second);
  }
  for (const auto& [c, e] : worst)
    std::printf("default integrator, %-40s %-13s peak-normalised %.3g\n", name.c_str(), c.c_str(), e);
  return worst;
}

}  // namespace

TEST_CASE("network: svZeroDSolver's pulsatile cases with the default integrator within README section 7's bounds",
          "[network][peer]") {
  auto e = peak_errors("pulsatileFlow_R_RCR");
  CHECK(std::max(e["pressure_in"], e["pressure_out"]) <= 1e-4);
  CHECK(std::max(e["flow_in"], e["flow_out"]) <= 1e-6);
  e = peak_errors("pulsatileFlow_R_coronary");
  CHECK(std::max(e["pressure_in"], e["pressure_out"]) <= 2e-4);
  CHECK(std::max(e["flow_in"], e["flow_out"]) <= 1e-6);
  e = peak_errors("pulsatileFlow_CStenosis_steadyPressure");
  CHECK(e["pressure_in"] <= 1e-3);
  CHECK(e["flow_in"] <= 1e-3);
  CHECK(e["flow_out"] <= 3e-2);
  e = peak_errors("pulsatileFlow_CRL");
  CHECK(e["flow_in"] <= 5e-3);
  CHECK(std::max({e["flow_out"], e["pressure_in"], e["pressure_out"]}) <= 5e-4);
}

TEST_CASE("network: svZeroDSolver's 13 steady cases meet the peer's rule", "[network][peer]") {
  const char* cases[] = {"steadyFlow_R_R",
                         "steadyFlow_R_steadyPressure",
                         "steadyFlow_RC_R",
                         "steadyFlow_RL_R",
                         "steadyFlow_RLC_R",
                         "steadyFlow_stenosis_R",
                         "steadyFlow_R_RCR",
                         "steadyFlow_R_coronary",
                         "steadyFlow_bifurcationR_R1",
                         "steadyFlow_bifurcationR_R1_blockNames",
                         "steadyFlow_bifurcationR_R2",
                         "steadyFlow_confluenceR_R",
                         "steadyFlow_blood_vessel_junction"};
  for (const char* c : cases) {
    INFO(c);
    CHECK(max_normalised_error(c) <= 1e-7);
  }
}

TEST_CASE("network: svZeroDSolver's 9 pulsatile cases meet the peer's rule with generalized-alpha", "[network][peer]") {
  const char* cases[] = {"pulsatileFlow_R_RCR",
                         "pulsatileFlow_R_coronary",
                         "pulsatileFlow_CStenosis_steadyPressure",
                         "pulsatileFlow_CRL",
                         "pulsatileFlow_R_RCR_mean",
                         "pulsatileFlow_R_RCR_mean_variable",
                         "pulsatileFlow_CStenosis_steadyPressure_definedPeriod",
                         "pulsatileFlow_R_coronary_varres",
                         "pulsatileFlow_bifurcationR_RCR_cycle_error"};
  for (const char* c : cases) {
    INFO(c);
    CHECK(max_normalised_error(c) <= 1e-7);
  }
}
