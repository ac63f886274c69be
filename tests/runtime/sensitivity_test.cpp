// Sobol' indices by Saltelli sampling (runtime/analysis/sensitivity.h, runtime/analysis/sensitivity_analysis.h) against the
// exact indices of the Ishigami function and of linear models; bootstrap intervals; the driver's threads,
// checkpoint and failure policy.
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <catch2/catch.hpp>

#include "common/errors.h"
#include "runtime/analysis/sensitivity.h"
#include "runtime/analysis/sensitivity_analysis.h"

namespace sa = vasotone::sensitivity;

namespace {

const std::string kSource = VASOTONE_SOURCE_DIR;

sa::Spec ishigami_spec(int N) {
  sa::Spec s = sa::read_spec(kSource + "/pipelines/sensitivity/ishigami.toml", {"sensitivity.base_samples=" + std::to_string(N)});
  return s;
}

double max_error(const sa::Indices& I, const sa::ExactIndices& e) {
  double m = 0;
  for (std::size_t i = 0; i < e.S1.size(); ++i) m = std::max({m, std::abs(I.S1[i] - e.S1[i]), std::abs(I.ST[i] - e.ST[i])});
  return m;
}

std::string tmp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("vasotone_sens_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

}  // namespace

TEST_CASE("sensitivity: the exact Ishigami indices (a = 7, b = 0.1) are the published ones") {
  const sa::ExactIndices e = sa::ishigami_exact();
  CHECK(e.S1[0] == Approx(0.3139).margin(5e-5));
  CHECK(e.S1[1] == Approx(0.4424).margin(5e-5));
  CHECK(e.S1[2] == 0.0);
  CHECK(e.ST[0] == Approx(0.5576).margin(5e-5));
  CHECK(e.ST[1] == Approx(0.4424).margin(5e-5));
  CHECK(e.ST[2] == Approx(0.2437).margin(5e-5));
}

TEST_CASE("sensitivity: normal quantile against tabulated values") {
  CHECK(sa::normal_quantile(0.5) == Approx(0.0).margin(1e-15));
  CHECK(sa::normal_quantile(0.975) == Approx(1.959963984540054).epsilon(1e-14));
  CHECK(sa::normal_quantile(0.025) == Approx(-1.959963984540054).epsilon(1e-14));
  CHECK(sa::normal_quantile(0.8413447460685429) == Approx(1.0).epsilon(1e-13));
  CHECK(sa::normal_quantile(1e-10) == Approx(-6.361340902404056).epsilon(1e-12));
}

TEST_CASE("sensitivity: the Saltelli design: N (d + 2) runs, A_B^i = A with column i of B") {
  const sa::SaltelliDesign D = sa::make_saltelli_design(3, 8);
  CHECK(D.runs() == 40);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 3; ++i) {
      const auto a = D.unit_point(sa::SaltelliDesign::run_index(3, j, 0));
      const auto b = D.unit_point(sa::SaltelliDesign::run_index(3, j, 1));
      const auto ab = D.unit_point(sa::SaltelliDesign::run_index(3, j, 2 + i));
      for (int k = 0; k < 3; ++k) CHECK(ab[k] == (k == i ? b[k] : a[k]));
    }
  // Row 0 is Sobol' point 1 of the 6-D sequence (point 0 skipped): every coordinate 1/2.
  for (double u : D.unit_point(0)) CHECK(u == 0.5);
  CHECK_THROWS_AS(sa::make_saltelli_design(65, 8), vasotone::InputError);
}

TEST_CASE("sensitivity: Ishigami at N = 4096 within a tolerance set by N, exact values inside the CIs") {
  // The Monte Carlo standard error of these estimators for Ishigami is about 1/sqrt(N) (Saltelli et al.
  // 2010, Fig. 2-3: ~0.015 for S1 at N = 4096); quasi-random points do better. 0.03 = 2/sqrt(N).
  const sa::Spec s = ishigami_spec(4096);
  sa::AnalysisOptions o;
  const sa::Analysis a = sa::run_analysis(s, sa::analytic_model(s), o);
  REQUIRE(a.runs() == 4096 * 5);
  const sa::ExactIndices e = sa::ishigami_exact();
  const sa::Indices& I = a.indices[0];
  for (int i = 0; i < 3; ++i) {
    INFO("x" << i + 1 << ": S1 " << I.S1[i] << " [" << I.S1_low[i] << ", " << I.S1_high[i] << "], ST " << I.ST[i] << " ["
              << I.ST_low[i] << ", " << I.ST_high[i] << "]");
    CHECK(std::abs(I.S1[i] - e.S1[i]) < 2 / std::sqrt(4096.0));
    CHECK(std::abs(I.ST[i] - e.ST[i]) < 2 / std::sqrt(4096.0));
    CHECK(I.S1_low[i] <= e.S1[i]);
    CHECK(e.S1[i] <= I.S1_high[i]);
    CHECK(I.ST_low[i] <= e.ST[i]);
    CHECK(e.ST[i] <= I.ST_high[i]);
  }
}

TEST_CASE("sensitivity: Ishigami estimates converge with N (error falls at least as N^-1/4 from 2^8 to 2^14)") {
  // Monte Carlo gives N^-1/2 (a factor 8 over these N); a factor 4 is asked: a biased estimator stalls.
  std::vector<double> err;
  for (int N : {256, 1024, 4096, 16384}) {
    const sa::Spec s = ishigami_spec(N);
    sa::Spec quick = s;
    quick.estimator.bootstrap = 0;
    err.push_back(max_error(sa::run_analysis(quick, sa::analytic_model(quick), {}).indices[0], sa::ishigami_exact()));
  }
  INFO("max |error| at N = 2^8, 2^10, 2^12, 2^14: " << err[0] << " " << err[1] << " " << err[2] << " " << err[3]);
  CHECK(err[3] < err[0] / 4);
  CHECK(err[3] < 0.02);
}

TEST_CASE("sensitivity: linear model with uniform, normal and log-uniform inputs (S1 = ST = c^2 Var / sum)") {
  const sa::Spec s = sa::read_spec(kSource + "/pipelines/sensitivity/linear.toml", {});
  const sa::ExactIndices e = sa::analytic_exact(s);
  CHECK(e.S1[0] == Approx(0.014780).epsilon(1e-4));
  CHECK(e.S1[1] == Approx(0.709429).epsilon(1e-5));
  const sa::Analysis a = sa::run_analysis(s, sa::analytic_model(s), {});
  const sa::Indices& I = a.indices[0];
  for (int i = 0; i < 3; ++i) {
    INFO("x" << i + 1 << ": S1 " << I.S1[i] << ", ST " << I.ST[i] << ", exact " << e.S1[i]);
    // Additive model: A_B^i - A changes one term only, so ST (Jansen) is exact up to the sampling of
    // Var(x_i); S1 carries the product of f(B) with it, 2/sqrt(N) as for Ishigami.
    CHECK(std::abs(I.S1[i] - e.S1[i]) < 2 / std::sqrt(4096.0));
    CHECK(std::abs(I.ST[i] - e.ST[i]) < 2 / std::sqrt(4096.0));
    CHECK(I.ST_low[i] <= e.ST[i]);
    CHECK(e.ST[i] <= I.ST_high[i]);
  }
}

TEST_CASE("sensitivity: indices do not change when a constant is added to the output") {
  // V(y + c) = V(y) and the indices are ratios of variances; the S1 estimator centres f(B) on the mean of
  // f(A), f(B), so a large c (an output like TAWSS / tau_b ~ 1.3 varying by 0.05) adds no noise. Without the
  // centring, c = 1000 changes S1 of Ishigami at N = 1024 by ~ c / sqrt(N) ~ 10.
  const sa::Spec s = ishigami_spec(1024);
  const sa::SampleModel f = sa::analytic_model(s);
  const sa::SampleModel shifted = [&f](const std::vector<double>& x) { return std::vector<double>{f(x)[0] + 1000.0}; };
  const sa::Analysis a = sa::run_analysis(s, f, {});
  const sa::Analysis b = sa::run_analysis(s, shifted, {});
  for (int i = 0; i < 3; ++i) {
    CHECK(b.indices[0].S1[i] == Approx(a.indices[0].S1[i]).margin(1e-9));
    CHECK(b.indices[0].ST[i] == Approx(a.indices[0].ST[i]).margin(1e-9));
    CHECK(b.indices[0].S1_high[i] - b.indices[0].S1_low[i] == Approx(a.indices[0].S1_high[i] - a.indices[0].S1_low[i]).margin(1e-9));
  }
}

TEST_CASE("sensitivity: bootstrap intervals are reproducible with the seed and change with it") {
  sa::Spec s = ishigami_spec(256);
  const sa::Analysis a = sa::run_analysis(s, sa::analytic_model(s), {});
  const sa::Analysis b = sa::run_analysis(s, sa::analytic_model(s), {});
  CHECK(a.indices[0].S1_low == b.indices[0].S1_low);
  CHECK(a.indices[0].ST_high == b.indices[0].ST_high);
  s.estimator.seed += 1;
  const sa::Analysis c = sa::run_analysis(s, sa::analytic_model(s), {});
  CHECK(a.indices[0].S1 == c.indices[0].S1);
  CHECK(a.indices[0].S1_low != c.indices[0].S1_low);
}

TEST_CASE("sensitivity: the indices do not depend on the number of threads") {
  const sa::Spec s = ishigami_spec(1024);
  sa::AnalysisOptions one, four;
  four.threads = 4;
  const sa::Analysis a = sa::run_analysis(s, sa::analytic_model(s), one);
  const sa::Analysis b = sa::run_analysis(s, sa::analytic_model(s), four);
  CHECK(a.y == b.y);
  CHECK(a.indices[0].S1 == b.indices[0].S1);
  CHECK(a.indices[0].ST_low == b.indices[0].ST_low);
}

TEST_CASE("sensitivity: an interrupted analysis resumes from its checkpoint and gives identical indices") {
  const std::string dir = tmp_dir("resume");
  sa::Spec s = ishigami_spec(512);
  const sa::Analysis whole = sa::run_analysis(s, sa::analytic_model(s), {});
  // The first attempt "dies" at run 1000 (a failure under on_failure = stop ends it like a kill would:
  // the runs finished so far are in the checkpoint); a partial line is appended as a kill would leave it.
  sa::AnalysisOptions o;
  o.checkpoint = dir + "/checkpoint.txt";
  o.threads = 2;
  const sa::SampleModel good = sa::analytic_model(s);
  sa::SampleModel dying = [&good](const std::vector<double>& x) -> std::vector<double> {
    static std::atomic<int> calls{0};
    if (++calls > 1000) throw vasotone::SolverError("killed");
    return good(x);
  };
  CHECK_THROWS_AS(sa::run_analysis(s, dying, o), vasotone::SolverError);
  {
    std::ofstream f(o.checkpoint, std::ios::app);
    f << "2559 ok 0.12";  // no newline: cut by the kill
  }
  // The failure recorded in the checkpoint would stop a "stop" analysis again: drop that record the way a
  // killed process (which records nothing for the run it was in) would.
  {
    std::ifstream in(o.checkpoint);
    std::string text, line;
    while (std::getline(in, line))
      if (line.find(" failed ") == std::string::npos) text += line + "\n";
    text.pop_back();
    std::ofstream(o.checkpoint) << text;
  }
  const sa::Analysis resumed = sa::run_analysis(s, good, o);
  CHECK(resumed.resumed >= 999);
  CHECK(resumed.resumed < resumed.runs());
  CHECK(resumed.y == whole.y);
  CHECK(resumed.indices[0].S1 == whole.indices[0].S1);
  CHECK(resumed.indices[0].ST_high == whole.indices[0].ST_high);
  // A second resume has everything; a different spec refuses the checkpoint.
  CHECK(sa::run_analysis(s, good, o).resumed == s.base_samples * 5);
  sa::Spec other = s;
  other.ishigami_b = 0.2;
  CHECK_THROWS_WITH(sa::run_analysis(other, good, o), Catch::Contains("belongs to another analysis"));
  // A larger N reuses the runs of the smaller one (same run numbering).
  sa::Spec bigger = s;
  bigger.base_samples = 1024;
  CHECK(sa::run_analysis(bigger, good, o).resumed == 512 * 5);
  // The content of every other input keys it too (issue 27): a changed file is refused by name, the rest not named.
  sa::AnalysisOptions csv = o;
  csv.inputs = {{"the file heart.waveform_csv = in.csv", "00000000000000aa"}};
  CHECK_THROWS_WITH(
      sa::run_analysis(s, good, csv),
      Catch::Contains("differs in the file heart.waveform_csv = in.csv;") && !Catch::Contains("Ishigami"));
  const std::string fresh = dir + "/csv.txt";
  csv.checkpoint = fresh;
  CHECK(sa::run_analysis(s, good, csv).resumed == 0);
  CHECK(sa::run_analysis(s, good, csv).resumed == s.base_samples * 5);
  csv.inputs[0].second = "00000000000000bb";
  CHECK_THROWS_WITH(sa::run_analysis(s, good, csv),
                    Catch::Contains("differs in the file heart.waveform_csv = in.csv;"));
  // Records are parsed strictly: a value that is not a finite decimal number is refused naming the line.
  for (const char* bad : {"garbage", "-", "0x10", "nan", "1e999"}) {
    std::ofstream(o.checkpoint, std::ios::app) << "\n3 ok " << bad << "\n";
    CHECK_THROWS_WITH(sa::run_analysis(s, good, o),
                      Catch::Contains("line ") && Catch::Contains(std::string("'") + bad + "'"));
    std::ifstream in(o.checkpoint);
    std::string text, line;
    while (std::getline(in, line))
      if (!line.empty() && line != std::string("3 ok ") + bad) text += line + "\n";
    std::ofstream(o.checkpoint) << text;
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("sensitivity: a failing run stops the analysis, or its base row is excluded and counted") {
  sa::Spec s = ishigami_spec(256);
  const sa::SampleModel good = sa::analytic_model(s);
  const sa::SampleModel bad = [&good](const std::vector<double>& x) -> std::vector<double> {
    if (x[0] > 3.0) throw vasotone::SolverError("no convergence");
    if (x[0] < -3.0) return {std::nan("")};
    return good(x);
  };
  CHECK_THROWS_WITH(sa::run_analysis(s, bad, {}), Catch::Contains("failed: ") && Catch::Contains("base row"));
  s.on_failure = vasotone::OnFailure::Exclude;
  const sa::Analysis a = sa::run_analysis(s, bad, {});
  CHECK(a.failed > 0);
  CHECK(a.excluded_rows > 0);
  CHECK(a.indices[0].rows == 256 - a.excluded_rows);
  // The estimate is exactly the one on the remaining rows: no NaN, nothing imputed.
  std::vector<double> y = a.y;
  for (double& v : y)
    if (!std::isfinite(v)) v = 0;
  const sa::Indices direct = sa::estimate(3, 256, y, a.use_row, s.estimator);
  CHECK(direct.S1 == a.indices[0].S1);
  for (double v : a.indices[0].S1) CHECK(std::isfinite(v));
}

TEST_CASE("sensitivity: spec errors name the key") {
  const std::string dir = tmp_dir("spec");
  auto write = [&](const std::string& text) {
    std::ofstream(dir + "/s.toml") << text;
    return dir + "/s.toml";
  };
  CHECK_THROWS_WITH(sa::read_spec(write("[sensitivity]\nmodel = \"foo\"\n"), {}), Catch::Contains("sensitivity.model"));
  CHECK_THROWS_WITH(sa::read_spec(write("[sensitivity]\nbase_samples = 1\nmodel=\"ishigami\"\n"), {}),
                    Catch::Contains("base_samples"));
  CHECK_THROWS_WITH(sa::read_spec(write("[sensitivity]\nscenario = \"x.toml\"\n[[parameters]]\nkey = \"heart.rate_bpm\"\n"
                                        "distribution = \"log-uniform\"\nlow = 0\nhigh = 1\n[[outputs]]\nname=\"a\"\nexpression=\"1\"\n"),
                                  {}),
                    Catch::Contains("parameters[0] 'heart.rate_bpm'") && Catch::Contains("0 < low < high"));
  CHECK_THROWS_WITH(sa::read_spec(write("[sensitivity]\nmodel=\"ishigami\"\nbogus = 1\n"), {}), Catch::Contains("bogus"));
  CHECK(sa::read_spec(write("[sensitivity]\nmodel=\"ishigami\"\n"), {"sensitivity.base_samples=64"}).base_samples == 64);
  std::filesystem::remove_all(dir);
}
