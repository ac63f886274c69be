// Tests of the semi-analytical thick-walled tube (tests/support/thick_tube.h): closed-form neo-Hookean
// pressure, quadrature convergence, equilibrium of the stress profiles, consistency of its energies
// with offline/materials, the paper's media/adventitia, and the HGO 2000 rabbit carotid config.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>

#include "common/config.h"
#include "common/errors.h"
#include "common/parameters.h"
#include "offline/materials/laws.h"
#include "support/thick_tube.h"

using namespace vasotone;
using namespace vasotone::testref;

namespace {
// The printed elastin energy mu/2 (Ibar1 - 3): these tests check the laws as printed (the C10 default is the
// same law with 2 mu, tests/verification/mechanics/reading_test.cpp).
MechanicsParams p_literal_mechanics() {
  MechanicsParams m;
  m.elastin_energy = ElastinEnergy::Half;
  m.lumen_load = LumenLoad::CurrentThickness;
  return m;
}

// Closed form for neo-Hookean layers W = mu/2 (I1 - 3) (derived for the header's integral):
// with u = r^2, K = R_i^2 - lambda_z r_i^2 = R^2 - lambda_z r^2 (constant through the wall) and
// lambda_theta^2 = u / (K + lambda_z u), the integrand lambda_theta W^' dr / r = mu (lt^2 - lt^-2 lz^-2) dr/r
// integrates to  p_layer = mu/lambda_z [ ln(lt_in / lt_out) + K/(2 lambda_z) (1/r_out^2 - 1/r_in^2) ].
double neo_hookean_pressure(const ThickTube& t, double r_i) {
  const double lz = t.lambda_z();
  const double K = t.R_i() * t.R_i() - lz * r_i * r_i;
  double p = 0.0;
  for (const TubeLayer& l : t.layers()) {
    const double r0 = t.r_of_R(r_i, l.R_in), r1 = t.r_of_R(r_i, l.R_out);
    const double lt0 = r0 / l.R_in, lt1 = r1 / l.R_out;
    p += l.mu / lz * (std::log(lt0 / lt1) + K / (2.0 * lz) * (1.0 / (r1 * r1) - 1.0 / (r0 * r0)));
  }
  return p;
}

TubeLayer neo(double R0, double R1, double mu) {
  TubeLayer l;
  l.R_in = R0;
  l.R_out = R1;
  l.mu = mu;
  return l;
}

std::string hgo_config() { return std::string(VASOTONE_SOURCE_DIR) + "/tests/verification/hgo_carotid.toml"; }

}  // namespace

TEST_CASE("tube reference: two-layer neo-Hookean tube matches the closed form to 1e-8", "[tube]") {
  double worst = 0;
  for (double lz : {1.0, 1.3, 1.7}) {
    const ThickTube t({neo(5.55e-3, 6.35e-3, 10e3), neo(6.35e-3, 6.75e-3, 3e3)}, lz);
    const double r0 = t.R_i() / std::sqrt(lz);  // isotropic stress-free inner radius at this lambda_z
    for (double f : {0.6, 0.8, 0.95, 1.05, 1.3, 1.8}) {
      const double r = f * r0;
      const double exact = neo_hookean_pressure(t, r);
      worst = std::max(worst, std::abs(t.pressure(r) - exact) / std::abs(exact));
    }
    // lambda_theta = lambda_r = lambda_z^{-1/2} everywhere: an isotropic tube is unloaded there.
    CHECK(std::abs(t.pressure(r0)) < 1e-12 * 10e3);
    CHECK(std::abs(neo_hookean_pressure(t, r0)) < 1e-12 * 10e3);
  }
  INFO("worst relative error vs closed form: " << worst);
  CHECK(worst < 1e-8);
}

TEST_CASE("tube reference: Gauss-Legendre quadrature converges exponentially", "[tube]") {
  const Parameters p;  // paper media (SMC, lambda_a = 0.75, lambda_s from Eq. 26) + adventitia
  const double r_i = ThickTube::from_parameters(p, 0.75).solve(100 * units::mmHg).r_i;
  const double ref = ThickTube::from_parameters(p, 0.75, 64).pressure(r_i);
  auto err = [&](int n) { return std::abs(ThickTube::from_parameters(p, 0.75, n).pressure(r_i) - ref) / ref; };
  const double e2 = err(2), e4 = err(4), e8 = err(8);
  INFO("relative errors n = 2, 4, 8: " << e2 << ", " << e4 << ", " << e8);
  // Analytic integrand per piece: each doubling of n must gain far more than any algebraic order would.
  CHECK(e4 < 1e-3 * e2);
  CHECK(e8 < 1e-12);
  CHECK(err(24) < 1e-14);
  CHECK(err(32) < 1e-14);
}

TEST_CASE("tube reference: splitting the wall at the collagen switch I4e = 1 restores fast convergence", "[tube]") {
  // Circumferential fibres (phi = 0), lambda_z = 1.2: lambda_theta^2 = 1/lambda_z + K/R^2 falls through 1
  // inside the wall for K = 0.4 mm^2, so the fibres are taut near the lumen and slack outside.
  TubeLayer l = neo(1e-3, 2e-3, 10e3);
  l.k1 = 10e3;
  l.k2 = 2.5;
  l.angle = 0.0;
  const double lz = 1.2, r_i = std::sqrt(0.4e-6 + 1e-6 / lz);
  auto tube = [&](int n) { return ThickTube({l}, lz, n); };
  const ThickTube t = tube(64);
  REQUIRE(t.layers()[0].kinks(lz).size() == 1);
  const double lt_in = t.r_of_R(r_i, 1e-3) / 1e-3, lt_out = t.r_of_R(r_i, 2e-3) / 2e-3;
  REQUIRE(lt_in > 1.0);
  REQUIRE(lt_out < 1.0);
  const double ref = t.pressure(r_i);
  // The same integrand with one plain 64-point Gauss rule over the whole layer (no split).
  const GaussLegendre g(64);
  double plain = 0;
  for (size_t k = 0; k < g.x.size(); ++k) {
    const double R = 1.5e-3 + 0.5e-3 * g.x[k], r = t.r_of_R(r_i, R);
    plain += 0.5e-3 * g.w[k] * t.dW_dlambda_theta(l, r / R) / (lz * r);
  }
  const double e_split = std::abs(tube(12).pressure(r_i) - ref) / ref, e_plain = std::abs(plain - ref) / ref;
  INFO("relative error: split rule n = 12 " << e_split << ", unsplit n = 64 " << e_plain);
  CHECK(e_split < 1e-13);
  CHECK(e_plain > 1e3 * e_split);
  CHECK(e_plain > 1e-10);
}

TEST_CASE("tube reference: stress profiles satisfy the boundary conditions and global equilibrium", "[tube]") {
  const Parameters p;
  for (double la : {0.59, 0.75, 1.0, 1.3}) {
    const ThickTube t = ThickTube::from_parameters(p, la);
    for (double pmmHg : {0.0, 80.0, 200.0}) {
      const ThickTube::Solution s = t.solve(pmmHg * units::mmHg);
      CHECK(s.residual < 1e-9 * 100 * units::mmHg);
      CHECK(s.area == Approx(units::pi * s.r_i * s.r_i).epsilon(1e-15));
      const double Rm = t.layers()[0].R_out;
      const auto pts = t.profile(s.r_i, {t.R_i(), Rm, t.R_o()});
      const double scale = 100 * units::mmHg;
      CHECK(std::abs(pts[0].sigma_rr + s.pressure) < 1e-12 * scale);  // sigma_rr(r_i) = -p (Eq. 20)
      CHECK(std::abs(pts[2].sigma_rr) < 1e-9 * scale);                // traction-free outer wall
      CHECK(pts[2].r == Approx(s.r_o).epsilon(1e-15));
      // Half-ring equilibrium: int sigma_thth dr = p r_i (an independent check of sigma_thth and sigma_rr).
      CHECK(std::abs(t.hoop_force(s.r_i) - s.pressure * s.r_i) < 1e-9 * scale * s.r_i);
    }
  }
}

TEST_CASE("tube reference: its energies agree with offline/materials on J = 1", "[tube]") {
  const Parameters p;
  const offline::TissueMaterial media = offline::TissueMaterial::layer(p.media, p_literal_mechanics(), "media");
  const offline::TissueMaterial adventitia = offline::TissueMaterial::layer(p.adventitia, p_literal_mechanics(), "adventitia");
  const offline::TissueMaterial calcified = offline::TissueMaterial::calcified(p.calcification);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.55, 1.8);
  const offline::LocalBasis b;  // e_r = x, e_theta = y, e_z = z
  double worst_W = 0, worst_S = 0;
  for (double la : {0.59, 0.75, 1.0, 1.3}) {
    const TubeLayer lm = tube_layer(p.media, 1.0, 2.0, la, p.tone.xi_c);
    const TubeLayer la_ = tube_layer(p.adventitia, 2.0, 3.0, la, p.tone.xi_c);
    const TubeLayer lc = tube_layer(p.calcification, 1.0, 2.0);
    const offline::InelasticState st{la, collagen_inelastic_stretch(p.tone.xi_c, la)};
    for (int n = 0; n < 30; ++n) {
      const double lt = u(rng), lz = u(rng), lr = 1.0 / (lt * lz);
      const offline::Mat3 F = offline::Vec3(lr, lt, lz).asDiagonal();
      const ThickTube tube({lm}, lz);
      for (const auto& [layer, law] : {std::pair{&lm, &media}, std::pair{&la_, &adventitia}, std::pair{&lc, &calcified}}) {
        const offline::MaterialResponse r = law->evaluate(F, b, st);
        worst_W = std::max(worst_W, std::abs(layer->energy(lr, lt, lz) - r.W) / std::max(1.0, std::abs(r.W)));
        // sigma_thth - sigma_rr from the library's P (J = 1: sigma_aa = P_aa lambda_a) vs lambda_theta W^'.
        const double lib = r.P(1, 1) * lt - r.P(0, 0) * lr;
        const double ref = lt * tube.dW_dlambda_theta(*layer, lt);
        worst_S = std::max(worst_S, std::abs(lib - ref) / std::max(1e3, std::abs(ref)));
      }
    }
  }
  INFO("worst relative differences: W " << worst_W << ", sigma_thth - sigma_rr " << worst_S);
  CHECK(worst_W < 1e-12);
  CHECK(worst_S < 1e-10);
}

TEST_CASE("tube reference: paper media/adventitia at lambda_a = 0.75 has a monotone p(r_i), tone contracts it",
          "[tube]") {
  const Parameters p;
  const ThickTube t = ThickTube::from_parameters(p, 0.75);
  const double r_lo = t.solve(0.0).r_i, r_hi = t.solve(p.sweep.max_pressure).r_i;
  double prev = t.pressure(r_lo);
  CHECK(std::abs(prev) < 1e-9);
  bool monotone = true;
  for (int k = 1; k <= 400; ++k) {
    const double pk = t.pressure(r_lo + (r_hi - r_lo) * k / 400.0);
    monotone = monotone && pk > prev;
    prev = pk;
  }
  CHECK(monotone);
  CHECK(prev == Approx(p.sweep.max_pressure).epsilon(1e-9));
  // At p = 0 the inner radius grows with lambda_a: contraction (lambda_a < 1) pulls the lumen in, and
  // lambda_a > 1 (SMC elongated, in compression) pushes it out.
  double r_prev = 0;
  for (double la : {0.59, 0.75, 1.0, 1.3}) {
    const double r0 = ThickTube::from_parameters(p, la).solve(0.0).r_i;
    CHECK(r0 > r_prev);
    r_prev = r0;
  }
  // lambda_a = 1 is not "SMC off": Eq. 16 also has a passive part (P_smc != 0 for lambda_e != 1), so at
  // 50 mmHg (lambda_theta > 1) the SMC stiffens the wall and the lumen is smaller than without SMC.
  Parameters q = p;
  q.media.smc = false;
  CHECK(ThickTube::from_parameters(q, 0.75).solve(50 * units::mmHg).r_i >
        ThickTube::from_parameters(p, 1.0).solve(50 * units::mmHg).r_i);
}

TEST_CASE("tube reference: rejects inconsistent layers and unreachable pressures", "[tube]") {
  CHECK_THROWS_AS(ThickTube({neo(1e-3, 2e-3, 1e3), neo(2.1e-3, 3e-3, 1e3)}, 1.0), InputError);
  CHECK_THROWS_AS(ThickTube({neo(2e-3, 1e-3, 1e3)}, 1.0), InputError);
  // A neo-Hookean tube has a limit point (its p(r_i) peaks): a pressure above it has no solution.
  const ThickTube t({neo(1e-3, 1.1e-3, 1e3)}, 1.0);
  CHECK_THROWS_AS(t.solve(1e6), SolverError);
}

TEST_CASE("tube reference: HGO 2000 rabbit carotid config loads with the published constants", "[tube][hgo]") {
  const Parameters p = load_parameters(hgo_config(), {});
  CHECK(p.geometry.shape == SectionShape::Circular);
  CHECK(p.geometry.inner_radius == Approx(0.71e-3).epsilon(1e-15));
  CHECK(p.geometry.intima_media_thickness == Approx(0.26e-3).epsilon(1e-15));
  CHECK(p.geometry.adventitia_thickness == Approx(0.13e-3).epsilon(1e-15));
  CHECK(p.media.elastin_shear_modulus == Approx(3000.0).epsilon(1e-15));
  CHECK(p.media.collagen_k1 == Approx(2363.2).epsilon(1e-15));
  CHECK(p.media.collagen_k2 == Approx(0.8393).epsilon(1e-15));
  CHECK(p.media.collagen_angle == Approx(29.0 * units::pi / 180).epsilon(1e-15));
  CHECK(p.adventitia.elastin_shear_modulus == Approx(300.0).epsilon(1e-15));
  CHECK(p.adventitia.collagen_k1 == Approx(562.0).epsilon(1e-15));
  CHECK(p.adventitia.collagen_k2 == Approx(0.7112).epsilon(1e-15));
  CHECK(p.adventitia.collagen_angle == Approx(62.0 * units::pi / 180).epsilon(1e-15));
  CHECK(!p.media.smc);
  CHECK(!p.adventitia.smc);
}

TEST_CASE("tube reference: HGO carotid p-r_i curves for lambda_z = 1.5, 1.7, 1.9", "[tube][hgo]") {
  for (const char* lz : {"1.5", "1.7", "1.9"}) {
    const Parameters p = load_parameters(hgo_config(), {std::string("geometry.axial_stretch=") + lz});
    const ThickTube t = ThickTube::from_parameters(p, 1.0);
    const double R_free = t.R_i() / std::sqrt(t.lambda_z());
    // p(r_i) strictly increasing from 0 to 160 mmHg (HGO 2000's range is up to ~21 kPa): no limit point.
    std::vector<double> r, pr;
    for (int k = 0; k <= 32; ++k) {
      pr.push_back(k * 5.0 * units::mmHg);
      r.push_back(t.solve(pr.back()).r_i);
    }
    std::string curve;
    for (int k = 0; k <= 32; k += 4) curve += std::to_string(pr[k] / units::mmHg) + " mmHg: " + std::to_string(r[k] * 1e3) + " mm; ";
    INFO("lambda_z = " << lz << ": " << curve);
    for (int k = 1; k <= 32; ++k) CHECK(r[k] > r[k - 1]);
    // Stiffening once the collagen is recruited: the incremental stiffness dp/dr_i grows with p
    // (checked from 30 mmHg on; below, the thick neo-Hookean matrix alone softens).
    for (int k = 7; k <= 31; ++k) CHECK((pr[k + 1] - pr[k]) / (r[k + 1] - r[k]) > (pr[k] - pr[k - 1]) / (r[k] - r[k - 1]));
    // p = 0: at r_i = R_i / sqrt(lambda_z) the wall would be uniformly stretched (lambda_theta = lambda_r),
    // where the isotropic part is unloaded and taut fibres (I4 > 1 for these angles and lambda_z) add hoop
    // tension; so the unloaded tube is narrower than the isotropic one, and p(R_free) > 0.
    const TubeLayer& m = t.layers()[0];
    const double I4 = std::pow(std::cos(m.angle), 2) / t.lambda_z() + std::pow(std::sin(m.angle) * t.lambda_z(), 2);
    REQUIRE(I4 > 1.0);
    CHECK(r[0] < R_free);
    CHECK(t.pressure(R_free) > 0.0);
    // Without fibres (k1 = 0) the tube is isotropic and r_i(0) = R_i / sqrt(lambda_z) exactly.
    const Parameters q = load_parameters(hgo_config(), {std::string("geometry.axial_stretch=") + lz,
                                                          "media.collagen_k1_kPa=0", "adventitia.collagen_k1_kPa=0"});
    CHECK(ThickTube::from_parameters(q, 1.0).solve(0.0).r_i == Approx(R_free).epsilon(1e-12));
  }
}
