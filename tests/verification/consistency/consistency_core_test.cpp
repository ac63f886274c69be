// The comparison core of `vasotone check consistency` (runtime/analysis/consistency.h), without FE: runs of the real scenario
// runner and global model with a stand-in local model whose answer is known in closed form. Identical runs pass; a
// perturbed waveform fails on that quantity only; a perturbed surrogate fails on the radii by the amount the surrogate
// predicts; near-zero handling; the compared keys are the run's; point draws are reproducible and off the grid;
// SHA-256 against the FIPS 180 test vectors.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <nlohmann/json.hpp>

#include "runtime/analysis/consistency.h"
#include "common/hash.h"
#include "runtime/global/network.h"
#include "runtime/output/run_output.h"
#include "runtime/coupling/scenario_runner.h"
#include "tests/support/stand_in_local_model.h"

using namespace vasotone;
namespace cs = vasotone::consistency;

namespace {
// Table 4's basal surrogate with `a` scaled by (media NO)^gain * scale; media NO relaxes to N in tau_c.
std::unique_ptr<vasotone_test::StandInLocal> stand_in(double scale, double gain, double tau_c) {
  auto response = [scale, gain](double m) {
    LocalResponse r;
    r.surrogate = Surrogate::table4_basal();
    r.surrogate.coefficients.a *= scale * std::pow(m, gain);
    r.media.no_ratio = m;
    r.media.ros_ratio = 1.0 / m;
    r.media.lambda_a = 0.75 / m;
    r.unloaded_radius = std::sqrt(r.surrogate.area(0) / units::pi);
    return r;
  };
  return std::make_unique<vasotone_test::StandInLocal>(response, tau_c);
}

Parameters short_study() {
  Parameters p;
  p.integration.method = IntegrationMethod::Sdirk3;
  p.integration.samples_per_beat = 40;
  p.scenario.duration = 4 * 60.0;
  p.scenario.heart_rate_times = {0, 120};
  p.scenario.heart_rate_values = {1.0, 1.5};
  p.coupling.slow_time_step = 120.0;
  return p;
}

ScenarioResult run_with(const Parameters& p, double scale) {
  return run_scenario(
      p, [scale] { return stand_in(scale, 0.3, 200.0); }, nullptr);
}

const cs::QuantityResult& find(const cs::RunComparison& c, const std::string& key) {
  for (const auto& q : c.quantities)
    if (q.key == key) return q;
  FAIL("no quantity " << key);
  return c.quantities.front();
}
}  // namespace

TEST_CASE("consistency: identical runs pass with zero differences, a rerun is identical") {
  const Parameters p = short_study();
  const Network net(p);
  const ScenarioResult r1 = run_with(p, 1.0), r2 = run_with(p, 1.0);
  REQUIRE(r1.complete);
  REQUIRE(r1.steps.size() == 3);
  const cs::RunRecord a = cs::record_run(r1, net), b = cs::record_run(r2, net);
  REQUIRE(a.fast.size() == 3);
  REQUIRE(a.fast[0][0][0].size() == std::size_t(p.integration.physical_beats * p.integration.samples_per_beat + 1));
  const cs::RunComparison c = cs::compare_runs(a, b);
  CHECK(c.pass);
  CHECK(c.failure.empty());
  CHECK(!c.steady);
  // 11 slow quantities + 4 waveforms for the one active segment, + tau_b.
  CHECK(c.quantities.size() == cs::slow_quantities().size() + cs::waveform_quantities().size());
  for (const auto& q : c.quantities) {
    INFO(q.key);
    CHECK(q.max_rel == 0.0);
    CHECK(q.pass);
  }
  // The waveforms are the solved ones (with each step's surrogate): their trapezoidal means over the beats are the
  // run's p_mean, r_mean and TAWSS of that step.
  auto mean = [](const std::vector<double>& x) {
    double s = 0;
    for (std::size_t n = 0; n < x.size(); ++n) s += (n == 0 || n + 1 == x.size() ? 0.5 : 1.0) * x[n];
    return s / static_cast<double>(x.size() - 1);
  };
  for (std::size_t k = 0; k < a.fast.size(); ++k) {
    CHECK(mean(a.fast[k][0][0]) == Approx(a.slow[0][0][k]).epsilon(1e-9));  // p_mean_mmHg
    CHECK(mean(a.fast[k][0][2]) == Approx(a.slow[0][3][k]).epsilon(1e-9));  // r_mean_mm
    CHECK(mean(a.fast[k][0][3]) == Approx(a.slow[0][2][k]).epsilon(1e-9));  // tawss_Pa
  }
}

TEST_CASE("consistency: a perturbed waveform fails on that quantity only, at the right place") {
  const Parameters p = short_study();
  const Network net(p);
  const cs::RunRecord b = cs::record_run(run_with(p, 1.0), net);
  SECTION("tau_s raised by 2 % of its peak at one sample of step 1") {
    cs::RunRecord a = b;
    auto& tau = a.fast[1][0][3];
    double peak = 0;
    for (double x : tau) peak = std::max(peak, std::abs(x));
    tau[17] += 0.02 * peak;
    const cs::RunComparison c = cs::compare_runs(a, b);
    CHECK(!c.pass);
    for (const auto& q : c.quantities) {
      INFO(q.key);
      CHECK(q.pass == (q.key != "tau_Pa"));
    }
    const auto& t = find(c, "tau_Pa");
    CHECK(t.max_rel == Approx(0.02).epsilon(1e-9));
    CHECK(t.at_t_min == Approx(2.0));
    CHECK(t.at_t_s == Approx(b.t_s[1][17]));
    CHECK(t.threshold == 0.01);
  }
  SECTION("r_s: 0.4 % passes, 0.6 % fails (threshold 0.5 %)") {
    for (double e : {0.004, 0.006}) {
      cs::RunRecord a = b;
      for (double& x : a.fast[2][0][2]) x *= 1 + e;  // relative to the peak: the peak moves by e
      const cs::RunComparison c = cs::compare_runs(a, b);
      const auto& r = find(c, "r_mm");
      CHECK(r.max_rel == Approx(e).epsilon(1e-6));
      CHECK(r.pass == (e < 0.005));
      CHECK(c.pass == (e < 0.005));
      CHECK(find(c, "p_mmHg").max_rel == 0.0);
    }
  }
  SECTION("a slow quantity: no_media_mean_ratio off by 1.5 % at the last step") {
    cs::RunRecord a = b;
    a.slow[0][6].back() *= 1.015;
    const cs::RunComparison c = cs::compare_runs(a, b);
    const auto& q = find(c, "no_media_mean_ratio");
    CHECK(!q.pass);
    CHECK(q.max_rel == Approx(0.015).epsilon(1e-9));
    CHECK(q.at_t_min == Approx(4.0));
    CHECK(c.worst()->key == "no_media_mean_ratio");
  }
}

TEST_CASE("consistency: a surrogate 3 % larger in a fails the radii by what Eq. 27 predicts") {
  const Parameters p = short_study();
  const Network net(p);
  const cs::RunComparison c =
      cs::compare_runs(cs::record_run(run_with(p, 1.03), net), cs::record_run(run_with(p, 1.0), net));
  CHECK(!c.pass);
  // Unloaded radius sqrt(A(0)/pi): at step 0 the media NO is 1 on both (N = 1 at tau_b) up to the fixed point.
  Surrogate s = Surrogate::table4_basal(), s3 = s;
  s3.coefficients.a *= 1.03;
  const double expected = std::sqrt(s3.area(0) / s.area(0)) - 1;  // ~1.4 %
  const auto& ru = find(c, "r_unloaded_mm");
  CHECK(!ru.pass);
  CHECK(ru.max_rel == Approx(expected).epsilon(0.05));
  CHECK(!find(c, "r_mean_mm").pass);
  CHECK(!find(c, "r_mm").pass);
  CHECK(!find(c, "tau_b_Pa").pass);  // tau ~ r^-3: ~ 4 % > 1 %
}

TEST_CASE("consistency: runs that cannot be compared fail with the reason") {
  const Parameters p = short_study();
  const Network net(p);
  const cs::RunRecord b = cs::record_run(run_with(p, 1.0), net);
  cs::RunRecord a = b;
  a.complete = false;
  a.failure = "slow step t = 2 min: no convergence";
  cs::RunComparison c = cs::compare_runs(a, b);
  CHECK(!c.pass);
  CHECK(c.failure.find("table run is incomplete: slow step t = 2 min") != std::string::npos);
  a = b;
  a.t_min.pop_back();
  c = cs::compare_runs(a, b);
  CHECK(!c.pass);
  CHECK(c.failure.find("different slow steps") != std::string::npos);
}

TEST_CASE("consistency: a one-step run is a steady equilibrium with the stricter TAWSS threshold") {
  Parameters p = short_study();
  p.scenario.duration = 0;
  const Network net(p);
  const cs::RunRecord b = cs::record_run(run_with(p, 1.0), net);
  REQUIRE(b.t_min.size() == 1);
  cs::RunRecord a = b;
  a.slow[0][2][0] *= 1.004;  // TAWSS +0.4 %: passes 1 %, fails 0.2 %
  const cs::RunComparison c = cs::compare_runs(a, b);
  CHECK(c.steady);
  CHECK(find(c, "tawss_Pa").threshold == 0.002);
  CHECK(!find(c, "tawss_Pa").pass);
  CHECK(find(c, "tau_Pa").threshold == 0.01);
}

TEST_CASE("consistency: near-zero values are measured against the quantity's scale") {
  // Slow series through zero: the denominator is floored at 10 % of max |b|.
  const std::vector<double> b = {1.0, 0.5, 0.0, -0.5}, a = {1.001, 0.501, 0.001, -0.499};
  std::size_t at = 99;
  const double e = cs::series_difference(a, b, &at);
  CHECK(std::isfinite(e));
  CHECK(e == Approx(0.001 / 0.1));
  CHECK(at == 2);
  // Away from zero it is the pointwise relative difference.
  CHECK(cs::series_difference({2.02, 4.0}, {2.0, 4.0}) == Approx(0.01));
  // Waveforms: peak-normalised; a sine with an offset of 0.2 % of its amplitude differs by 0.2 %.
  std::vector<double> wb, wa;
  for (int k = 0; k <= 100; ++k) {
    wb.push_back(std::sin(0.0628 * k));
    wa.push_back(wb.back() + 0.002);
  }
  double peak = 0;
  for (double x : wb) peak = std::max(peak, std::abs(x));
  CHECK(cs::waveform_difference(wa, wb) == Approx(0.002 / peak));
  CHECK(cs::waveform_difference(wb, wb) == 0.0);
  // All-zero reference: equal is 0, different is infinite (never a silent pass).
  CHECK(cs::series_difference({0.0}, {0.0}) == 0.0);
  CHECK(std::isinf(cs::series_difference({1e-9}, {0.0})));
  CHECK(std::isinf(cs::waveform_difference({1e-9, 0.0}, {0.0, 0.0})));
  CHECK(std::isinf(cs::series_difference({NAN}, {1.0})));
}

TEST_CASE("consistency: the compared slow quantities are exactly the run's JSON step keys") {
  Parameters p = short_study();
  p.scenario.duration = 0;
  const ScenarioResult r = run_with(p, 1.0);
  const auto doc = nlohmann::ordered_json::parse(scenario_json(r, p).dump(2));  // parsed, not scanned
  REQUIRE(doc.contains("steps"));
  REQUIRE(!doc["steps"].empty());
  std::set<std::string> run_keys;
  for (const auto& [k, v] : doc["steps"][0].items()) run_keys.insert(k);
  // Not compared: the step's time and rate (the same on both paths), the solver's counts and the model that
  // answered (local_model: "table" | "full"), the lumen law's name and range flag (law, out_of_range).
  for (const char* k : {"steps", "t_min", "heart_rate_bpm", "iterations", "converged", "local_model", "law", "out_of_range"})
    run_keys.erase(k);
  std::set<std::string> ours;
  for (const auto& q : cs::slow_quantities()) ours.insert(q.key);
  ours.erase("tau_b_Pa");
  CHECK(ours == run_keys);
}

TEST_CASE("consistency: point draws are reproducible, seed dependent and off the grid") {
  const std::vector<double> N = {0.0, 0.5, 0.9, 1.0, 1.0125, 1.1, 2.0, 5.0}, P = {60, 100, 300};
  const auto a = cs::draw_points(N, P, 3, 200, 7), b = cs::draw_points(N, P, 3, 200, 7),
             c = cs::draw_points(N, P, 3, 200, 8);
  REQUIRE(a.size() == 200);
  int same = 0;
  std::set<int> variants;
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].no_ratio == b[i].no_ratio);
    CHECK(a[i].mean_pressure == b[i].mean_pressure);
    CHECK(a[i].variant == b[i].variant);
    same += a[i].no_ratio == c[i].no_ratio;
    variants.insert(a[i].variant);
    // Inside an interval, at least 10 % of its width from either node.
    bool off = false;
    for (std::size_t j = 0; j + 1 < N.size(); ++j) {
      const double h = N[j + 1] - N[j];
      off = off || (a[i].no_ratio >= N[j] + 0.1 * h - 1e-12 && a[i].no_ratio <= N[j + 1] - 0.1 * h + 1e-12);
    }
    CHECK(off);
    CHECK(a[i].mean_pressure > 60);
    CHECK(a[i].mean_pressure < 300);
  }
  CHECK(same == 0);
  CHECK(variants == std::set<int>{0, 1, 2});
  // One p_mean node: that node.
  for (const auto& q : cs::draw_points(N, {110.0}, 1, 10, 3)) CHECK(q.mean_pressure == 110.0);
}

TEST_CASE("consistency: point comparison of two local answers") {
  LocalResponse f;
  f.surrogate = Surrogate::table4_basal();
  f.unloaded_radius = std::sqrt(f.surrogate.area(0) / units::pi);
  std::vector<double> pressures;
  for (int k = 0; k <= 10; ++k) pressures.push_back(25.0 * k * units::mmHg);
  CHECK(cs::compare_point(f, f, pressures).pass);
  CHECK(cs::compare_point(f, f, pressures).area_max_rel == 0.0);
  LocalResponse t = f;
  t.surrogate.coefficients.d *= 1.02;  // A = a sigma + d: the relative change is largest where A is smallest, at p = 0
  const cs::PointResult r = cs::compare_point(t, f, pressures);
  CHECK(r.area_max_rel == Approx(0.02 * f.surrogate.coefficients.d / f.surrogate.area(0)));
  CHECK(r.area_at_p == 0.0);
  CHECK(r.d_rel == Approx(0.02));
  CHECK(r.pass == (r.area_max_rel <= 0.005));
  t = f;
  t.media.no_ratio = 1.02;
  CHECK(!cs::compare_point(t, f, pressures).pass);
}

TEST_CASE("consistency: SHA-256 matches the FIPS 180 test vectors and sha256sum") {
  CHECK(vasotone::hash::sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(vasotone::hash::sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(vasotone::hash::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(vasotone::hash::sha256_hex(std::string(1000000, 'a')) ==
        "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  const std::string file = "/tmp/vasotone_sha_" + std::to_string(::getpid());
  {
    std::ofstream f(file, std::ios::binary);
    for (int i = 0; i < 200000; ++i) f.put(static_cast<char>((i * 7919) & 0xff));
  }
  const std::string ours = vasotone::hash::sha256_file(file);
  if (FILE* pipe = ::popen(("sha256sum " + file).c_str(), "r")) {
    char buf[65] = {};
    const std::size_t n = std::fread(buf, 1, 64, pipe);
    ::pclose(pipe);
    if (n == 64) CHECK(ours == std::string(buf, 64));
  }
  std::remove(file.c_str());
  CHECK_THROWS(vasotone::hash::sha256_file(file));
}
