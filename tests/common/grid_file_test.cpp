// Grid files (common/table/table_io.h, parse_grid_toml): the keys that steer the build and the training beyond the
// axes (regulated_step_responses, [training]), their defaults and their refusals.
#include <catch2/catch.hpp>

#include "common/errors.h"
#include "common/table/table_io.h"
#include "common/units.h"

using namespace vasotone;

namespace {
const std::string kAxes = "no_ratio = [0.5, 1.0, 2.0]\nmean_pressure_mmHg = [80, 120]\n";
std::string grid_error_of(const std::string& text) {
  try {
    table::parse_grid_toml(text, "g.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("grid file: without the build and training keys, every step response and the trainer's defaults") {
  const table::GridFile g = table::parse_grid_toml(kAxes, "g.toml");
  CHECK(g.regulated_step_responses);
  CHECK(g.training.chemistry_pressures.empty());
  CHECK(g.training.mechanics_pressures.empty());
  CHECK(g.training.schedules.empty());
}

TEST_CASE("grid file: regulated_step_responses and the training table are read, pressures in mmHg converted to Pa") {
  const table::GridFile g =
      table::parse_grid_toml(kAxes +
                                 "regulated_step_responses = false\n[training]\nchemistry_pressures_mmHg = [100, 200]\n"
                                 "mechanics_pressures_mmHg = [150.5]\nschedules = [0, 3, 15]\n",
                             "g.toml");
  CHECK_FALSE(g.regulated_step_responses);
  REQUIRE(g.training.chemistry_pressures.size() == 2);
  CHECK(g.training.chemistry_pressures[1] == Approx(200 * units::mmHg));
  REQUIRE(g.training.mechanics_pressures.size() == 1);
  CHECK(g.training.mechanics_pressures[0] == Approx(150.5 * units::mmHg));
  CHECK(g.training.schedules == std::vector<int>{0, 3, 15});
}

TEST_CASE("grid file: bad build and training keys are refused with the key named") {
  CHECK_THAT(grid_error_of(kAxes + "regulated_step_responses = 1\n"), Catch::Contains("regulated_step_responses"));
  CHECK_THAT(grid_error_of(kAxes + "[training]\nfoo = 1\n"), Catch::Contains("training.foo"));
  CHECK_THAT(grid_error_of(kAxes + "training = 3\n"), Catch::Contains("g.toml: training: expected a table"));
  CHECK_THAT(grid_error_of(kAxes + "[training]\nschedules = [1.5]\n"), Catch::Contains("training.schedules"));
  CHECK_THAT(grid_error_of(kAxes + "[training]\nschedules = [-1]\n"), Catch::Contains("training.schedules"));
  CHECK_THAT(grid_error_of(kAxes + "[training]\nschedules = []\n"), Catch::Contains("must not be empty"));
  CHECK_THAT(grid_error_of(kAxes + "[training]\nmechanics_pressures_mmHg = [0]\n"), Catch::Contains("> 0 mmHg"));
  CHECK_THAT(grid_error_of(kAxes + "[training]\nchemistry_pressures_mmHg = \"x\"\n"),
             Catch::Contains("chemistry_pressures_mmHg"));
  CHECK_THAT(grid_error_of(kAxes + "bogus = 1\n"), Catch::Contains("regulated_step_responses, training"));
}
