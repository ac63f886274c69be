// The calibration data and spec readers (offline/calibration): units, curve grouping, and every bad-data
// case naming the file and the line.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "common/config.h"
#include "common/errors.h"
#include "common/units.h"
#include "offline/calibration/calibration.h"
#include "offline/calibration/calibration_data.h"
#include "offline/calibration/calibration_spec.h"

using namespace vasotone;
using namespace vasotone::offline;

namespace {
std::string error_of(const std::string& text) {
  try {
    parse_calibration_csv(text, "d.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("calibration data: units, curves by lambda_a, weights", "[calibration]") {
  const CalibrationData d = parse_calibration_csv(
      "# comment\npressure_kPa,area_mm2,lambda_a,weight\n0,50,0.75,1\n10,80,0.75,2\n\n0,60,1.0,1\n5,70,1,1\n", "d.csv");
  REQUIRE(d.curves.size() == 2);
  REQUIRE(d.observable == Observable::Area);
  REQUIRE(d.num_points() == 4);
  CHECK(d.curves[0].lambda_a == 0.75);
  CHECK(d.curves[1].id == "1.0");  // "1" on line 7 joins the curve of "1.0"
  CHECK(d.curves[1].points.size() == 2);
  CHECK(d.curves[0].points[1].pressure == Approx(10e3));
  CHECK(d.curves[0].points[1].value == Approx(80e-6));
  CHECK(d.curves[0].points[1].weight == 2.0);
  CHECK(d.curves[0].points[1].line == 4);
  CHECK(d.last_line == 7);
}

TEST_CASE("calibration data: radius and a curve id column", "[calibration]") {
  const CalibrationData d =
      parse_calibration_csv("curve,pressure_mmHg,radius_mm\na,0,5\nb,0,4\na,100,6\nb,100,5\n", "d.csv");
  REQUIRE(d.observable == Observable::Radius);
  REQUIRE(d.curves.size() == 2);
  CHECK(std::isnan(d.curves[0].lambda_a));
  CHECK(d.curves[0].points[1].pressure == Approx(100 * units::mmHg));
  CHECK(d.curves[0].points[1].value == Approx(6e-3));
}

TEST_CASE("calibration data: bad data names the file and the line", "[calibration][errors]") {
  // non-monotone pressure
  CHECK_THAT(error_of("pressure_mmHg,area_cm2,lambda_a\n0,1,0.75\n50,1.2,0.75\n40,1.3,0.75\n"),
             Catch::Contains("d.csv:4") && Catch::Contains("does not increase"));
  CHECK_THAT(error_of("pressure_mmHg,area_cm2,lambda_a\n0,1,0.75\n0,1.2,0.75\n"), Catch::Contains("d.csv:3"));
  // missing units
  CHECK_THAT(error_of("pressure,area_cm2\n0,1\n"), Catch::Contains("d.csv:1") && Catch::Contains("'pressure' has no known unit"));
  CHECK_THAT(error_of("pressure_mmHg,area\n0,1\n"), Catch::Contains("d.csv:1") && Catch::Contains("'area' has no known unit"));
  CHECK_THAT(error_of("pressure_psi,area_cm2\n0,1\n"), Catch::Contains("d.csv:1") && Catch::Contains("pressure_psi"));
  CHECK_THAT(error_of("pressure_mmHg,lambda_a\n0,1\n"), Catch::Contains("no area or radius column"));
  // NaN and other non-numbers
  CHECK_THAT(error_of("pressure_mmHg,area_cm2\n0,1\n25,nan\n"),
             Catch::Contains("d.csv:3") && Catch::Contains("area_cm2 is not a finite number"));
  CHECK_THAT(error_of("pressure_mmHg,area_cm2\nNaN,1\n"), Catch::Contains("d.csv:2") && Catch::Contains("pressure_mmHg"));
  CHECK_THAT(error_of("pressure_mmHg,area_cm2\n0,1\n25,1.2x\n"), Catch::Contains("d.csv:3") && Catch::Contains("not a number"));
  CHECK_THAT(error_of("pressure_mmHg,area_cm2\n0,1\n25\n"), Catch::Contains("d.csv:3") && Catch::Contains("fields"));
  CHECK_THAT(error_of("pressure_mmHg,area_cm2\n0,-1\n"), Catch::Contains("d.csv:2") && Catch::Contains("must be > 0"));
  CHECK_THAT(error_of("pressure_mmHg,area_cm2,weight\n0,1,0\n"), Catch::Contains("d.csv:2") && Catch::Contains("weight"));
  CHECK_THAT(error_of("# nothing\n"), Catch::Contains("no header"));
  CHECK_THAT(error_of("pressure_mmHg,area_cm2\n"), Catch::Contains("no data points"));
  CHECK_THAT(error_of("curve,pressure_mmHg,area_cm2,lambda_a\na,0,1,0.75\na,10,1.1,1.0\n"),
             Catch::Contains("d.csv:3") && Catch::Contains("differs"));
}

TEST_CASE("calibration: fewer points than parameters names the file and the line", "[calibration][errors]") {
  const CalibrationData d = parse_calibration_csv("pressure_mmHg,area_cm2,lambda_a\n0,0.5,0.75\n100,1.5,0.75\n", "d.csv");
  const CalibrationSpec s = parse_calibration_spec(R"(data = "d.csv"
[[parameter]]
keys = ["media.elastin_shear_modulus_kPa"]
lower = 5
upper = 40
[[parameter]]
keys = ["media.collagen_k1_kPa"]
lower = 5
upper = 40
[[parameter]]
keys = ["media.collagen_k2"]
lower = 1
upper = 5
)",
                                                   "s.toml");
  const Parameters p = load_parameters("", {});
  try {
    CalibrationProblem pb(p, s, d);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("d.csv:3") && Catch::Contains("2 data points for 3 free parameters"));
  }
}

TEST_CASE("calibration spec: errors name the key", "[calibration][errors]") {
  auto err = [](const std::string& t) {
    try {
      parse_calibration_spec(t, "s.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(err("[[parameter]]\nkeys=[\"media.collagen_k2\"]\nlower=1\nupper=2\n"), Catch::Contains("data is missing"));
  CHECK_THAT(err("data=\"d.csv\"\n"), Catch::Contains("no [[parameter]]"));
  CHECK_THAT(err("data=\"d.csv\"\n[[parameter]]\nkeys=[\"media.collagen_k2\"]\nlower=2\nupper=1\n"),
             Catch::Contains("lower must be < upper"));
  CHECK_THAT(err("data=\"d.csv\"\n[[parameter]]\nkeys=[\"media.collagen_k2\"]\nupper=1\n"), Catch::Contains("bounds"));
  CHECK_THAT(err("data=\"d.csv\"\ncolour=1\n"), Catch::Contains("colour"));
  CHECK_THAT(err("data=\"d.csv\"\n[[parameter]]\nkeys=[\"media.collagen_k2\"]\nlower=1\nupper=2\n[[parameter]]\n"
                 "keys=[\"media.collagen_k2\"]\nlower=1\nupper=2\n"),
             Catch::Contains("more than one parameter"));
  // a relative data path is resolved against the spec's folder
  const CalibrationSpec s =
      parse_calibration_spec("data=\"d.csv\"\n[[parameter]]\nkeys=\"media.collagen_k2\"\nlower=1\nupper=4\n", "/x/y/s.toml");
  CHECK(s.data_path == "/x/y/d.csv");
  CHECK(s.parameters[0].log_scale);
  // keys that are not real-valued, or unknown, when the problem is set up
  const Parameters p = load_parameters("", {});
  const CalibrationData d = parse_calibration_csv("pressure_mmHg,area_cm2,lambda_a\n0,0.5,0.75\n100,1.5,0.75\n", "d.csv");
  for (const std::string& key : {std::string("geometry.mesh_refinement"), std::string("media.colour"),
                                 std::string("media.smc")}) {
    const CalibrationSpec b = parse_calibration_spec("data=\"d.csv\"\n[[parameter]]\nkeys=\"" + key + "\"\nlower=1\nupper=4\n", "s.toml");
    CHECK_THROWS_AS(CalibrationProblem(p, b, d), InputError);
  }
}
