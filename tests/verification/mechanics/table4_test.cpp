// The default reading of the wall laws reproduces the paper's Table 4 (issue: paper-compatible reading,
// docs/model.md "Reading of the wall laws"): `vasotone local sweep --lambda-a X --json` with the default
// parameters against the Eq. 27 rows of Table 4, at the paper's sweep pressures (0..250 mmHg in 10 steps, the
// range Table 4 was fitted on): RMS <= 3 % per lambda_a and <= 6 % at every pressure. The literal reading
// (pipelines/presets/literal.toml) must miss it by far (the test can fail both ways).
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "common/surrogate.h"
#include "common/units.h"
#include "tests/support/run_cli.h"

namespace {
// An array of the command's JSON output (the test fails if the output does not parse).
std::vector<double> json_array(const std::string& text, const std::string& key) {
  REQUIRE(nlohmann::json::accept(text));
  return nlohmann::json::parse(text).at(key).get<std::vector<double>>();
}

struct Row {
  const char* lambda_a;
  double a_cm2, b, c_mmHg, d_cm2;  // Table 4 of the paper
};
constexpr Row kTable4[] = {{"0.59", 1.483, 2.696, 95.625, 0.306},
                           {"0.75", 1.749, 1.669, 73.509, 0.273},
                           {"1.0", 2.864, 0.274, 17.008, -0.476},
                           {"1.3", 3.463, 0.013, 0.748, -0.765}};
const std::string kPaperSweep = " --set sweep.max_pressure_mmHg=250 --set sweep.steps=10 --set sweep.grading=1";

// rms and max relative area error of the FE sweep against the Table 4 row.
std::pair<double, double> misfit(const Row& row, const std::string& extra) {
  const vasotone_test::CliResult r =
      vasotone_test::run_vasotone(std::string("local sweep --lambda-a ") + row.lambda_a + kPaperSweep + extra + " --json");
  REQUIRE(r.status == 0);
  const auto p = json_array(r.out, "pressure_mmHg");
  const auto A = json_array(r.out, "area_cm2");
  REQUIRE(p.size() == 11);
  const auto s = vasotone::Surrogate::from_paper_units(row.a_cm2, row.b, row.c_mmHg, row.d_cm2);
  double sum = 0, worst = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double ref = s.area(p[k] * vasotone::units::mmHg) / vasotone::units::cm2;
    const double e = (A[k] - ref) / ref;
    sum += e * e;
    worst = std::max(worst, std::fabs(e));
  }
  return {std::sqrt(sum / p.size()), worst};
}
}  // namespace

TEST_CASE("Table 4: the default wall reading reproduces the paper's pressure-area rows", "[mechanics][table4]") {
  for (const Row& row : kTable4) {
    const auto [rms, worst] = misfit(row, "");
    INFO("lambda_a = " << row.lambda_a << ": rms " << 100 * rms << " %, max " << 100 * worst << " %");
    CHECK(rms <= 0.03);
    CHECK(worst <= 0.06);
  }
}

TEST_CASE("Table 4: the literal reading misses it (the wall is 13-36 % wider at 100 mmHg)", "[mechanics][table4]") {
  const std::string literal = std::string(" --config ") + VASOTONE_SOURCE_DIR + "/pipelines/presets/literal.toml";
  const auto [rms, worst] = misfit(kTable4[1], literal);
  INFO("literal, lambda_a = 0.75: rms " << 100 * rms << " %, max " << 100 * worst << " %");
  CHECK(rms > 0.08);
}
