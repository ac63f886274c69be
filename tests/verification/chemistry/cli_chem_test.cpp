// `vasotone local chem` through the real executable: its JSON agrees with the library (WallChemistry)
// for the same case, the transient's time series and profile are well formed, bad input exits 2.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "tests/support/run_cli.h"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "common/parameters.h"
#include "offline/chemistry/wall_chemistry.h"
#include "offline/mesh/mesh.h"

using namespace vasotone;
using namespace vasotone::offline;

namespace {
using Run = vasotone_test::CliResult;
Run run(const std::string& args, bool with_stderr) {
  return vasotone_test::run_vasotone(args, with_stderr ? vasotone_test::Stderr::IntoStdout
                                                        : vasotone_test::Stderr::Discard);
}
// The JSON of a command's stdout (the test fails naming it if it does not parse).
nlohmann::json parse(const std::string& out) {
  INFO(out.substr(0, 2000));
  REQUIRE(nlohmann::json::accept(out));
  return nlohmann::json::parse(out);
}
std::vector<double> numbers(const nlohmann::json& a) { return a.get<std::vector<double>>(); }
}  // namespace

TEST_CASE("local chem --steady --json equals the library result (circular, reference configuration)", "[chemistry][cli]") {
  const std::string sets = " --set geometry.shape=circular --set chemistry.diffusion_configuration=reference";
  const Run r = run("local chem --steady --tawss-ratio 1.5 --tau-basal-Pa 1.74 --json" + sets, false);
  INFO(r.out.substr(0, 2000));
  REQUIRE(r.status == 0);
  Parameters p;
  p.geometry.shape = SectionShape::Circular;
  p.chemistry.diffusion_configuration = DiffusionConfiguration::Reference;
  WallChemistry wc(p, build_mesh(p.geometry, p.calcification));
  wc.set_endothelium(endothelium_for_tawss(p, 1.5 * 1.74, 1.74));
  wc.solve_steady();
  const WallSummary s = wc.summary();
  const nlohmann::json j = parse(r.out);
  CHECK(j["media_mean_no_ratio"].get<double>() == Approx(s.media.no_ratio).epsilon(1e-9));
  CHECK(j["media_mean_ros_ratio"].get<double>() == Approx(s.media.ros_ratio).epsilon(1e-9));
  CHECK(j["media_mean_lambda_a"].get<double>() == Approx(s.media.lambda_a).epsilon(1e-9));
  const nlohmann::json& target = j["target"];
  CHECK(target["endothelial_no_ratio"].get<double>() ==
        Approx(endothelium_for_tawss(p, 1.5 * 1.74, 1.74).no_ratio).epsilon(1e-12));
  CHECK(target["tau_basal_Pa"].get<double>() == 1.74);
  CHECK(target["tau_basal_source"] == "--tau-basal-Pa (given)");
  const std::vector<double> depth = numbers(j["profile"]["depth_mm"]), no = numbers(j["profile"]["no_ratio"]);
  const RadialProfile pr = wc.profile(0.0);
  REQUIRE(depth.size() == pr.depth_mm.size());
  REQUIRE(no.size() == pr.no_ratio.size());
  for (std::size_t k = 0; k < no.size(); ++k) CHECK(no[k] == Approx(pr.no_ratio[k]).epsilon(1e-9));
}

TEST_CASE("local chem transient --json: time series from basal, ramp, profile times", "[chemistry][cli]") {
  const std::string sets = " --set geometry.shape=circular --set chemistry.diffusion_configuration=reference";
  const Run r = run("local chem --no-ratio 1.4 --ramp-min 1 --duration-min 3 --profile-times-min 1,2 --json" + sets, false);
  INFO(r.out.substr(0, 2000));
  REQUIRE(r.status == 0);
  const nlohmann::json j = parse(r.out);
  REQUIRE(j.contains("time_series"));
  const nlohmann::json& ts = j["time_series"];
  const std::vector<double> t = numbers(ts["t_min"]), en = numbers(ts["endothelial_no_ratio"]),
                            no = numbers(ts["media_mean_no_ratio"]);
  REQUIRE(t.size() == 19);  // t = 0 plus 18 steps of 10 s
  REQUIRE(en.size() == t.size());
  REQUIRE(no.size() == t.size());
  CHECK(t.front() == 0.0);
  CHECK(t.back() == Approx(3.0).epsilon(1e-12));
  CHECK(no.front() == Approx(1.0).margin(1e-14));  // basal start
  CHECK(en[3] == Approx(1.2).epsilon(1e-12));     // half-way up the 1-min ramp (t = 0.5 min)
  CHECK(en.back() == Approx(1.4).epsilon(1e-12));
  for (std::size_t k = 1; k < t.size(); ++k) CHECK(no[k] > no[k - 1]);  // NO rises monotonically here
  REQUIRE(j.contains("profiles"));
  REQUIRE(j["profiles"].size() == 2);
  CHECK(j["profiles"][0]["t_min"].get<double>() == Approx(1.0));
  CHECK(j["profiles"][1]["t_min"].get<double>() == Approx(2.0));
}

TEST_CASE("local chem: bad input exits 2 with one line", "[chemistry][cli]") {
  const Run both = run("local chem --tawss-ratio 1.5 --no-ratio 1.2", true);
  CHECK(both.status == 2);
  const Run neg = run("local chem --no-ratio -1 --steady --set chemistry.diffusion_configuration=reference", true);
  CHECK(neg.status == 2);
  CHECK(neg.out.find("NO ratio") != std::string::npos);
  const Run dur = run("local chem --duration-min 0", true);
  CHECK(dur.status == 2);
}

TEST_CASE("local sweep --no-ratio 1: the chemistry's basal lambda_a field gives the basal sweep", "[chemistry][cli]") {
  // Basal endothelium -> C = C^b everywhere (Eq. 28) -> lambda_a = lambda_b exactly (Eq. 25c), so the
  // sweep on the chemistry's field must reproduce the uniform-lambda_b sweep point by point.
  const Run chem = run("local sweep --no-ratio 1 --json", false);
  const Run unif = run("local sweep --json", false);
  INFO(chem.out.substr(0, 1500));
  REQUIRE(chem.status == 0);
  REQUIRE(unif.status == 0);
  const nlohmann::json jc = parse(chem.out);
  CHECK(jc["state"]["source"] == "chemistry");
  CHECK(jc["state"]["media_mean_lambda_a"].get<double>() == Approx(0.75).epsilon(1e-12));
  const std::vector<double> a1 = numbers(jc["area_cm2"]), a0 = numbers(parse(unif.out)["area_cm2"]);
  REQUIRE(a1.size() == a0.size());
  REQUIRE(a1.size() >= 11);
  for (std::size_t k = 0; k < a1.size(); ++k) CHECK(a1[k] == Approx(a0[k]).epsilon(1e-8));
  // Raised TAWSS relaxes the SMCs (NO up, lambda_a up): a larger lumen at every loaded pressure.
  const Run up = run("local sweep --tawss-ratio 1.5 --json", false);
  REQUIRE(up.status == 0);
  const std::vector<double> a2 = numbers(parse(up.out)["area_cm2"]);
  REQUIRE(a2.size() == a0.size());
  for (std::size_t k = 1; k < a2.size(); ++k) CHECK(a2[k] > a0[k]);
}

TEST_CASE("local chem and local sweep take tau_b from the global model's basal solve by default", "[chemistry][cli]") {
  // The same tau_b as `run pipelines/scenarios/basal.toml` (the table path, default parameters), printed with
  // its source; --tau-basal-Pa overrides it. The endothelial target follows: Eq. 24b at 1.5 tau_b.
  const Run basal = run("run " + std::string(VASOTONE_SOURCE_DIR) + "/pipelines/scenarios/basal.toml --json --out " +
                            (std::filesystem::temp_directory_path() / "vasotone_tau_b_basal").string(),
                        false);
  REQUIRE(basal.status == 0);
  const double tau_run = parse(basal.out)["tau_b_Pa"].get<double>();
  const Run chem = run("local chem --steady --tawss-ratio 1.5 --json --set chemistry.diffusion_configuration=reference"
                       " --set geometry.shape=circular --tau-basal-Pa 9", false);
  REQUIRE(chem.status == 0);
  CHECK(parse(chem.out)["target"]["tau_basal_Pa"].get<double>() == 9.0);
  const Run sweep = run("local sweep --tawss-ratio 1.5", true);
  INFO(sweep.out);
  REQUIRE(sweep.status == 0);
  char line[96];
  std::snprintf(line, sizeof line, "tau_b %.4f Pa from the global model (basal periodic solve", tau_run);
  CHECK(sweep.out.find(line) != std::string::npos);
  const Run sj = run("local sweep --tawss-ratio 1.5 --json", false);
  REQUIRE(sj.status == 0);
  const nlohmann::json state = parse(sj.out)["state"];
  CHECK(state["tau_basal_Pa"].get<double>() == tau_run);
  Parameters p;
  CHECK(state["endothelial_no_ratio"].get<double>() == Approx(endothelium_for_tawss(p, 1.5 * tau_run, tau_run).no_ratio).epsilon(1e-12));
  CHECK(std::fabs(tau_run - 1.74) > 0.05);  // not the paper's value (1.6616 Pa with the defaults)
}
