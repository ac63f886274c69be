// Sobol' sequence (runtime/analysis/sobol.h): the published first points, the net property of base-2 digital
// sequences, and the L2-star discrepancy against random points.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "common/errors.h"
#include "runtime/analysis/sobol.h"

using vasotone::SobolSequence;

TEST_CASE("Sobol: the first 16 points of the 2-D sequence are the published ones") {
  // Joe & Kuo (2008), the 2-D output of their sobol.cc with new-joe-kuo-6.21201 (also Bratley & Fox 1988).
  const double expected[16][2] = {{0, 0},           {0.5, 0.5},       {0.75, 0.25},     {0.25, 0.75},
                                  {0.375, 0.375},   {0.875, 0.875},   {0.625, 0.125},   {0.125, 0.625},
                                  {0.1875, 0.3125}, {0.6875, 0.8125}, {0.9375, 0.0625}, {0.4375, 0.5625},
                                  {0.3125, 0.1875}, {0.8125, 0.6875}, {0.5625, 0.4375}, {0.0625, 0.9375}};
  SobolSequence s(2);
  double x[2];
  for (const auto& e : expected) {
    s.next(x);
    CHECK(x[0] == e[0]);
    CHECK(x[1] == e[1]);
  }
}

TEST_CASE("Sobol: dimensions 3..5 of the first points follow the Joe-Kuo direction numbers") {
  // Dimension 3 (x^2 + x + 1, m = 1, 3) and 4 (x^3 + x + 1, m = 1, 3, 1), points 1..4 by hand:
  // v_1 = 1/2, v_2 = 3/4; point 1 = v_1, point 2 = v_1 ^ v_2, point 3 = v_2.
  SobolSequence s(4);
  double x[4];
  s.next(x);
  s.next(x);
  CHECK(x[2] == 0.5);
  CHECK(x[3] == 0.5);
  s.next(x);
  CHECK(x[2] == 0.25);
  CHECK(x[3] == 0.25);
  s.next(x);
  CHECK(x[2] == 0.75);
  CHECK(x[3] == 0.75);
}

TEST_CASE("Sobol: point(k) equals the k-th next() in every dimension") {
  SobolSequence s(SobolSequence::kMaxDimension);
  std::vector<double> a(SobolSequence::kMaxDimension), b(a.size());
  for (std::uint64_t k = 0; k < 3000; ++k) {
    s.next(a.data());
    s.point(k, b.data());
    REQUIRE(a == b);
  }
}

TEST_CASE("Sobol: the first 2^m points are a (0, m, 2)-net in dimensions 1-2 and stratify every 1-D projection") {
  // A digital (t, s)-sequence in base 2: for dims 1-2 t = 0, so every elementary box [i/2^a, (i+1)/2^a) x
  // [j/2^b, (j+1)/2^b) with a + b = m holds exactly one of the first 2^m points; each coordinate alone
  // puts exactly one point in each interval of length 2^-m.
  const int m = 10, n = 1 << m, d = 64;
  SobolSequence s(d);
  std::vector<std::vector<double>> x(n, std::vector<double>(d));
  for (auto& p : x) s.next(p.data());
  for (int a = 0; a <= m; ++a) {
    const int b = m - a;
    std::vector<int> count(n, 0);
    for (const auto& p : x) ++count[(static_cast<int>(p[0] * (1 << a)) << b) + static_cast<int>(p[1] * (1 << b))];
    REQUIRE(std::all_of(count.begin(), count.end(), [](int c) { return c == 1; }));
  }
  for (int j = 0; j < d; ++j) {
    std::vector<int> count(n, 0);
    for (const auto& p : x) ++count[static_cast<int>(p[j] * n)];
    REQUIRE(std::all_of(count.begin(), count.end(), [](int c) { return c == 1; }));
  }
}

namespace {
// L2-star discrepancy by Warnock's formula.
double l2_star(const std::vector<std::vector<double>>& x) {
  const double n = static_cast<double>(x.size());
  const int d = static_cast<int>(x[0].size());
  double s1 = 0, s2 = 0;
  for (const auto& p : x) {
    double q = 1;
    for (double v : p) q *= (1 - v * v);
    s1 += q;
  }
  for (const auto& p : x)
    for (const auto& r : x) {
      double q = 1;
      for (int k = 0; k < d; ++k) q *= 1 - std::max(p[k], r[k]);
      s2 += q;
    }
  return std::sqrt(std::pow(3.0, -d) - std::pow(2.0, 1 - d) / n * s1 + s2 / (n * n));
}
}  // namespace

TEST_CASE("Sobol: L2-star discrepancy below that of random points, most in low dimensions") {
  // E[T^2] of n independent uniform points is (2^-d - 3^-d) / n. The unscrambled Sobol' points beat it by far in
  // 2-D; in 8-D at n = 1024 the anchored L2-star measure is dominated by the box at the origin and the margin
  // is smaller (Morokoff & Caflisch 1994). The 8-D value is also the one scipy.stats.qmc.discrepancy(...,
  // method="L2-star") gives for the same points (scipy 1.10, Sobol(8, scramble=False), points 1..1024): an
  // independent implementation of both the sequence and the formula.
  const struct {
    int d;
    double ratio;
  } cases[] = {{2, 0.15}, {4, 0.3}, {8, 0.75}};
  const int n = 1024;
  for (const auto& c : cases) {
    SobolSequence s(c.d);
    std::vector<std::vector<double>> x(n, std::vector<double>(c.d));
    s.next(x[0].data());  // skip the origin, as the Saltelli design does
    for (auto& p : x) s.next(p.data());
    const double sobol = l2_star(x);
    const double random_rms = std::sqrt((std::pow(2.0, -c.d) - std::pow(3.0, -c.d)) / n);
    INFO("d = " << c.d << ": Sobol L2* = " << sobol << ", random rms = " << random_rms);
    CHECK(sobol < c.ratio * random_rms);
    if (c.d == 8) CHECK(sobol == Approx(0.0011719186455518052).epsilon(1e-9));
  }
}

TEST_CASE("Sobol: high dimensions equal scipy's Joe-Kuo sequence") {
  // scipy.stats.qmc.Sobol(128, scramble=False).random(1024), rows 1000 and 1023, columns 9, 31, 63, 100, 127
  // (scipy 1.10 embeds the same new-joe-kuo-6.21201 direction numbers; an independent implementation).
  const int cols[] = {9, 31, 63, 100, 127};
  const double row1000[] = {0.0693359375, 0.1455078125, 0.4462890625, 0.7685546875, 0.5439453125};
  const double row1023[] = {0.8505859375, 0.6142578125, 0.0400390625, 0.2373046875, 0.7001953125};
  SobolSequence s(128);
  std::vector<double> x(128);
  for (int k = 0; k < 5; ++k) {
    s.point(1000, x.data());
    CHECK(x[cols[k]] == row1000[k]);
    s.point(1023, x.data());
    CHECK(x[cols[k]] == row1023[k]);
  }
}

TEST_CASE("Sobol: dimension out of range is an input error") {
  CHECK_THROWS_AS(SobolSequence(0), vasotone::InputError);
  CHECK_THROWS_AS(SobolSequence(SobolSequence::kMaxDimension + 1), vasotone::InputError);
}
