// `vasotone local sweep --json` end to end: runs the binary, checks the documented keys and that the
// printed curve is a consistent Eq. 27 fit of the printed points.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/surrogate.h"
#include "common/units.h"
#include "tests/support/run_cli.h"


TEST_CASE("CLI: vasotone local sweep --json prints the sweep and its Eq. 27 fit", "[cli][sweep]") {
  const vasotone_test::CliResult r = vasotone_test::run_vasotone("local sweep --lambda-a 0.59 --set sweep.steps=10 --json");
  REQUIRE(r.status == 0);
  REQUIRE(nlohmann::json::accept(r.out));
  const nlohmann::json out = nlohmann::json::parse(r.out);
  const auto p = out["pressure_mmHg"].get<std::vector<double>>();
  const auto A = out["area_cm2"].get<std::vector<double>>();
  REQUIRE(p.size() == 11);
  REQUIRE(A.size() == 11);
  CHECK(p.front() == 0.0);
  CHECK(p.back() == Approx(400.0));  // sweep.max_pressure_mmHg default
  // The runtime law at the sweep pressures: the PCHIP law passes through the FE points; its range is the sweep's.
  const auto law = out["surrogate_area_cm2"].get<std::vector<double>>();
  REQUIRE(law.size() == A.size());
  for (std::size_t k = 0; k < A.size(); ++k) CHECK(law[k] == Approx(A[k]).epsilon(1e-12));
  CHECK(out["surrogate"]["law"] == "pchip");
  const auto range = out["surrogate"]["range_mmHg"].get<std::vector<double>>();
  REQUIRE(range.size() == 2);
  CHECK(range[0] == 0.0);
  CHECK(range[1] == Approx(400.0));
  for (std::size_t k = 1; k < A.size(); ++k) CHECK(A[k] > A[k - 1]);
  CHECK(out["elements"].get<int>() == 1536);
  CHECK(out["newton_iterations"].get<int>() > 0);
  CHECK(out["seconds"].get<double>() > 0);
  const nlohmann::json& fit = out["fit"];
  const auto s = vasotone::Surrogate::from_paper_units(fit["a_cm2"].get<double>(), fit["b"].get<double>(),
                                                        fit["c_mmHg"].get<double>(), fit["d_cm2"].get<double>());
  CHECK(s.coefficients.c > 0);
  double sse = 0;
  for (std::size_t k = 0; k < A.size(); ++k) sse += std::pow(s.area(p[k] * vasotone::units::mmHg) / vasotone::units::cm2 - A[k], 2);
  CHECK(std::sqrt(sse / A.size()) == Approx(fit["rms_cm2"].get<double>()).epsilon(1e-6));
}

TEST_CASE("CLI: vasotone local sweep rejects a bad --lambda-a", "[cli][sweep]") {
  const vasotone_test::CliResult r = vasotone_test::run_vasotone("local sweep --lambda-a -1");
  CHECK(r.status != 0);
  CHECK(r.err.find("lambda") != std::string::npos);
}

// The femoral preset's calcified wall at the table point (p_mean 60 mmHg, N 1.08125) whose pressure sweep stalled
// at a limit point near 4.8 mmHg (`Newton failed (line search found no decrease)` after 12 step cuts, the femoral
// table build of 2026-12-25): the sweep now passes it by a snap-through (offline/fe/snap_through.cpp), every point
// an equilibrium by the solver's residual test, and A(p) increasing over the whole sweep. About 6 s of CPU.
TEST_CASE("CLI: local sweep passes the calcified femoral wall's limit point", "[cli][sweep]") {
  const vasotone_test::CliResult r = vasotone_test::run_vasotone(
      "local sweep --config " + std::string(VASOTONE_SOURCE_DIR) +
      "/pipelines/arteries/femoral.toml --set calcification.enabled=true --no-ratio 1.08125 --mean-pressure-mmHg 60 "
      "--json");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const nlohmann::json out = nlohmann::json::parse(r.out);
  CHECK(out["snap_throughs"].get<int>() >= 1);
  const auto p = out["pressure_mmHg"].get<std::vector<double>>();
  const auto A = out["area_cm2"].get<std::vector<double>>();
  REQUIRE(p.size() == 21);
  for (std::size_t k = 1; k < A.size(); ++k) CHECK(A[k] > A[k - 1]);
  CHECK(p.back() == Approx(400.0));
}
