// `vasotone local chem` through the real executable: its JSON agrees with the library (WallChemistry)
// for the same case, the transient's time series and profile are well formed, bad input exits 2.
#include <catch2/catch.hpp>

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
// The number after "key": at its first occurrence (enough for the flat keys checked here).
double number(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const auto pos = json.find(k);
  REQUIRE(pos != std::string::npos);
  return std::strtod(json.c_str() + pos + k.size(), nullptr);
}
// The numbers of the array "key": [ ... ] at its first occurrence after `from`.
std::vector<double> array(const std::string& json, const std::string& key, std::size_t from = 0) {
  const std::string k = "\"" + key + "\":";
  auto pos = json.find(k, from);
  REQUIRE(pos != std::string::npos);
  pos = json.find('[', pos);
  const auto end = json.find(']', pos);
  std::vector<double> v;
  const char* c = json.c_str() + pos + 1;
  while (c < json.c_str() + end) {
    char* next = nullptr;
    const double x = std::strtod(c, &next);
    if (next == c) {
      ++c;
      continue;
    }
    v.push_back(x);
    c = next;
  }
  return v;
}
}  // namespace

TEST_CASE("local chem --steady --json equals the library result (circular, reference configuration)", "[chemistry][cli]") {
  const std::string sets = " --set geometry.shape=circular --set chemistry.diffusion_configuration=reference";
  const Run r = run("local chem --steady --tawss-ratio 1.5 --tau-basal-Pa 1.74 --json" + sets, false);
  INFO(r.out.substr(0, 2000));
  REQUIRE(r.status == 0);
  Parameters p;
  p.geometry.shape = "circular";
  p.chemistry.diffusion_configuration = "reference";
  WallChemistry wc(p, build_mesh(p.geometry, p.calcification));
  wc.set_endothelium(endothelium_for_tawss(p, 1.5 * 1.74, 1.74));
  wc.solve_steady();
  const WallSummary s = wc.summary();
  CHECK(number(r.out, "media_mean_no_ratio") == Approx(s.media_mean_no_ratio).epsilon(1e-9));
  CHECK(number(r.out, "media_mean_ros_ratio") == Approx(s.media_mean_ros_ratio).epsilon(1e-9));
  CHECK(number(r.out, "media_mean_lambda_a") == Approx(s.media_mean_lambda_a).epsilon(1e-9));
  CHECK(number(r.out, "endothelial_no_ratio") == Approx(endothelium_for_tawss(p, 1.5 * 1.74, 1.74).no_ratio).epsilon(1e-12));
  CHECK(number(r.out, "tau_basal_Pa") == 1.74);
  CHECK(r.out.find("\"tau_basal_source\": \"--tau-basal-Pa (given)\"") != std::string::npos);
  const std::vector<double> depth = array(r.out, "depth_mm"), no = array(r.out, "no_ratio");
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
  const auto ts = r.out.find("\"time_series\"");
  REQUIRE(ts != std::string::npos);
  const std::vector<double> t = array(r.out, "t_min", ts), en = array(r.out, "endothelial_no_ratio", ts),
                            no = array(r.out, "media_mean_no_ratio", ts);
  REQUIRE(t.size() == 19);  // t = 0 plus 18 steps of 10 s
  REQUIRE(en.size() == t.size());
  REQUIRE(no.size() == t.size());
  CHECK(t.front() == 0.0);
  CHECK(t.back() == Approx(3.0).epsilon(1e-12));
  CHECK(no.front() == Approx(1.0).margin(1e-14));  // basal start
  CHECK(en[3] == Approx(1.2).epsilon(1e-12));     // half-way up the 1-min ramp (t = 0.5 min)
  CHECK(en.back() == Approx(1.4).epsilon(1e-12));
  for (std::size_t k = 1; k < t.size(); ++k) CHECK(no[k] > no[k - 1]);  // NO rises monotonically here
  const auto pf = r.out.find("\"profiles\"");
  REQUIRE(pf != std::string::npos);
  CHECK(number(r.out.substr(pf), "t_min") == Approx(1.0));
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
  CHECK(chem.out.find("\"source\": \"chemistry\"") != std::string::npos);
  CHECK(number(chem.out, "media_mean_lambda_a") == Approx(0.75).epsilon(1e-12));
  const std::vector<double> a1 = array(chem.out, "area_cm2"), a0 = array(unif.out, "area_cm2");
  REQUIRE(a1.size() == a0.size());
  REQUIRE(a1.size() >= 11);
  for (std::size_t k = 0; k < a1.size(); ++k) CHECK(a1[k] == Approx(a0[k]).epsilon(1e-8));
  // Raised TAWSS relaxes the SMCs (NO up, lambda_a up): a larger lumen at every loaded pressure.
  const Run up = run("local sweep --tawss-ratio 1.5 --json", false);
  REQUIRE(up.status == 0);
  const std::vector<double> a2 = array(up.out, "area_cm2");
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
  const double tau_run = number(basal.out, "tau_b_Pa");
  const Run chem = run("local chem --steady --tawss-ratio 1.5 --json --set chemistry.diffusion_configuration=reference"
                       " --set geometry.shape=circular --tau-basal-Pa 9", false);
  REQUIRE(chem.status == 0);
  CHECK(number(chem.out, "tau_basal_Pa") == 9.0);
  const Run sweep = run("local sweep --tawss-ratio 1.5", true);
  INFO(sweep.out);
  REQUIRE(sweep.status == 0);
  char line[96];
  std::snprintf(line, sizeof line, "tau_b %.4f Pa from the global model (basal periodic solve", tau_run);
  CHECK(sweep.out.find(line) != std::string::npos);
  const Run sj = run("local sweep --tawss-ratio 1.5 --json", false);
  REQUIRE(sj.status == 0);
  CHECK(number(sj.out, "tau_basal_Pa") == tau_run);
  Parameters p;
  CHECK(number(sj.out, "endothelial_no_ratio") == Approx(endothelium_for_tawss(p, 1.5 * tau_run, tau_run).no_ratio).epsilon(1e-12));
  CHECK(std::fabs(tau_run - 1.74) > 0.05);  // not the paper's value (1.6616 Pa with the defaults)
}
