// `vasotone calibrate` through the real executable: every bad-data case exits 2 with one line naming the
// file and the line; --evaluate on a coarse mesh reports per-point residuals, and its fit.toml works as --config.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/run_cli.h"
#include "support/json_values.h"

namespace {
using Run = vasotone_test::CliResult;
const std::filesystem::path dir = std::filesystem::temp_directory_path() / "vasotone_calibrate_cli_test";

std::string write(const std::string& name, const std::string& text) {
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name) << text;
  return (dir / name).string();
}
// A spec with one free parameter (two with `two`) on the data file `csv` (in the same folder).
std::string spec(const std::string& csv, bool two = false) {
  std::string t = "data = \"" + csv +
                  "\"\nset = [\"geometry.mesh_circumferential=32\", \"geometry.mesh_radial_media=4\", "
                  "\"geometry.mesh_radial_adventitia=2\", \"sweep.steps=4\"]\n"
                  "[[parameter]]\nname = \"elastin\"\nkeys = [\"media.elastin_shear_modulus_kPa\", "
                  "\"adventitia.elastin_shear_modulus_kPa\"]\nfactor = true\nlower = 0.5\nupper = 4\n";
  if (two) t += "[[parameter]]\nname = \"k2\"\nkeys = \"media.collagen_k2\"\nlower = 1\nupper = 5\n";
  return write(csv + ".toml", t);
}
void require_one_line_error(const Run& r, const std::string& needle) {
  INFO(r.out);
  REQUIRE(r.status == 2);
  REQUIRE(r.out.find(needle) != std::string::npos);
  REQUIRE(std::count(r.out.begin(), r.out.end(), '\n') == 1);
}
Run run(const std::string& args) { return vasotone_test::run_vasotone(args, vasotone_test::Stderr::IntoStdout); }
}  // namespace

TEST_CASE("calibrate cli: bad data exits 2 naming the file and the line", "[calibration][cli][errors]") {
  write("mono.csv", "pressure_mmHg,area_cm2,lambda_a\n0,0.5,0.75\n50,0.8,0.75\n25,0.9,0.75\n");
  require_one_line_error(run("calibrate " + spec("mono.csv")), "mono.csv:4: pressure 25 does not increase");
  write("units.csv", "pressure,area_cm2,lambda_a\n0,0.5,0.75\n");
  require_one_line_error(run("calibrate " + spec("units.csv")), "units.csv:1: column 'pressure' has no known unit");
  write("units2.csv", "pressure_mmHg,area_inch2,lambda_a\n0,0.5,0.75\n");
  require_one_line_error(run("calibrate " + spec("units2.csv")), "units2.csv:1: column 'area_inch2' has no known unit");
  write("nan.csv", "pressure_mmHg,area_cm2,lambda_a\n0,0.5,0.75\n50,nan,0.75\n");
  require_one_line_error(run("calibrate " + spec("nan.csv")), "nan.csv:3: area_cm2 is not a finite number");
  write("few.csv", "pressure_mmHg,area_cm2,lambda_a\n100,0.5,0.75\n");
  require_one_line_error(run("calibrate " + spec("few.csv", true)), "few.csv:2: 1 data points for 2 free parameters");
  write("tone.csv", "pressure_mmHg,area_cm2\n0,0.5\n100,1.0\n");
  require_one_line_error(run("calibrate " + spec("tone.csv")), "tone.csv:2: curve 'all' has no tone state");
  require_one_line_error(run("calibrate " + write("bad.toml", "data = \"x.csv\"\n[[parameter]]\nkeys = \"media.collagen_k2\"\n")),
                         "lower and upper bounds are required");
  require_one_line_error(run("calibrate " + spec("mono.csv") + " --start colour=1"), "no free parameter 'colour'");
}

TEST_CASE("calibrate cli: --evaluate reports the residuals and writes a usable --config fragment",
          "[calibration][cli]") {
  write("ok.csv", "# two curves, one of them by tone state\ncurve,pressure_mmHg,area_cm2\nbasal,0,0.6\nbasal,100,1.5\n"
                  "basal,200,1.9\npassive,0,0.8\npassive,200,2.3\n");
  const std::string s =
      write("ok.toml", "data = \"ok.csv\"\nset = [\"geometry.mesh_circumferential=32\", \"geometry.mesh_radial_media=4\", "
                       "\"geometry.mesh_radial_adventitia=2\", \"sweep.steps=4\", \"media.elastin_shear_modulus_kPa=10\", "
                       "\"adventitia.elastin_shear_modulus_kPa=10\"]\n"
                       "[[parameter]]\nname = \"elastin\"\nkeys = [\"media.elastin_shear_modulus_kPa\", "
                       "\"adventitia.elastin_shear_modulus_kPa\"]\nfactor = true\nlower = 0.5\nupper = 4\n"
                       "[curves.basal]\ntone = \"basal\"\n[curves.passive]\nlambda_a = 1.0\n");
  const std::string out = (dir / "ok_out").string();
  const Run r = vasotone_test::run_vasotone("calibrate " + s + " --evaluate --start elastin=2.5 --out " + out + " --json");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(!vasotone_test::json_values(r.out, "rms_percent").empty());
  CHECK(vasotone_test::has_value(r.out, "line", "7"));  // the point of line 7 (passive, 200 mmHg)
  CHECK(std::filesystem::exists(std::filesystem::path(out) / "residuals.csv"));
  // fit.toml as --config: elastin x 2.5 of the spec's 10 kPa
  const Run p = vasotone_test::run_vasotone("params --config " + out + "/fit.toml --json");
  REQUIRE(p.status == 0);
  CHECK(vasotone_test::has_value(p.out, "elastin_shear_modulus_kPa", "25"));
  CHECK(vasotone_test::has_value(p.out, "mesh_circumferential", "32"));
}
