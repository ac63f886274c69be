// offline/sweep: the Eq. 27 fit (recovery of known coefficients, optimality against a brute-force grid,
// c > 0), the sweep driver (points, monotone area, model left unloaded) and the VTU writer (re-read).
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "common/errors.h"
#include "common/units.h"
#include "offline/sweep/pressure_sweep.h"
#include "offline/sweep/vtu.h"
#include "tests/offline/fe/test_law.h"

using namespace vasotone;
using namespace vasotone::offline;

namespace {
std::vector<double> sweep_pressures() {
  std::vector<double> p;
  for (int k = 0; k <= 10; ++k) p.push_back(25.0 * k * units::mmHg);
  return p;
}
std::vector<double> sample(const Surrogate& s, const std::vector<double>& p) {
  std::vector<double> a;
  for (double x : p) a.push_back(s.area(x));
  return a;
}
// Brute-force reference: least squares over a dense (b, c) grid with (a, d) solved exactly.
double grid_rms(const std::vector<double>& p, const std::vector<double>& A) {
  double best = 1e300;
  const int n = static_cast<int>(p.size());
  for (int ib = 0; ib <= 300; ++ib) {
    const double b = std::pow(10.0, -4.0 + 6.0 * ib / 300.0);
    for (int ic = 0; ic <= 300; ++ic) {
      const double c = std::pow(10.0, -2.0 + 5.0 * ic / 300.0) * units::mmHg;
      double s = 0, ss = 0, y = 0, sy = 0;
      std::vector<double> g(n);
      for (int i = 0; i < n; ++i) {
        g[i] = 1.0 / (1.0 + std::exp(-b * (p[i] / c - 1.0)));
        s += g[i], ss += g[i] * g[i], y += A[i], sy += g[i] * A[i];
      }
      const double det = ss * n - s * s;
      if (!(std::abs(det) > 1e-14)) continue;
      const double a = (sy * n - s * y) / det, d = (ss * y - s * sy) / det;
      double sse = 0;
      for (int i = 0; i < n; ++i) sse += std::pow(a * g[i] + d - A[i], 2);
      best = std::min(best, std::sqrt(sse / n));
    }
  }
  return best;
}
}  // namespace

TEST_CASE("Eq. 27 fit recovers Table 4's well-posed rows from exact samples", "[sweep][fit]") {
  const double rows[3][4] = {{1.483, 2.696, 95.625, 0.306}, {1.749, 1.669, 73.509, 0.273}, {2.864, 0.274, 17.008, -0.476}};
  for (const auto& r : rows) {
    const Surrogate s = Surrogate::from_paper_units(r[0], r[1], r[2], r[3]);
    const auto p = sweep_pressures();
    const SurrogateFit f = fit_surrogate(p, sample(s, p));
    INFO("row a=" << r[0] << " fitted a=" << f.surrogate.coefficients.a / units::cm2 << " b=" << f.surrogate.coefficients.b
                  << " c=" << f.surrogate.coefficients.c / units::mmHg << " d=" << f.surrogate.coefficients.d / units::cm2);
    CHECK(f.rms < 1e-9 * units::cm2);
    CHECK(f.surrogate.coefficients.a == Approx(s.coefficients.a).epsilon(1e-4));
    CHECK(f.surrogate.coefficients.b == Approx(s.coefficients.b).epsilon(1e-4));
    CHECK(f.surrogate.coefficients.c == Approx(s.coefficients.c).epsilon(1e-4));
    CHECK(f.surrogate.coefficients.d == Approx(s.coefficients.d).margin(1e-4 * units::cm2));
  }
}

TEST_CASE("Eq. 27 fit: nearly degenerate row (Table 4, lambda_a = 1.3) reproduces the curve", "[sweep][fit]") {
  const Surrogate s = Surrogate::from_paper_units(3.463, 0.013, 0.748, -0.765);
  const auto p = sweep_pressures();
  const SurrogateFit f = fit_surrogate(p, sample(s, p));
  CHECK(f.surrogate.coefficients.c > 0);
  CHECK(f.rms < 1e-6 * units::cm2);
  // Between the samples too (the coefficients themselves are poorly determined here).
  for (double x = 0; x <= 250; x += 5)
    CHECK(f.surrogate.area(x * units::mmHg) == Approx(s.area(x * units::mmHg)).epsilon(1e-5));
}

TEST_CASE("Eq. 27 fit is at least as good as a brute-force (b, c) grid, with c > 0", "[sweep][fit]") {
  const auto p = sweep_pressures();
  std::mt19937 rng(17);
  std::normal_distribution<double> noise(0.0, 0.01 * units::cm2);
  std::vector<std::vector<double>> cases;
  // Noisy samples of a Table 4 row.
  auto A = sample(Surrogate::from_paper_units(1.749, 1.669, 73.509, 0.273), p);
  for (double& a : A) a += noise(rng);
  cases.push_back(A);
  // A curve whose unconstrained best fit has its centre at negative pressure (c < 0 not allowed):
  // A = 1 cm^2 / (1 + exp(-(p + 40 mmHg) / 30 mmHg)) + 1 cm^2.
  std::vector<double> B;
  for (double x : p) B.push_back(units::cm2 / (1.0 + std::exp(-(x + 40 * units::mmHg) / (30 * units::mmHg))) + units::cm2);
  cases.push_back(B);
  // A straight line (the sigmoid degenerates).
  std::vector<double> C;
  for (double x : p) C.push_back(units::cm2 * (1.0 + x / (250 * units::mmHg)));
  cases.push_back(C);
  for (const auto& data : cases) {
    const SurrogateFit f = fit_surrogate(p, data);
    const double ref = grid_rms(p, data);
    INFO("fit rms " << f.rms / units::cm2 << " cm2, grid rms " << ref / units::cm2 << " cm2, c = "
                    << f.surrogate.coefficients.c / units::mmHg << " mmHg");
    CHECK(f.surrogate.coefficients.c > 0);
    // Slack 1e-8 cm^2: a degenerate limit (the straight line) is approached, not attained, by both.
    CHECK(f.rms <= ref * (1 + 1e-6) + 1e-8 * units::cm2);
  }
}

TEST_CASE("Eq. 27 fit rejects bad input", "[sweep][fit]") {
  CHECK_THROWS_AS(fit_surrogate({0, 1, 2}, {1, 2, 3}), InputError);
  CHECK_THROWS_AS(fit_surrogate({0, 1, 2, 3}, {1, 2, 3}), InputError);
}

namespace {
Parameters fit_params() {
  Parameters p;
  p.geometry.mesh_circumferential = 24;
  p.geometry.mesh_radial_media = 2;
  p.geometry.mesh_radial_adventitia = 1;
  return p;
}
TissueLaws fit_laws() {
  TissueLaws l;
  l.law[0] = std::make_shared<testing::TestLaw>(10e3, 40e3);
  l.law[1] = l.law[2] = std::make_shared<testing::TestLaw>(10e3, 0.0);
  l.bulk_modulus = tissue_bulk_moduli(fit_params());
  return l;
}
}  // namespace

TEST_CASE("pressure sweep: n_p + 1 points, increasing area, model left unloaded", "[sweep]") {
  const Parameters p = fit_params();
  CrossSectionModel model(p, build_mesh(p.geometry, p.calcification), fit_laws());
  const auto state = uniform_active_state(p, model.mesh(), 0.8);
  SweepParams sp;
  sp.max_pressure = 100 * units::mmHg;
  sp.steps = 5;
  std::vector<double> observed;
  const SweepResult r = pressure_sweep(model, state, sp, [&](int k, double pr, const CrossSectionModel& m) {
    CHECK(m.pressure() == pr);
    CHECK(k == static_cast<int>(observed.size()));
    observed.push_back(m.lumen_area());
  });
  REQUIRE(r.pressure.size() == 6);
  CHECK(r.pressure.back() == sp.max_pressure);
  for (std::size_t k = 0; k < r.area.size(); ++k) CHECK(observed[k] == r.area[k]);
  for (std::size_t k = 1; k < r.area.size(); ++k) CHECK(r.area[k] > r.area[k - 1]);
  CHECK(model.pressure() == 0.0);
  CHECK(model.lumen_area() == Approx(r.area.front()).epsilon(1e-12));
  CHECK(r.newton_iterations > 0);
  CHECK(r.fit.rms < 0.02 * (r.area.back() - r.area.front()));
}

TEST_CASE("VTU output: well-formed, current coordinates, fields and extra fields", "[sweep][vtu]") {
  const Parameters p = fit_params();
  CrossSectionModel model(p, build_mesh(p.geometry, p.calcification), fit_laws());
  const auto& m = model.mesh();
  model.solve(50 * units::mmHg, uniform_active_state(p, m, 0.8));
  const std::string path = "vtu_test_output.vtu";
  VtuExtraFields extra;
  extra.cell_scalars["C_NO"] = std::vector<double>(m.num_elements(), 1.5);
  write_vtu(path, model, extra);
  std::ifstream in(path);
  REQUIRE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  CHECK(text.find("NumberOfPoints=\"" + std::to_string(m.num_nodes()) + "\"") != std::string::npos);
  CHECK(text.find("NumberOfCells=\"" + std::to_string(m.num_elements()) + "\"") != std::string::npos);
  for (const char* name : {"displacement", "lambda_a", "lambda_s", "lambda_theta", "cauchy", "tissue", "C_NO", "sigma_theta_smc"})
    CHECK(text.find(std::string("Name=\"") + name + "\"") != std::string::npos);
  // Opening and closing tags balance.
  auto count = [&](const std::string& s) {
    std::size_t n = 0;
    for (std::size_t pos = text.find(s); pos != std::string::npos; pos = text.find(s, pos + 1)) ++n;
    return n;
  };
  CHECK(count("<DataArray") == count("</DataArray>"));
  CHECK(count("<Piece") == 1);
  CHECK(count("</VTKFile>") == 1);
  // The first point is the current position of node 0.
  const std::size_t pos = text.find("Name=\"Points\"");
  std::istringstream nums(text.substr(text.find('>', pos) + 1));
  double x, y, z;
  nums >> x >> y >> z;
  const Eigen::Matrix2Xd cur = model.current_nodes();
  CHECK(x == Approx(cur(0, 0)).epsilon(1e-9));
  CHECK(y == Approx(cur(1, 0)).margin(1e-12));
  CHECK(z == 0.0);
  extra.cell_scalars["bad"] = std::vector<double>(3, 0.0);
  CHECK_THROWS_AS(write_vtu(path, model, extra), std::invalid_argument);
  std::remove(path.c_str());
}
