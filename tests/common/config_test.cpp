// Config loading: every class of mistake is an InputError naming the key; good input lands in SI.
#include <catch2/catch.hpp>


#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/config.h"
#include "common/errors.h"
#include "common/substeps.h"
#include "common/units.h"
#include "support/json_values.h"

using namespace vasotone;

namespace {
std::string error_of(const std::string& toml) {
  Parameters p;
  try {
    apply_toml_text(p, toml, "test.toml");
    validate(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
std::string error_of_set(const std::string& set) {
  Parameters p;
  try {
    apply_override(p, set);
    validate(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("config: values are converted to SI once", "[config]") {
  Parameters p;
  apply_toml_text(p, "[blood]\nviscosity_mPa_s = 3.5\n[heart]\nrate_bpm = 120\n[sweep]\nmax_pressure_mmHg = 200\n", "t");
  REQUIRE(p.blood.viscosity == Approx(3.5e-3));
  REQUIRE(p.heart.rate == Approx(2.0));
  REQUIRE(p.sweep.max_pressure == Approx(200 * 133.322387415));
  apply_override(p, "network.segments.upstream.resistance_mmHg_s_per_mL=0.2");
  REQUIRE(p.network.segments.at("upstream").resistance == Approx(0.2 * 133.322387415e6));
  apply_override(p, "integration.method=backward-euler");
  REQUIRE(p.integration.method == IntegrationMethod::BackwardEuler);
}

TEST_CASE("config: each class of mistake names the key", "[config][errors]") {
  CHECK_THAT(error_of("[media]\nfoo = 1\n"), Catch::Contains("media.foo") && Catch::Contains("unknown key"));
  CHECK_THAT(error_of("[nosuch]\nx = 1\n"), Catch::Contains("unknown section [nosuch]"));
  CHECK_THAT(error_of("[blood]\nviscosity_mPa_s = \"thick\"\n"), Catch::Contains("blood.viscosity_mPa_s") && Catch::Contains("number"));
  CHECK_THAT(error_of("[blood]\nviscosity_mPa_s = nan\n"), Catch::Contains("finite"));
  CHECK_THAT(error_of("[blood]\nviscosity_mPa_s = inf\n"), Catch::Contains("finite"));
  CHECK_THAT(error_of("[blood]\nviscosity_mPa_s = -1\n"), Catch::Contains("> 0"));
  CHECK_THAT(error_of("[sweep]\nsteps = 2.5\n"), Catch::Contains("sweep.steps") && Catch::Contains("integer"));
  CHECK_THAT(error_of("[integration]\nmethod = \"rk4\"\n"), Catch::Contains("integration.method") && Catch::Contains("one of"));
  CHECK_THAT(error_of("[blood\nviscosity_mPa_s = 1\n"), Catch::Contains("test.toml:1") && Catch::Contains("parse error"));
  CHECK_THAT(error_of("[network.segments.a]\nfrom = \"heart\"\nto = \"venous\"\nresistance_mmHg_s_per_mL = -1\n"),
             Catch::Contains("network.segments.a.resistance_mmHg_s_per_mL"));
  CHECK_THAT(error_of("[network.segments.a]\nfrom = \"heart\"\nto = \"x\"\nresistance_mmHg_s_per_mL = 1\n"
                      "compliance_mL_per_mmHg = 1\n[network.segments.b]\nfrom = \"heart\"\nto = \"venous\"\n"
                      "resistance_mmHg_s_per_mL = 1\n"),
             Catch::Contains("'x' is a dead end"));
  CHECK_THAT(error_of("[tone]\nlambda_basal = 2\n"), Catch::Contains("lambda_min < lambda_basal < lambda_max"));
  CHECK_THAT(error_of("[integration]\nperiodic_tolerance = 1e-7\n"),
             Catch::Contains("integration.periodic_tolerance (1e-07)") &&
                 Catch::Contains("integration.relative_tolerance (1e-06)"));
  CHECK(error_of("[integration]\nperiodic_tolerance = 1e-7\nrelative_tolerance = 1e-8\n").empty());
  CHECK(error_of("[integration]\nmethod = \"sdirk3\"\nperiodic_tolerance = 1e-9\n").empty());
  // Radau IIA integrates the element engine of a network file only; a TOML network refuses it (exit 2).
  CHECK_THAT(error_of("[integration]\nmethod = \"radau-iia\"\n"), Catch::Contains("runs only on a network file"));
  CHECK_THAT(error_of_set("media.elastin_shear_modulus_kPa"), Catch::Contains("section.key=value"));
  CHECK_THAT(error_of_set("media.elastin_shear_modulus_kPa=abc"), Catch::Contains("number"));
  CHECK_THAT(error_of_set("nosuch.key=1"), Catch::Contains("unknown section"));
  CHECK_THAT(error_of_set("network.segments.upstream.nokey=1"), Catch::Contains("unknown key 'nokey'"));
}

TEST_CASE("config: an inconsistent combination of keys names the file and the keys", "[config][errors]") {
  const std::string path = "/tmp/vasotone_config_test_schedule.toml";
  {
    std::ofstream out(path);
    out << "[scenario]\nheart_rate_times_min = [0, 5]\nheart_rate_bpm = [60]\n";
  }
  REQUIRE_THROWS_WITH(load_parameters(path, {}), Catch::Contains(path + ": scenario.heart_rate_times_min") &&
                                                     Catch::Contains("same length"));
  std::remove(path.c_str());
}

TEST_CASE("config: a missing config file is an error naming it", "[config][errors]") {
  REQUIRE_THROWS_WITH(load_parameters("/nonexistent/vasotone.toml", {}), Catch::Contains("/nonexistent/vasotone.toml"));
}

TEST_CASE("docs/parameters.md is the generated key reference", "[config][docs]") {
  std::ifstream in(std::string(VASOTONE_SOURCE_DIR) + "/docs/parameters.md");
  REQUIRE(in.good());
  std::stringstream buf;
  buf << in.rdbuf();
  REQUIRE(buf.str() == parameters_markdown());  // regenerate with: vasotone params --markdown > docs/parameters.md
}

TEST_CASE("params: derived values and the effective set round-trip through JSON", "[config]") {
  Parameters p;
  const std::string j = parameters_to_json(p).dump(0);
  // Parsed back, each derived value is the same double (doubles are printed to round-trip, common/json.cpp).
  const auto ros = vasotone_test::json_values(j, "ros_basal_concentration_nM");
  REQUIRE(ros.size() == 1);
  CHECK(ros[0].get<double>() == 1.9975);
  const auto slope = vasotone_test::json_values(j, "endothelial_slope_nM_per_s_per_Pa");
  REQUIRE(slope.size() == 1);
  CHECK(slope[0].get<double>() == 75.0 * 90.0 / (5.5 + 90.0));
}

// An active segment without length_cm takes its own artery's geometry.length_cm, whatever order the inputs came in
// (probe 2026-12-25, D4: `--set geometry.length_cm=10` after the default network had no effect).
TEST_CASE("config: an active segment's length defaults to its artery's geometry.length_cm", "[config]") {
  const auto length_cm = [](const std::vector<std::string>& configs, const std::vector<std::string>& sets) {
    return load_parameters(configs, sets).network.segments.at("active").length / units::cm;
  };
  CHECK(length_cm({}, {}) == Approx(30).epsilon(1e-15));
  CHECK(length_cm({}, {"geometry.length_cm=10"}) == Approx(10).epsilon(1e-15));
  CHECK(length_cm({}, {"network.segments.active.geometry.length_cm=12"}) == Approx(12).epsilon(1e-15));
  CHECK(length_cm({}, {"geometry.length_cm=10", "network.segments.active.length_cm=20"}) == Approx(20).epsilon(1e-15));
  const std::string carotid = std::string(VASOTONE_SOURCE_DIR) + "/pipelines/arteries/common-carotid.toml";
  CHECK(length_cm({}, {"network.segments.active.local=\"" + carotid + "\""}) == Approx(10).epsilon(1e-15));
  // A preset's [geometry] applied before the file that lists the segments.
  const std::string preset = "/tmp/vasotone_config_test_length_preset.toml",
                    network = "/tmp/vasotone_config_test_length_network.toml";
  std::ofstream(preset) << "[geometry]\nlength_cm = 7\n";
  std::ofstream(network) << "[network.segments.a]\nfrom = \"heart\"\nto = \"j\"\nresistance_mmHg_s_per_mL = 0.1\n"
                            "compliance_mL_per_mmHg = 0.5\n[network.segments.active]\nfrom = \"j\"\nto = \"venous\"\n"
                            "active = true\n";
  CHECK(length_cm({preset, network}, {}) == Approx(7).epsilon(1e-15));
  std::remove(preset.c_str());
  std::remove(network.c_str());
}

// Probe 2026-12-25, D1: a tiny chemistry substep overflowed the int substep count (one 30-s step ran instead).
TEST_CASE("config: the chemistry time steps are bounded, and a substep count beyond 10^8 is refused", "[config]") {
  CHECK_THAT(error_of_set("chemistry.time_step_s=1e-8"), Catch::Contains("chemistry.time_step_s"));
  CHECK_THAT(error_of_set("coupling.reduced_chemistry_time_step_s=1e-8"),
             Catch::Contains("coupling.reduced_chemistry_time_step_s") && Catch::Contains("0.001"));
  CHECK(error_of_set("coupling.reduced_chemistry_time_step_s=0").empty());
  CHECK(error_of_set("chemistry.time_step_s=0.001").empty());
  CHECK(substep_count(60, 30, "x") == 2);
  CHECK(substep_count(60, 7, "x") == 9);
  CHECK(substep_count(1e-12, 30, "x") == 1);
  CHECK_THROWS_WITH(substep_count(1e9, 1e-3, "chemistry (chemistry.time_step_s)"),
                    Catch::Contains("chemistry.time_step_s") && Catch::Contains("10^8"));
}

// Probe 2026-12-25, D5: a segment's own artery given to a command of one wall was silently ignored.
TEST_CASE("config: a segment's own artery is refused by the commands of one wall", "[config][errors]") {
  CHECK_NOTHROW(refuse_segment_arteries(load_parameters("", {"tone.k_lambda=50"}), "tables query"));
  CHECK_THROWS_WITH(
      refuse_segment_arteries(load_parameters("", {"network.segments.active.tone.k_lambda=50"}), "tables query"),
      Catch::Contains("network.segments.active.tone.k_lambda") && Catch::Contains("tables query") &&
          Catch::Contains("without the segment prefix"));
  const std::string carotid = std::string(VASOTONE_SOURCE_DIR) + "/pipelines/arteries/common-carotid.toml";
  CHECK_THROWS_WITH(refuse_segment_arteries(load_parameters("", {"network.segments.active.local=\"" + carotid + "\""}),
                                            "local sweep"),
                    Catch::Contains("network.segments.active.local") && Catch::Contains("local sweep"));
}
