// The Eq. 27 coefficient type (common/surrogate.h Eq27): values against Eq. 27 evaluated by hand, and the named
// conversions to the table's layouts (the slope form (a, b, s = b/c, d) the runtime interpolates, the /points/fit
// array (a, b, c, d)) and back.
#include <catch2/catch.hpp>

#include <cmath>

#include "common/surrogate.h"
#include "common/units.h"

using namespace vasotone;

namespace {
constexpr double cm2_per_mmHg = units::cm2 / units::mmHg;
}

TEST_CASE("Eq27: Table 4's basal row against Eq. 27 by hand") {
  // a = 1.749 cm^2, b = 1.669, c = 73.509 mmHg, d = 0.273 cm^2 (paper Table 4, lambda_a = 0.75).
  const Eq27 e = Eq27::table4_basal();
  CHECK(e.a == Approx(1.749e-4).epsilon(1e-14));
  CHECK(e.c == Approx(73.509 * 133.322387415).epsilon(1e-14));
  // p = c: A = a / (1 + e^0) + d = 1.749 / 2 + 0.273 = 1.1475 cm^2; dA/dp = a b / (4 c) = 2.919081 / 294.036
  // = 0.00992763 cm^2/mmHg.
  CHECK(e.area(e.c) / units::cm2 == Approx(1.1475).epsilon(1e-13));
  CHECK(e.darea_dp(e.c) / cm2_per_mmHg == Approx(2.919081 / 294.036).epsilon(1e-13));
  // p = 0: A = a / (1 + e^b) + d with e^1.669 = e^1.6 e^0.069 = 4.953032 * 1.071436 = 5.306858:
  // 1.749 / 6.306858 + 0.273 = 0.550317 cm^2. p = 2c: a / (1 + e^-b) + d = a + 2 d - A(0) = 1.744683 cm^2.
  CHECK(e.area(0.0) / units::cm2 == Approx(0.550317).epsilon(2e-6));
  CHECK(e.area(2 * e.c) / units::cm2 == Approx(1.749 + 2 * 0.273 - 0.550317).epsilon(2e-6));
  // A and dA/dp of the one-exponential path are those of area() and darea_dp().
  for (double p : {0.0, 50 * units::mmHg, 120 * units::mmHg, 300 * units::mmHg}) {
    double A = 0, dA = 0;
    e.area_and_slope(p, A, dA);
    CHECK(A == Approx(e.area(p)).epsilon(1e-15));
    CHECK(dA == Approx(e.darea_dp(p)).epsilon(1e-15));
  }
  // d2A/dp2 against a central difference of dA/dp.
  const double p = 90 * units::mmHg, h = 1e-3 * units::mmHg;
  CHECK(e.d2area_dp2(p) == Approx((e.darea_dp(p + h) - e.darea_dp(p - h)) / (2 * h)).epsilon(1e-6));
}

TEST_CASE("Eq27: slope form and array layout round trips") {
  const Eq27 e = Eq27::table4_basal();
  const Eq27::SlopeForm f = e.to_slope_form();
  CHECK(f[0] == e.a);
  CHECK(f[1] == e.b);
  CHECK(f[2] == e.b / e.c);
  CHECK(f[3] == e.d);
  // The slope form's law as the table file documents it: A = a / (1 + exp(b - s p)) + d.
  for (double p : {0.0, 80 * units::mmHg, 200 * units::mmHg})
    CHECK(f[0] / (1 + std::exp(f[1] - f[2] * p)) + f[3] == Approx(e.area(p)).epsilon(1e-14));
  const Eq27 back = Eq27::from_slope_form(f);
  CHECK(back.a == e.a);
  CHECK(back.b == e.b);
  CHECK(back.c == Approx(e.c).epsilon(4e-16));  // c = b / (b / c): within rounding
  CHECK(back.d == e.d);
  // The /points/fit row is (a, b, c, d) exactly.
  const Eq27::Array v = e.to_array();
  CHECK(v == Eq27::Array{e.a, e.b, e.c, e.d});
  const Eq27 w = Eq27::from_array(v);
  CHECK(w.to_array() == v);
}

TEST_CASE("Eq27: from_slope_form keeps c > 0 where interpolated b, s reach zero") {
  // Near the c > 0 bound interpolated b and s can round to <= 0 (runtime/local/table_interpolator.h).
  const Eq27 e = Eq27::from_slope_form({1e-4, -1e-9, 0.0, 2e-5});
  CHECK(e.b == Eq27::kMinB);
  CHECK(e.c == Eq27::kMinB / Eq27::kMinS);
  CHECK(e.c > 0);
  CHECK(std::isfinite(e.area(100 * units::mmHg)));
  // Away from the bound nothing is clamped.
  const Eq27 f = Eq27::from_slope_form({1e-4, 0.5, 0.5 / (60 * units::mmHg), 2e-5});
  CHECK(f.b == 0.5);
  CHECK(f.c == Approx(60 * units::mmHg).epsilon(4e-16));
}

TEST_CASE("Surrogate: its Eq. 27 law is the Eq27 coefficients' unless a PCHIP law is set") {
  const Eq27 e = Eq27::table4_basal();
  const Surrogate s(e);
  CHECK(std::string(s.law_name()) == "eq27");
  CHECK(s.coefficients.to_array() == e.to_array());
  for (double p : {0.0, 100 * units::mmHg}) {
    CHECK(s.area(p) == e.area(p));
    CHECK(s.darea_dp(p) == e.darea_dp(p));
    CHECK(s.d2area_dp2(p) == e.d2area_dp2(p));
  }
  // With a PCHIP law the runtime law changes, the coefficients (and eq27_area) do not.
  Surrogate q(e);
  q.pchip = PchipArea::make({0.0, 100 * units::mmHg}, {0.5e-4, 1.5e-4}, "test");
  CHECK(q.area(50 * units::mmHg) == Approx(1.0e-4).epsilon(1e-14));
  CHECK(q.eq27_area(50 * units::mmHg) == e.area(50 * units::mmHg));
}
