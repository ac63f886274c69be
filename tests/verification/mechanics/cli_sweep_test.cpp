// `vasotone local sweep --json` end to end: runs the binary, checks the documented keys and that the
// printed curve is a consistent Eq. 27 fit of the printed points.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <regex>
#include <string>
#include <vector>

#include "common/surrogate.h"
#include "common/units.h"
#include "tests/support/run_cli.h"

namespace {
// Numbers of a flat JSON array "key": [ ... ] (the first occurrence of the key).
std::vector<double> json_array(const std::string& text, const std::string& key) {
  const auto pos = text.find("\"" + key + "\": [");
  REQUIRE(pos != std::string::npos);
  const auto open = text.find('[', pos), close = text.find(']', open);
  std::vector<double> v;
  std::string body = text.substr(open + 1, close - open - 1);
  for (std::size_t i = 0; i < body.size();) {
    std::size_t used = 0;
    v.push_back(std::stod(body.substr(i), &used));
    i += used;
    while (i < body.size() && (body[i] == ',' || body[i] == ' ' || body[i] == '\n')) ++i;
  }
  return v;
}
double json_number(const std::string& text, const std::string& key) {
  const std::regex re("\"" + key + "\": (-?[0-9.eE+-]+)");
  std::smatch m;
  REQUIRE(std::regex_search(text, m, re));
  return std::stod(m[1]);
}
}  // namespace

TEST_CASE("CLI: vasotone local sweep --json prints the sweep and its Eq. 27 fit", "[cli][sweep]") {
  const vasotone_test::CliResult r = vasotone_test::run_vasotone("local sweep --lambda-a 0.59 --set sweep.steps=10 --json");
  REQUIRE(r.status == 0);
  const std::string& out = r.out;
  const auto p = json_array(out, "pressure_mmHg");
  const auto A = json_array(out, "area_cm2");
  REQUIRE(p.size() == 11);
  REQUIRE(A.size() == 11);
  CHECK(p.front() == 0.0);
  CHECK(p.back() == Approx(400.0));  // sweep.max_pressure_mmHg default
  // The runtime law at the sweep pressures: the PCHIP law passes through the FE points; its range is the sweep's.
  const auto law = json_array(out, "surrogate_area_cm2");
  REQUIRE(law.size() == A.size());
  for (std::size_t k = 0; k < A.size(); ++k) CHECK(law[k] == Approx(A[k]).epsilon(1e-12));
  CHECK(out.find("\"law\": \"pchip\"") != std::string::npos);
  const auto range = json_array(out, "range_mmHg");
  REQUIRE(range.size() == 2);
  CHECK(range[0] == 0.0);
  CHECK(range[1] == Approx(400.0));
  for (std::size_t k = 1; k < A.size(); ++k) CHECK(A[k] > A[k - 1]);
  CHECK(json_number(out, "elements") == 1536);
  CHECK(json_number(out, "newton_iterations") > 0);
  CHECK(json_number(out, "seconds") > 0);
  const auto s = vasotone::Surrogate::from_paper_units(json_number(out, "a_cm2"), json_number(out, "b"),
                                                        json_number(out, "c_mmHg"), json_number(out, "d_cm2"));
  CHECK(s.c > 0);
  double sse = 0;
  for (std::size_t k = 0; k < A.size(); ++k) sse += std::pow(s.area(p[k] * vasotone::units::mmHg) / vasotone::units::cm2 - A[k], 2);
  CHECK(std::sqrt(sse / A.size()) == Approx(json_number(out, "rms_cm2")).epsilon(1e-6));
}

TEST_CASE("CLI: vasotone local sweep rejects a bad --lambda-a", "[cli][sweep]") {
  const vasotone_test::CliResult r = vasotone_test::run_vasotone("local sweep --lambda-a -1");
  CHECK(r.status != 0);
  CHECK(r.err.find("lambda") != std::string::npos);
}
