// common/polygon.h: the shoelace area against closed forms (a rectangle, a triangle, regular n-gons), its sign
// under reversed orientation, and its invariance under translation (the sum is not translation-invariant term by
// term, only in total).
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "common/polygon.h"

using vasotone::signed_area;
using vasotone::twice_signed_area;

TEST_CASE("polygon: shoelace area of a rectangle and a triangle, signed by orientation", "[polygon]") {
  Eigen::Matrix2Xd x(2, 4);
  x << 0, 3, 3, 0,  //
      0, 0, 2, 2;
  CHECK(signed_area(x, {0, 1, 2, 3}) == Approx(6.0).epsilon(1e-15));
  CHECK(signed_area(x, {3, 2, 1, 0}) == Approx(-6.0).epsilon(1e-15));
  CHECK(signed_area(x, {0, 1, 2}) == Approx(3.0).epsilon(1e-15));
  CHECK(twice_signed_area(3, [&](std::size_t k) { return x.col(static_cast<int>(k)); }) == Approx(6.0));
}

TEST_CASE("polygon: regular n-gons (n/2) r^2 sin(2 pi / n), translated far from the origin", "[polygon]") {
  for (int n : {3, 7, 64, 1000}) {
    const double r = 0.0123, cx = 0.7, cy = -1.9;
    Eigen::Matrix2Xd x(2, n);
    std::vector<int> ring(n);
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      x(0, k) = cx + r * std::cos(a);
      x(1, k) = cy + r * std::sin(a);
      ring[k] = k;
    }
    const double exact = 0.5 * n * r * r * std::sin(2 * M_PI / n);
    CHECK(std::abs(signed_area(x, ring) - exact) <= 1e-9 * exact);  // cancellation: terms ~ |c|^2
  }
}
