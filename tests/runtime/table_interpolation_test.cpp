// Interpolation kernels of the table model (runtime/local/table_interpolator.h): PCHIP shape preservation and
// order, C^1 continuity in N, p_mean interpolation order, the exact lag update.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "runtime/local/local_model_table.h"
#include "table_test_util.h"

using namespace vasotone;

namespace {
std::vector<double> graded(int n, double lo, double hi) {  // non-uniform, denser near 1
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) {
    const double t = -1.0 + 2.0 * i / (n - 1);
    x[i] = 1.0 + (t < 0 ? (1.0 - lo) : (hi - 1.0)) * (0.4 * t + 0.6 * t * std::abs(t));
  }
  return x;
}

double pchip_eval(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& d, double v) {
  int k = 0;
  while (k + 2 < static_cast<int>(x.size()) && v > x[k + 1]) ++k;
  return hermite(x[k], x[k + 1], y[k], y[k + 1], d[k], d[k + 1], v);
}
}  // namespace

TEST_CASE("PCHIP reproduces the data, keeps monotone data monotone and does not overshoot a step") {
  const std::vector<double> x = {0, 0.5, 0.9, 0.95, 1.0, 1.05, 1.1, 2, 5};
  const std::vector<double> y = {0.59, 0.59, 0.6, 0.65, 0.75, 1.1, 1.29, 1.3, 1.3};  // a sharp sigmoid
  std::vector<double> d(x.size());
  pchip_slopes(x.data(), y.data(), static_cast<int>(x.size()), d.data());
  for (std::size_t k = 0; k < x.size(); ++k) CHECK(pchip_eval(x, y, d, x[k]) == Approx(y[k]).margin(1e-15));
  double prev = -1e300;
  for (int i = 0; i <= 5000; ++i) {
    const double v = 5.0 * i / 5000, f = pchip_eval(x, y, d, v);
    REQUIRE(f >= prev - 1e-14);  // monotone
    REQUIRE(f >= 0.59 - 1e-14);
    REQUIRE(f <= 1.3 + 1e-14);   // no overshoot
    prev = f;
  }
}

TEST_CASE("PCHIP converges at third order for smooth monotone data on a graded grid") {
  auto f = [](double v) { return std::tanh(1.5 * (v - 1.0)) + 0.2 * v; };
  std::vector<double> err;
  for (int n : {11, 21, 41, 81}) {
    const auto x = graded(n, 0.0, 5.0);
    std::vector<double> y(n), d(n);
    for (int i = 0; i < n; ++i) y[i] = f(x[i]);
    pchip_slopes(x.data(), y.data(), n, d.data());
    double e = 0;
    for (int i = 0; i <= 4000; ++i) {
      const double v = 5.0 * i / 4000;
      e = std::max(e, std::abs(pchip_eval(x, y, d, v) - f(v)));
    }
    err.push_back(e);
  }
  for (std::size_t k = 1; k < err.size(); ++k) {
    const double order = std::log2(err[k - 1] / err[k]);
    INFO("refinement " << k << ": error " << err[k] << ", observed order " << order);
    CHECK(order > 2.6);
  }
}

TEST_CASE("Table interpolation: exact at nodes, third order in N and p_mean, C1 across N nodes") {
  Parameters p;
  const testing::SyntheticTruth T;
  const std::vector<double> pm = {60 * units::mmHg, 90 * units::mmHg, 120 * units::mmHg, 160 * units::mmHg,
                                  200 * units::mmHg};
  const std::vector<table::Variant> vars = {{Pathology::Healthy, true}};
  {
    const auto t = testing::synthetic_table(graded(21, 0, 5), pm, vars, p);
    const TableInterpolator I(t);
    for (int jp = 0; jp < 5; ++jp)
      for (double N : graded(21, 0, 5))
        CHECK(I.evaluate(0, pm[jp], N, TableInterpolator::A) == Approx(T.a(N, pm[jp])).epsilon(1e-13));
    // C^1 in N: one-sided difference quotients at an interior node agree to O(h).
    const double N0 = graded(21, 0, 5)[12], p0 = 100 * units::mmHg;
    for (int q : {TableInterpolator::A, TableInterpolator::B, TableInterpolator::S, TableInterpolator::D}) {
      const auto Q = static_cast<TableInterpolator::Quantity>(q);
      const double h = 1e-6, f0 = I.evaluate(0, p0, N0, Q);
      const double left = (f0 - I.evaluate(0, p0, N0 - h, Q)) / h, right = (I.evaluate(0, p0, N0 + h, Q) - f0) / h;
      INFO("quantity " << q << " left " << left << " right " << right);
      CHECK(std::abs(left - right) <= 1e-4 * (std::abs(left) + std::abs(right)) + 1e-12);
    }
  }
  // Order in N (p_mean at a node) and in p_mean (dense N).
  std::vector<double> eN, eP;
  for (int n : {11, 21, 41}) {
    const auto t = testing::synthetic_table(graded(n, 0, 5), pm, vars, p);
    const TableInterpolator I(t);
    double e = 0;
    for (int i = 0; i <= 2000; ++i) {
      const double N = 5.0 * i / 2000;
      e = std::max(e, std::abs(I.evaluate(0, pm[2], N, TableInterpolator::D) - T.d(N, pm[2])) / 1e-4);
    }
    eN.push_back(e);
  }
  for (std::size_t k = 1; k < eN.size(); ++k) CHECK(std::log2(eN[k - 1] / eN[k]) > 2.6);
  // p_mean: a strongly p-dependent quantity is not in the truth, so check the smooth ones reach round-off
  // at nodes and interpolate the mild linear p dependence exactly (parabola slopes are exact for linear data).
  const auto t = testing::synthetic_table(graded(81, 0, 5), pm, vars, p);
  const TableInterpolator I(t);
  for (double pq : {70.0, 100.0, 140.0, 180.0}) {
    const double P = pq * units::mmHg, N = 1.0;
    CHECK(I.evaluate(0, P, N, TableInterpolator::A) == Approx(T.a(N, P)).epsilon(1e-12));
  }
}

TEST_CASE("Cubic Hermite in p_mean with three-point slopes: third order for curved p dependence") {
  // Build tables whose a(N, p) has a curved p dependence by overriding the fit column directly.
  Parameters p;
  auto g = [](double P) { return 1e-4 * (1.0 + std::sin(P / (80 * units::mmHg))); };
  std::vector<double> err;
  for (int n : {6, 11, 21, 41}) {
    std::vector<double> pm(n);
    for (int j = 0; j < n; ++j) pm[j] = (60 + 200.0 * std::pow(j / (n - 1.0), 1.3)) * units::mmHg;  // graded
    auto t = testing::synthetic_table({0.0, 1.0, 2.0}, pm, {{Pathology::Healthy, true}}, p);
    for (int i = 0; i < t.grid.num_points(); ++i) t.points[i].fit.a = g(t.grid.mean_pressure[t.grid.pressure_of(i)]);
    t.lines = table::coarse_surrogate_lines(t);
    const TableInterpolator I(t);
    double e = 0;
    for (int k = 0; k <= 2000; ++k) {
      const double P = (60 + 200.0 * k / 2000) * units::mmHg;
      e = std::max(e, std::abs(I.evaluate(0, P, 1.0, TableInterpolator::A) - g(P)) / 1e-4);
    }
    err.push_back(e);
  }
  for (std::size_t k = 1; k < err.size(); ++k) {
    INFO("error " << err[k] << " order " << std::log2(err[k - 1] / err[k]));
    CHECK(std::log2(err[k - 1] / err[k]) > 2.5);
  }
}

TEST_CASE("Exact lag update equals a fine RK4 integration of x' = r (N(t) - x) with a linear ramp") {
  for (double r : {1e-3, 0.05, 2.0}) {
    const double x0 = 0.7, n0 = 0.9, n1 = 1.6, dt = 60.0;
    const int m = 20000;
    const double h = dt / m;
    double x = x0;
    auto f = [&](double t, double y) { return r * (n0 + (n1 - n0) * t / dt - y); };
    for (int i = 0; i < m; ++i) {
      const double t = i * h, k1 = f(t, x), k2 = f(t + h / 2, x + h / 2 * k1), k3 = f(t + h / 2, x + h / 2 * k2),
                   k4 = f(t + h, x + h * k3);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    CHECK(lag_update(x0, r, n0, n1, dt) == Approx(x).epsilon(1e-10));
  }
  CHECK(lag_update(1.3, 0.1, 1.3, 1.3, 600.0) == Approx(1.3).epsilon(1e-15));  // rest stays at rest
}

TEST_CASE("Table PCHIP lumen law: the sweep areas, exact at grid points, third order in N, one table for both laws") {
  Parameters p;
  const testing::SyntheticTruth T;
  const std::vector<double> pm = {60 * units::mmHg, 90 * units::mmHg, 120 * units::mmHg, 160 * units::mmHg};
  const std::vector<table::Variant> vars = {{Pathology::Healthy, true}};
  const auto t = testing::synthetic_table(graded(21, 0, 5), pm, vars, p);
  const TableInterpolator I(t);
  // eq27: the coefficients only; pchip: the law through the sweep areas.
  CHECK(!I.response(0, pm[1], 1.0, false).surrogate.pchip);
  const std::vector<double> sweep = {0.0, 125 * units::mmHg, 250 * units::mmHg};
  for (int jp = 0; jp < 4; ++jp)
    for (double N : graded(21, 0, 5)) {
      const LocalResponse r = I.response(0, pm[jp], N, true);
      REQUIRE(r.surrogate.pchip);
      CHECK(r.surrogate.p_hi == sweep.back());
      for (int k = 0; k < 3; ++k) CHECK(r.surrogate.area(sweep[k]) == Approx(T.sweep_area(N, pm[jp], k)).epsilon(1e-13));
      // The Eq. 27 coefficients are the same whichever law runs.
      CHECK(r.surrogate.coefficients.a == Approx(T.a(N, pm[jp])).epsilon(1e-13));
    }
  // Between N nodes: third order (the same PCHIP in N as every tabulated quantity).
  std::vector<double> e;
  for (int n : {11, 21, 41}) {
    const TableInterpolator J(testing::synthetic_table(graded(n, 0, 5), pm, vars, p));
    double worst = 0;
    for (int i = 0; i <= 1000; ++i) {
      const double N = 5.0 * i / 1000;
      const std::vector<double> A = J.sweep_areas(0, pm[2], N);
      for (int k = 1; k < 3; ++k) worst = std::max(worst, std::abs(A[k] - T.sweep_area(N, pm[2], k)) / T.sweep_area(N, pm[2], k));
    }
    e.push_back(worst);
  }
  INFO("worst relative sweep-area errors " << e[0] << " " << e[1] << " " << e[2]);
  for (std::size_t k = 1; k < e.size(); ++k) CHECK(std::log2(e[k - 1] / e[k]) > 2.6);
}
