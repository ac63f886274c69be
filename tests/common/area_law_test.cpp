// The PCHIP pressure-area law (common/surrogate.h, surrogate.law = "pchip"): exact at the nodes, monotone,
// C^1 with its derivatives consistent with central differences, linear beyond the ends, and refusing data
// that no monotone law can pass through.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "common/errors.h"
#include "common/surrogate.h"
#include "common/units.h"

using namespace vasotone;

namespace {

// A lumen-like sweep: steep at low pressure, saturating above (Table 4's basal Eq. 27 row), on graded nodes.
struct Sweep {
  std::vector<double> p, A;
};
Sweep table4_sweep(int n, double grading) {
  const Surrogate s = Surrogate::table4_basal();
  Sweep w;
  const double r = std::pow(grading, 1.0 / (n - 1)), pmax = 450 * units::mmHg;
  for (int k = 0; k <= n; ++k) {
    const double pk = grading == 1.0 ? pmax * k / n : pmax * (std::pow(r, k) - 1) / (std::pow(r, n) - 1);
    w.p.push_back(pk);
    w.A.push_back(s.area(pk));
  }
  return w;
}

}  // namespace

TEST_CASE("pchip law: exact at the nodes, monotone and C^1 between them") {
  const Sweep w = table4_sweep(16, 4.0);
  const auto law = PchipArea::make(w.p, w.A, "test");
  for (std::size_t k = 0; k < w.p.size(); ++k) {
    double A, dA, d2;
    law->evaluate(w.p[k], A, dA, d2);
    CHECK(A == Approx(w.A[k]).epsilon(1e-14));
  }
  // Monotone on a fine grid, and the derivative continuous across every interior node (one-sided limits).
  double prev = -1;
  for (int i = 0; i <= 20000; ++i) {
    const double x = w.p.back() * i / 20000.0;
    double A, dA, d2;
    law->evaluate(x, A, dA, d2);
    CHECK(A >= prev - 1e-18);
    CHECK(dA >= 0.0);
    prev = A;
  }
  for (std::size_t k = 1; k + 1 < w.p.size(); ++k) {
    const double h = 1e-9 * (w.p[k + 1] - w.p[k - 1]);
    double Al, dl, d2l, Ar, dr, d2r;
    law->evaluate(w.p[k] - h, Al, dl, d2l);
    law->evaluate(w.p[k] + h, Ar, dr, d2r);
    CHECK(dl == Approx(dr).epsilon(1e-6));
    CHECK(dr == Approx(law->slopes()[k]).epsilon(1e-6));
  }
}

TEST_CASE("pchip law: dA/dp and d2A/dp2 equal central differences inside the intervals") {
  const Sweep w = table4_sweep(12, 3.0);
  const auto law = PchipArea::make(w.p, w.A, "test");
  for (std::size_t k = 0; k + 1 < w.p.size(); ++k) {
    const double x = w.p[k] + 0.37 * (w.p[k + 1] - w.p[k]), h = 1e-4 * (w.p[k + 1] - w.p[k]);
    double A, dA, d2, Ap, dAp, d2p, Am, dAm, d2m;
    law->evaluate(x, A, dA, d2);
    law->evaluate(x + h, Ap, dAp, d2p);
    law->evaluate(x - h, Am, dAm, d2m);
    CHECK(dA == Approx((Ap - Am) / (2 * h)).epsilon(1e-7));
    CHECK(d2 == Approx((dAp - dAm) / (2 * h)).epsilon(1e-6).margin(1e-9 * std::fabs(dA) / (w.p[k + 1] - w.p[k])));
  }
}

TEST_CASE("pchip law: interpolation error of a smooth sigmoid falls at fourth order between the nodes") {
  // PCHIP with Fritsch-Butland slopes on smooth monotone data: O(h^3) at least, usually better; measure
  // the observed order of the max error from 16 to 32 to 64 equal intervals.
  const Surrogate s = Surrogate::table4_basal();
  auto max_err = [&](int n) {
    const Sweep w = table4_sweep(n, 1.0);
    const auto law = PchipArea::make(w.p, w.A, "test");
    double e = 0;
    for (int i = 0; i <= 5000; ++i) {
      const double x = w.p.back() * i / 5000.0;
      double A, dA, d2;
      law->evaluate(x, A, dA, d2);
      e = std::max(e, std::fabs(A - s.area(x)));
    }
    return e;
  };
  const double e16 = max_err(16), e32 = max_err(32), e64 = max_err(64);
  const double order1 = std::log2(e16 / e32), order2 = std::log2(e32 / e64);
  INFO("max errors " << e16 << " " << e32 << " " << e64 << ", orders " << order1 << " " << order2);
  CHECK(order2 > 2.8);
  CHECK(e64 < 1e-4 * s.area(0));
}

TEST_CASE("pchip law: linear continuation with the end slopes beyond the sweep") {
  const Sweep w = table4_sweep(10, 2.0);
  const auto law = PchipArea::make(w.p, w.A, "test");
  const double pn = w.p.back(), dn = law->slopes().back(), d0 = law->slopes().front();
  double A, dA, d2;
  law->evaluate(pn + 50 * units::mmHg, A, dA, d2);
  CHECK(A == Approx(w.A.back() + dn * 50 * units::mmHg).epsilon(1e-14));
  CHECK(dA == dn);
  CHECK(d2 == 0.0);
  law->evaluate(-10 * units::mmHg, A, dA, d2);
  CHECK(A == Approx(w.A.front() - d0 * 10 * units::mmHg).epsilon(1e-14));
}

TEST_CASE("pchip law: refuses data no monotone law passes through, naming the source") {
  CHECK_THROWS_AS(PchipArea::make({0.0}, {1.0}, "sweep"), InputError);
  CHECK_THROWS_WITH(PchipArea::make({0.0, 1.0, 1.0}, {1.0, 2.0, 3.0}, "my sweep"),
                    Catch::Contains("my sweep") && Catch::Contains("strictly increasing"));
  CHECK_THROWS_WITH(PchipArea::make({0.0, 1.0, 2.0}, {1.0, 3.0, 2.0}, "my sweep"), Catch::Contains("decreases"));
  CHECK_THROWS_WITH(PchipArea::make({0.0, 1.0, 2.0}, {1.0, NAN, 2.0}, "my sweep"), Catch::Contains("non-finite"));
}

TEST_CASE("make_area_law: Eq. 27 is kept and the range is the sweep's whichever law runs") {
  const Sweep w = table4_sweep(8, 1.0);
  const Surrogate fit = Surrogate::table4_basal();
  const Surrogate e = make_area_law(fit, w.p, w.A, SurrogateLaw::Eq27, "t");
  CHECK(!e.pchip);
  CHECK(std::string(e.law_name()) == "eq27");
  CHECK(e.p_hi == w.p.back());
  CHECK(e.area(123.0) == fit.area(123.0));
  const Surrogate q = make_area_law(fit, w.p, w.A, SurrogateLaw::Pchip, "t");
  REQUIRE(q.pchip);
  CHECK(q.coefficients.a == fit.coefficients.a);
  CHECK(q.area(w.p[3]) == Approx(w.A[3]).epsilon(1e-14));
  double A, dA;
  q.area_and_slope(w.p[3] + 10.0, A, dA);
  CHECK(A == Approx(q.area(w.p[3] + 10.0)).epsilon(1e-15));
  CHECK(dA == Approx(q.darea_dp(w.p[3] + 10.0)).epsilon(1e-15));
}
