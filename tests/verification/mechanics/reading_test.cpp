// The two convention switches of the wall laws (docs/model.md section 4) are what they claim to be, on the FE
// cross-section itself (a coarse mesh, the CLI's sweep):
//   mechanics.elastin_energy = "c10" (W = mu (Ibar1 - 3)) equals "half" with twice the shear modulus;
//   mechanics.lumen_load = "unit_thickness" equals "current_thickness" with every modulus times lambda_z;
// and the literal preset reproduces the numbers vasotone gave before the default changed.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

#include <unistd.h>

#include "tests/support/run_cli.h"

namespace {
const std::string kCoarse =
    " --set geometry.mesh_circumferential=32 --set geometry.mesh_radial_media=4 --set geometry.mesh_radial_adventitia=2"
    " --set sweep.steps=8 --set sweep.grading=4";

std::vector<double> areas(const std::string& args) {
  const vasotone_test::CliResult r = vasotone_test::run_vasotone("local sweep --lambda-a 0.75" + kCoarse + args + " --json");
  REQUIRE(r.status == 0);
  REQUIRE(nlohmann::json::accept(r.out));
  return nlohmann::json::parse(r.out).at("area_cm2").get<std::vector<double>>();
}

double max_rel_diff(const std::vector<double>& a, const std::vector<double>& b) {
  REQUIRE(a.size() == b.size());
  double d = 0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::fabs(a[k] - b[k]) / std::fabs(b[k]));
  return d;
}

// Every modulus of both layers times f (the SMC only in the media), as --set arguments.
std::string moduli_times(double f) {
  const struct {
    const char* key;
    double value;
  } media[] = {{"elastin_shear_modulus_kPa", 10}, {"collagen_k1_kPa", 10}, {"bulk_modulus_MPa", 100},
               {"smc_stiffness_kPa", 100}, {"smc_max_stress_kPa", 35}};
  std::string s;
  for (const auto& k : media) {
    s += " --set media." + std::string(k.key) + "=" + std::to_string(k.value * f);
    if (std::string(k.key).rfind("smc", 0) != 0)
      s += " --set adventitia." + std::string(k.key) + "=" + std::to_string(k.value * f);
  }
  return s;
}
}  // namespace

TEST_CASE("wall reading: the C10 elastin energy is the printed one with 2 mu", "[mechanics][reading]") {
  const auto c10 = areas(" --set mechanics.elastin_energy=c10 --set mechanics.lumen_load=current_thickness");
  const auto half = areas(" --set mechanics.elastin_energy=half --set mechanics.lumen_load=current_thickness" +
                          std::string(" --set media.elastin_shear_modulus_kPa=20 --set adventitia.elastin_shear_modulus_kPa=20"));
  const auto literal = areas(" --set mechanics.elastin_energy=half --set mechanics.lumen_load=current_thickness");
  CHECK(max_rel_diff(c10, half) < 1e-6);
  CHECK(max_rel_diff(c10, literal) > 1e-2);  // and it does change the wall
}

TEST_CASE("wall reading: the load per unit current length is the printed load with every modulus x lambda_z",
          "[mechanics][reading]") {
  const auto unit = areas(" --set mechanics.elastin_energy=half --set mechanics.lumen_load=unit_thickness");
  const auto scaled = areas(" --set mechanics.elastin_energy=half --set mechanics.lumen_load=current_thickness" + moduli_times(1.3));
  const auto literal = areas(" --set mechanics.elastin_energy=half --set mechanics.lumen_load=current_thickness");
  CHECK(max_rel_diff(unit, scaled) < 1e-6);
  CHECK(max_rel_diff(unit, literal) > 1e-2);
}

TEST_CASE("literal preset: the earlier basal TAWSS with the paper's sweep and Eq. 27", "[mechanics][reading][cli]") {
  // tau_b = 1.2524 Pa was vasotone's answer before the default reading changed (commit ff37914, docs/results.md).
  const std::string preset = std::string(VASOTONE_SOURCE_DIR) + "/pipelines/presets/literal.toml";
  const vasotone_test::CliResult r = vasotone_test::run_vasotone(
      "run " + std::string(VASOTONE_SOURCE_DIR) + "/pipelines/scenarios/basal.toml --full --config " + preset +
      " --set sweep.max_pressure_mmHg=250 --set sweep.steps=10 --set sweep.grading=1 --set surrogate.law=eq27"
      " --out /tmp/vasotone_reading_test_" + std::to_string(::getpid()) + " --json");
  REQUIRE(r.status == 0);
  REQUIRE(nlohmann::json::accept(r.out));
  const double tau_b = nlohmann::json::parse(r.out).at("tau_b_Pa").get<double>();
  // 5e-6: the periodic solve's physical beat is, since 2026-12-19, the preliminary beat that passed the
  // periodicity test (1e-5), which moved this number by 3e-6 (1.2524356).
  CHECK(tau_b == Approx(1.2524319).epsilon(5e-6));
}
