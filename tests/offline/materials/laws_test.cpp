// Constitutive laws (paper Eq. 6-16, Yeoh of Sect. 2.4.1): stress against a central difference of the
// energy, tangent against a central difference of the stress, zero stress where it must vanish,
// objectivity, material frame (basis) consistency, major symmetry, closed-form stresses in simple
// deformations, the collagen tension-only switch and the SMC stress formula of docs/model.md §2.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <random>

#include "common/errors.h"
#include "common/parameters.h"
#include "offline/materials/laws.h"
#include "tests/offline/materials/test_util.h"

using namespace vasotone;
using namespace vasotone::offline;
using namespace vasotone::offline::testing;

namespace {
// The printed elastin energy mu/2 (Ibar1 - 3): these tests check the laws as printed (the C10 default is the
// same law with 2 mu, tests/verification/mechanics/reading_test.cpp).
MechanicsParams p_literal_mechanics() {
  MechanicsParams m;
  m.elastin_energy = ElastinEnergy::Half;
  m.lumen_load = LumenLoad::CurrentThickness;
  return m;
}

constexpr double kFdTol = 1e-6;    // brief: relative error of stress / tangent vs central differences
constexpr double kExactTol = 1e-12;  // identities that hold to round-off
const double kActive[] = {0.59, 0.75, 1.0, 1.3};  // lambda_a: Table 2 min / basal / passive / max
constexpr double kXi = 0.15;                     // xi_c, Table 2 (Eq. 26: lambda_s = 1 + xi (lambda_a - 1))

InelasticState state_for(double lambda_a) { return {lambda_a, 1.0 + kXi * (lambda_a - 1.0)}; }

// Checks P = dW/dF and A = dP/dF by 4th-order central differences; returns the worst errors.
struct FdErrors {
  double stress = 0, tangent = 0;
};
FdErrors fd_check(const Material& m, const Mat3& F, const LocalBasis& b, const InelasticState& s) {
  const MaterialResponse r = m.evaluate(F, b, s);
  auto W = [&](const Mat3& G) { return m.evaluate(G, b, s).W; };
  auto P = [&](const Mat3& G) { return m.evaluate(G, b, s).P; };
  const Mat3 P_fd = fd_stress(W, F, 1e-4);
  const Tangent A_fd = fd_tangent(P, F, 1e-4);
  return {rel_err(r.P, P_fd), rel_err(r.A, A_fd)};
}

// Distance of the collagen families from the I4e = 1 switch (the tangent jumps there).
double collagen_switch_distance(const Collagen& c, const Mat3& F, const LocalBasis& b, double lambda_s) {
  const Mat3 C = F.transpose() * F;
  double d = 1e300;
  for (int j = 0; j < 2; ++j) {
    const Vec3 a = c.fibre(b, j);
    d = std::min(d, std::abs(a.dot(C * a) / (lambda_s * lambda_s) - 1.0));
  }
  return d;
}

int families_in_tension(const Collagen& c, const Mat3& F, const LocalBasis& b, double lambda_s) {
  const Mat3 C = F.transpose() * F;
  int n = 0;
  for (int j = 0; j < 2; ++j) {
    const Vec3 a = c.fibre(b, j);
    n += a.dot(C * a) / (lambda_s * lambda_s) > 1.0;
  }
  return n;
}

LayerParams media_params() { return Parameters{}.media; }
LayerParams adventitia_params() { return Parameters::adventitia_defaults(); }

}  // namespace

TEST_CASE("materials: elastin P and A match central differences", "[materials][fd]") {
  std::mt19937 rng(11);
  const Elastin law(10e3);
  std::uniform_real_distribution<double> angle(0, 2 * units::pi);
  double worst_P = 0, worst_A = 0;
  for (const Mat3& F : sample_deformations(rng, 8)) {
    const FdErrors e = fd_check(law, F, basis_at(angle(rng)), {});
    worst_P = std::max(worst_P, e.stress);
    worst_A = std::max(worst_A, e.tangent);
  }
  INFO("worst relative errors: P " << worst_P << ", A " << worst_A);
  CHECK(worst_P < kFdTol);
  CHECK(worst_A < kFdTol);
}

TEST_CASE("materials: collagen P and A match central differences", "[materials][fd]") {
  std::mt19937 rng(12);
  const Collagen law(10e3, 2.5, units::pi / 4);
  std::uniform_real_distribution<double> angle(0, 2 * units::pi);
  double worst_P = 0, worst_A = 0;
  int counted[3] = {0, 0, 0};  // samples with 0, 1, 2 families in tension
  for (double la : kActive) {
    const InelasticState s = state_for(la);
    for (const Mat3& F : sample_deformations(rng, 10)) {
      const LocalBasis b = basis_at(angle(rng));
      // The tangent is discontinuous across I4e = 1; keep the stencil (|dF| <= 2e-4) clear of it.
      if (collagen_switch_distance(law, F, b, s.lambda_s) < 1e-2) continue;
      ++counted[families_in_tension(law, F, b, s.lambda_s)];
      const FdErrors e = fd_check(law, F, b, s);
      if (law.evaluate(F, b, s).P.norm() == 0.0) {
        CHECK(families_in_tension(law, F, b, s.lambda_s) == 0);
        continue;
      }
      worst_P = std::max(worst_P, e.stress);
      worst_A = std::max(worst_A, e.tangent);
    }
  }
  INFO("worst relative errors: P " << worst_P << ", A " << worst_A << "; samples with 0/1/2 families in tension: "
                                   << counted[0] << "/" << counted[1] << "/" << counted[2]);
  CHECK(counted[1] > 0);  // the FD check covered one-family and two-family states
  CHECK(counted[2] > 0);
  CHECK(worst_P < kFdTol);
  CHECK(worst_A < kFdTol);
}

TEST_CASE("materials: SMC P and A match central differences for lambda_a in {0.59, 0.75, 1, 1.3}",
          "[materials][fd]") {
  std::mt19937 rng(13);
  const SmoothMuscle law(100e3, 35e3);
  std::uniform_real_distribution<double> angle(0, 2 * units::pi);
  for (double la : kActive) {
    double worst_P = 0, worst_A = 0;
    for (const Mat3& F : sample_deformations(rng, 8)) {
      const FdErrors e = fd_check(law, F, basis_at(angle(rng)), state_for(la));
      worst_P = std::max(worst_P, e.stress);
      worst_A = std::max(worst_A, e.tangent);
    }
    INFO("lambda_a " << la << ": worst relative errors P " << worst_P << ", A " << worst_A);
    CHECK(worst_P < kFdTol);
    CHECK(worst_A < kFdTol);
  }
}

TEST_CASE("materials: Yeoh P and A match central differences", "[materials][fd]") {
  std::mt19937 rng(14);
  const Yeoh law(302e3, -228e3, 261e3);
  std::uniform_real_distribution<double> angle(0, 2 * units::pi);
  double worst_P = 0, worst_A = 0;
  for (const Mat3& F : sample_deformations(rng, 8)) {
    const FdErrors e = fd_check(law, F, basis_at(angle(rng)), {});
    worst_P = std::max(worst_P, e.stress);
    worst_A = std::max(worst_A, e.tangent);
  }
  INFO("worst relative errors: P " << worst_P << ", A " << worst_A);
  CHECK(worst_P < kFdTol);
  CHECK(worst_A < kFdTol);
}

TEST_CASE("materials: media, adventitia and calcified tissues match central differences", "[materials][fd]") {
  std::mt19937 rng(15);
  const Parameters p;
  const TissueMaterial media = TissueMaterial::layer(p.media, p_literal_mechanics(), "media");
  const TissueMaterial adventitia = TissueMaterial::layer(p.adventitia, p_literal_mechanics(), "adventitia");
  const TissueMaterial calcified = TissueMaterial::calcified(p.calcification);
  const Collagen fibres(p.media.collagen_k1, p.media.collagen_k2, p.media.collagen_angle);
  std::uniform_real_distribution<double> angle(0, 2 * units::pi);
  double worst_P = 0, worst_A = 0;
  int n = 0;
  for (double la : kActive) {
    const InelasticState s = state_for(la);
    for (const Mat3& F : sample_deformations(rng, 6)) {
      const LocalBasis b = basis_at(angle(rng));
      if (collagen_switch_distance(fibres, F, b, s.lambda_s) < 1e-2 ||
          collagen_switch_distance(fibres, F, b, 1.0) < 1e-2)
        continue;
      for (const TissueMaterial* t : {&media, &adventitia, &calcified}) {
        const FdErrors e = fd_check(*t, F, b, s);
        worst_P = std::max(worst_P, e.stress);
        worst_A = std::max(worst_A, e.tangent);
        ++n;
      }
    }
  }
  INFO(n << " checks; worst relative errors: P " << worst_P << ", A " << worst_A);
  CHECK(n > 100);
  CHECK(worst_P < kFdTol);
  CHECK(worst_A < kFdTol);
}

namespace {
// Terms written in the test (the newcomer's task of docs/development.md): a fibre family along e_r with
// W = k/2 (I4 - 1)^2, handed to the PointSum as a fibre; and a term of "any other form" (add_response), here
// the elastin law's own response.
struct RadialFibre final : MaterialTerm {
  double k;
  explicit RadialFibre(double k_) : k(k_) {}
  void add_to(const Kinematics& kin, const LocalBasis& b, const InelasticState&, PointSum& sum) const override {
    const double I4 = b.e_r.dot(kin.C * b.e_r);
    sum.add_fibre(b.e_r, {0.5 * k * (I4 - 1.0) * (I4 - 1.0), k * (I4 - 1.0), k});
  }
};
struct WholeResponse final : MaterialTerm {
  Elastin law;
  explicit WholeResponse(double mu) : law(mu) {}
  void add_to(const Kinematics& kin, const LocalBasis& b, const InelasticState& s, PointSum& sum) const override {
    sum.add_response(law.evaluate(kin.F, b, s));
  }
};
}  // namespace

TEST_CASE("materials: a tissue is a list of terms, added terms, more fibres than one FibreSum block", "[materials]") {
  std::mt19937 rng(37);
  const Parameters p;
  auto el = std::make_shared<Elastin>(p.media.elastin_shear_modulus);
  auto co = std::make_shared<Collagen>(p.media.collagen_k1, p.media.collagen_k2, p.media.collagen_angle);
  auto co2 = std::make_shared<Collagen>(2 * p.media.collagen_k1, p.media.collagen_k2, 0.2);
  auto sm = std::make_shared<SmoothMuscle>(p.media.smc_stiffness, p.media.smc_max_stress);
  auto rf = std::make_shared<RadialFibre>(5e3);
  auto wr = std::make_shared<WholeResponse>(3e3);
  // Up to 2 + 2 + 1 + 1 = 6 fibre directions: two FibreSum blocks.
  const TissueMaterial tissue({el, co, co2, sm, rf, wr});
  const TissueMaterial reference_media = TissueMaterial::layer(p.media, p_literal_mechanics(), "media");
  std::uniform_real_distribution<double> angle(0, 2 * units::pi);
  double worst_P = 0, worst_A = 0;
  int n = 0;
  for (double la : kActive) {
    const InelasticState s = state_for(la);
    for (const Mat3& F : sample_deformations(rng, 4)) {
      const LocalBasis b = basis_at(angle(rng));
      if (collagen_switch_distance(*co, F, b, s.lambda_s) < 1e-2 ||
          collagen_switch_distance(*co2, F, b, s.lambda_s) < 1e-2)
        continue;
      const FdErrors e = fd_check(tissue, F, b, s);
      worst_P = std::max(worst_P, e.stress);
      worst_A = std::max(worst_A, e.tangent);
      ++n;
      // The sum of the parts, each evaluated on its own.
      const MaterialResponse m = tissue.evaluate(F, b, s);
      MaterialResponse sum;
      for (const Material* part : {static_cast<const Material*>(el.get()), static_cast<const Material*>(co.get()),
                                   static_cast<const Material*>(co2.get()), static_cast<const Material*>(sm.get()),
                                   static_cast<const Material*>(&wr->law)}) {
        const MaterialResponse r = part->evaluate(F, b, s);
        sum.W += r.W;
        sum.P += r.P;
        sum.A += r.A;
      }
      MaterialResponse radial;
      PointSum only_radial;
      rf->add_to(Kinematics(F), b, s, only_radial);
      only_radial.finish(Kinematics(F), radial, true);
      CHECK(m.W == Approx(sum.W + radial.W).epsilon(1e-13));
      CHECK(rel_err(m.P, Mat3(sum.P + radial.P)) < kExactTol);
      CHECK(rel_err(m.A, Tangent(sum.A + radial.A)) < kExactTol);
      // The stress-only evaluation is the same arithmetic as the full one.
      const MaterialResponse ms = tissue.evaluate_stress(F, b, s);
      CHECK(ms.W == m.W);
      CHECK(ms.P == m.P);
      // The recipe's media is the list elastin + collagen + SMC: the same numbers as that list built by hand.
      const TissueMaterial by_hand({std::make_shared<Elastin>(p.media.elastin_shear_modulus), co, sm});
      const MaterialResponse r1 = reference_media.evaluate(F, b, s), r2 = by_hand.evaluate(F, b, s);
      CHECK(r1.W == r2.W);
      CHECK(r1.P == r2.P);
      CHECK(r1.A == r2.A);
    }
  }
  INFO(n << " checks; worst relative errors: P " << worst_P << ", A " << worst_A);
  CHECK(n > 10);
  CHECK(worst_P < kFdTol);
  CHECK(worst_A < kFdTol);
}

TEST_CASE("materials: passive laws are stress free at F = I", "[materials]") {
  const LocalBasis b = basis_at(0.7);
  const Mat3 I = Mat3::Identity();
  const double scale = 1e3;  // Pa; any residual stress must be round-off relative to the moduli
  CHECK(Elastin(10e3).evaluate(I, b, {}).P.norm() < 1e-12 * scale * 10);
  CHECK(Elastin(10e3).evaluate(I, b, {}).W == Approx(0.0).margin(1e-9));
  CHECK(Collagen(10e3, 2.5, units::pi / 4).evaluate(I, b, {1.0, 1.0}).P.norm() == 0.0);
  CHECK(Yeoh(302e3, -228e3, 261e3).evaluate(I, b, {}).P.norm() < 1e-12 * 302e3);
  CHECK(TissueMaterial::layer(adventitia_params(), p_literal_mechanics(), "adventitia").evaluate(I, b, {0.75, 0.9}).P.norm() < 1e-12 * 10e3);
  // With lambda_a = 1 (no activation, lambda_s = 1) the SMC is at lambda_e = 1, where Eq. 16 has zero slope.
  CHECK(TissueMaterial::layer(media_params(), p_literal_mechanics(), "media").evaluate(I, b, {1.0, 1.0}).P.norm() < 1e-12 * 100e3);
  // ...but an active, contracted SMC (lambda_a < 1) pulls: the reference state is not stress free.
  const Mat3 P_active = TissueMaterial::layer(media_params(), p_literal_mechanics(), "media").evaluate(I, b, state_for(0.75)).P;
  CHECK(b.e_theta.dot(P_active * b.e_theta) > 0.0);
}

TEST_CASE("materials: collagen bears tension only (Macaulay switch at I4e = 1)", "[materials]") {
  const double k1 = 10e3, k2 = 2.5;
  const Collagen circ(k1, k2, 0.0);  // both families along e_theta
  const LocalBasis b = basis_at(0.0);  // e_theta = y
  for (double ls : {0.94, 1.0, 1.045}) {
    for (double lam : {0.8, 0.9, 0.99 * ls, 1.01 * ls, 1.2, 1.5}) {
      Mat3 F = Mat3::Identity();
      F(1, 1) = lam;  // stretch along e_theta only: I4 = lam^2
      const MaterialResponse r = circ.evaluate(F, b, {1.0, ls});
      const double E = lam * lam / (ls * ls) - 1.0;
      if (E < 0) {
        CHECK(r.W == 0.0);
        CHECK(r.P.norm() == 0.0);
        CHECK(r.A.norm() == 0.0);
      } else {
        // Closed form: W = 2 families x k1/(2k2)(exp(k2 E^2)-1); P_yy = 2 x 2 dW/dI4 lam with dW/dI4 = k1 E e/ls^2.
        CHECK(r.W == Approx(2 * k1 / (2 * k2) * std::expm1(k2 * E * E)).epsilon(1e-13));
        CHECK(r.P(1, 1) == Approx(2 * 2 * k1 * E * std::exp(k2 * E * E) / (ls * ls) * lam).epsilon(1e-13));
        CHECK(std::abs(r.P(0, 0)) + std::abs(r.P(2, 2)) == 0.0);
      }
    }
  }
  // Mixed state: one family stretched, the other compressed (shear in the theta-z plane).
  const Collagen helix(k1, k2, units::pi / 4);
  const LocalBasis b0 = basis_at(0.0);
  Mat3 F = Mat3::Identity();
  F(1, 2) = 0.3;  // x_theta += 0.3 Z: a_+ = (e_theta + e_z)/sqrt2 stretched, a_- shortened
  CHECK(families_in_tension(helix, F, b0, 1.0) == 1);
  const double I4p = helix.fibre(b0, 0).dot(F.transpose() * F * helix.fibre(b0, 0));
  const double I4m = helix.fibre(b0, 1).dot(F.transpose() * F * helix.fibre(b0, 1));
  CHECK(I4p > 1.0);
  CHECK(I4m < 1.0);
  CHECK(helix.evaluate(F, b0, {}).W == Approx(k1 / (2 * k2) * std::expm1(k2 * (I4p - 1) * (I4p - 1))).epsilon(1e-13));
}

TEST_CASE("materials: SMC scalar stress dW/dlambda_e = Pmax tanh(Csmc (lambda_e - 1)/Pmax) (MODEL.md §2)",
          "[materials]") {
  const SmoothMuscle smc(100e3, 35e3);
  // Central difference of Eq. 16 as printed (written out here independently of SmoothMuscle::energy).
  auto eq16 = [](double le) {
    const double C = 100e3, P = 35e3;
    return P / C * (P * std::log(1.0 + std::exp(2.0 * C / P * (le - 1.0))) - C * le);
  };
  double worst = 0, worst_h = 0;
  for (double le = 0.3; le <= 2.0; le += 0.01) {
    const double h = 1e-5;
    const double fd = (eq16(le + h) - eq16(le - h)) / (2 * h);
    const double fd2 = (smc.stress(le + h) - smc.stress(le - h)) / (2 * h);
    worst = std::max(worst, std::abs(fd - 35e3 * std::tanh(100e3 * (le - 1.0) / 35e3)) / 35e3);
    worst = std::max(worst, std::abs(fd - smc.stress(le)) / 35e3);
    worst_h = std::max(worst_h, std::abs(fd2 - smc.stiffness(le)) / 100e3);
    CHECK(smc.energy(le) == Approx(eq16(le)).epsilon(1e-13));
  }
  INFO("worst |dW/dlambda_e - formula| / Pmax = " << worst << ", stiffness " << worst_h);
  CHECK(worst < 1e-8);
  CHECK(worst_h < 1e-8);
  // Sigmoid limits: zero at lambda_e = 1, slope Csmc there, saturates at +-Pmax.
  CHECK(smc.stress(1.0) == 0.0);
  CHECK(smc.stiffness(1.0) == Approx(100e3).epsilon(1e-15));
  CHECK(smc.stress(20.0) == Approx(35e3).epsilon(1e-14));
  // The safe softplus: no overflow where the printed log(1 + exp(x)) overflows (x = 2 Csmc/Pmax * 200).
  CHECK(std::isfinite(smc.energy(201.0)));
  CHECK(smc.energy(201.0) == Approx(35e3 / 100e3 * (35e3 * 2 * 100e3 / 35e3 * 200.0 - 100e3 * 201.0)).epsilon(1e-12));
  CHECK(softplus(-800.0) >= 0.0);
  CHECK(softplus(-30.0) == Approx(std::exp(-30.0)).epsilon(1e-12));
  CHECK(softplus(0.0) == Approx(std::log(2.0)).epsilon(1e-15));
}

TEST_CASE("materials: SMC in uniaxial circumferential stretch: P_thth = P_smc(lambda/lambda_a)/lambda_a",
          "[materials]") {
  const SmoothMuscle smc(100e3, 35e3);
  const double t = 1.1;
  const LocalBasis b = basis_at(t);
  const Mat3 Q = rotation_z(t);  // maps (x, y, z) onto (e_r, e_theta, e_z)
  for (double la : kActive)
    for (double lam : {0.7, 0.9, 1.0, 1.2, 1.5}) {
      const Mat3 F = Q * Vec3(1.0 / std::sqrt(lam), lam, 1.0 / std::sqrt(lam)).asDiagonal() * Q.transpose();
      const MaterialResponse r = smc.evaluate(F, b, {la, 1.0});
      // With F e_theta = lam e_theta: P = P_smc(lambda_e) / lambda_a e_theta (x) e_theta (Eq. 15-16 chain rule).
      const double expected = smc.stress(lam / la) / la;
      CHECK(b.e_theta.dot(r.P * b.e_theta) == Approx(expected).epsilon(1e-12).margin(1e-9));
      CHECK((r.P - expected * b.e_theta * b.e_theta.transpose()).norm() < 1e-10 * 35e3);
    }
}

TEST_CASE("materials: elastin and Yeoh stresses in closed form for diagonal F", "[materials]") {
  const double mu = 10e3;
  const Elastin el(mu);
  const Yeoh ye(302e3, -228e3, 261e3);
  for (const Vec3& l : {Vec3(1.2, 0.9, 1.1), Vec3(0.7, 1.5, 1.3), Vec3(1.0, 1.0, 2.0)}) {
    const Mat3 F = l.asDiagonal();
    const double J = l.prod(), I1 = l.squaredNorm();
    const double Ib = std::pow(J, -2.0 / 3.0) * I1;
    for (int a = 0; a < 3; ++a) {
      // P_aa = dW/dIbar1 J^{-2/3} (2 l_a - 2/3 I1 / l_a)
      const double d = std::pow(J, -2.0 / 3.0) * (2 * l(a) - 2.0 / 3.0 * I1 / l(a));
      CHECK(el.evaluate(F, {}, {}).P(a, a) == Approx(0.5 * mu * d).epsilon(1e-12));
      const double x = Ib - 3;
      CHECK(ye.evaluate(F, {}, {}).P(a, a) == Approx((302e3 + 2 * -228e3 * x + 3 * 261e3 * x * x) * d).epsilon(1e-12));
    }
    CHECK(el.evaluate(F, {}, {}).W == Approx(0.5 * mu * (Ib - 3)).epsilon(1e-12));
  }
  // Isochoric: a pure dilation F = s I gives no elastin stress.
  CHECK(el.evaluate(1.3 * Mat3::Identity(), {}, {}).P.norm() < 1e-12 * mu);
}

TEST_CASE("materials: objectivity, basis consistency and symmetries", "[materials]") {
  std::mt19937 rng(21);
  const Parameters p;
  const TissueMaterial media = TissueMaterial::layer(p.media, p_literal_mechanics(), "media");
  const TissueMaterial adventitia = TissueMaterial::layer(p.adventitia, p_literal_mechanics(), "adventitia");
  const TissueMaterial calcified = TissueMaterial::calcified(p.calcification);
  std::uniform_real_distribution<double> angle(0, 2 * units::pi);
  double w_err = 0, p_err = 0, a_err = 0, basis_err = 0, major = 0, cauchy = 0;
  for (double la : kActive) {
    const InelasticState s = state_for(la);
    for (const Mat3& F : sample_deformations(rng, 4)) {
      const double t = angle(rng);
      const LocalBasis b = basis_at(t);
      for (const TissueMaterial* law : {&media, &adventitia, &calcified}) {
        const MaterialResponse r = law->evaluate(F, b, s);
        for (const Mat3& Q : {rotation_z(angle(rng)), random_rotation(rng)}) {
          // Spatial rotation: W(QF) = W(F), P(QF) = Q P(F), A(QF) = Q Q A(F).
          const MaterialResponse q = law->evaluate(Q * F, b, s);
          w_err = std::max(w_err, std::abs(q.W - r.W) / std::max(std::abs(r.W), 1.0));
          p_err = std::max(p_err, rel_err(q.P, Mat3(Q * r.P)));
          a_err = std::max(a_err, rel_err(q.A, rotate_tangent(Q, r.A)));
        }
        // Rotating the reference body about z together with its basis changes nothing:
        // W(F R^T; R basis) = W(F; basis). Catches a law that ignores the basis it is given.
        const Mat3 R = rotation_z(angle(rng));
        LocalBasis rb;
        rb.e_r = R * b.e_r;
        rb.e_theta = R * b.e_theta;
        rb.e_z = R * b.e_z;
        const MaterialResponse q = law->evaluate(F * R.transpose(), rb, s);
        basis_err = std::max(basis_err, std::abs(q.W - r.W) / std::max(std::abs(r.W), 1.0));
        basis_err = std::max(basis_err, rel_err(q.P, Mat3(r.P * R.transpose())));
        // A is a second derivative of W (major symmetry); P F^T is symmetric (angular momentum).
        major = std::max(major, rel_err(Tangent(r.A.transpose()), r.A));
        const Mat3 tau = r.P * F.transpose();
        cauchy = std::max(cauchy, (tau - tau.transpose()).norm() / std::max(tau.norm(), 1e-300));
      }
    }
  }
  INFO("W " << w_err << ", P " << p_err << ", A " << a_err << ", basis " << basis_err << ", major " << major
            << ", P F^T asym " << cauchy);
  CHECK(w_err < kExactTol);
  CHECK(p_err < kExactTol);
  CHECK(a_err < kExactTol);
  CHECK(basis_err < kExactTol);
  CHECK(major < kExactTol);
  CHECK(cauchy < kExactTol);
  // The collagen and SMC are not isotropic: rotating F alone (not the basis) must change W.
  Mat3 F = Mat3::Identity();
  F(1, 1) = 1.3;
  const LocalBasis b = basis_at(0.0);
  CHECK(std::abs(media.evaluate(F, b, {}).W - media.evaluate(F * rotation_z(0.5), b, {}).W) > 1.0);
}

TEST_CASE("materials: tissues are the sums of their parts, adventitia ignores the inelastic state",
          "[materials]") {
  std::mt19937 rng(31);
  const Parameters p;
  const TissueMaterial media = TissueMaterial::layer(p.media, p_literal_mechanics(), "media");
  const TissueMaterial adventitia = TissueMaterial::layer(p.adventitia, p_literal_mechanics(), "adventitia");
  const TissueMaterial calcified = TissueMaterial::calcified(p.calcification);
  CHECK(media.find<SmoothMuscle>());
  CHECK(media.find<Collagen>()->straightening);
  CHECK(!adventitia.find<SmoothMuscle>());
  CHECK(!adventitia.find<Collagen>()->straightening);
  CHECK(calcified.find<Yeoh>());
  CHECK(!calcified.find<Elastin>());
  CHECK(media.terms().size() == 3);
  CHECK(calcified.terms().size() == 1);
  const Elastin el(p.media.elastin_shear_modulus);
  const Collagen co(p.media.collagen_k1, p.media.collagen_k2, p.media.collagen_angle);
  const SmoothMuscle sm(p.media.smc_stiffness, p.media.smc_max_stress);
  const Yeoh ye(p.calcification.yeoh_c1, p.calcification.yeoh_c2, p.calcification.yeoh_c3);
  for (const Mat3& F : sample_deformations(rng, 3)) {
    const LocalBasis b = basis_at(0.3);
    for (double la : kActive) {
      const InelasticState s = state_for(la);
      const MaterialResponse m = media.evaluate(F, b, s);
      const MaterialResponse e = el.evaluate(F, b, s), c = co.evaluate(F, b, s), q = sm.evaluate(F, b, s);
      CHECK(m.W == Approx(e.W + c.W + q.W).epsilon(1e-13));
      CHECK(rel_err(m.P, Mat3(e.P + c.P + q.P)) < kExactTol);
      CHECK(rel_err(m.A, Tangent(e.A + c.A + q.A)) < kExactTol);
      // Adventitia: elastin + collagen with lambda_s = 1, whatever the state says.
      const MaterialResponse a = adventitia.evaluate(F, b, s);
      const MaterialResponse a_ref = adventitia.evaluate(F, b, {1.0, 1.0});
      CHECK(a.W == a_ref.W);
      CHECK(a.P == a_ref.P);
      CHECK(a.W == Approx(el.evaluate(F, b, s).W + co.evaluate(F, b, {1.0, 1.0}).W).epsilon(1e-13));
      CHECK(calcified.evaluate(F, b, s).W == Approx(ye.evaluate(F, b, s).W).epsilon(1e-15));
    }
    // Collagen straightening: lambda_s < 1 shortens the fibres' reference length, so they are stiffer/tauter.
    Mat3 G = Mat3::Identity();
    G(1, 1) = 1.2;
    CHECK(co.evaluate(G, basis_at(0.0), {1.0, 0.95}).W > co.evaluate(G, basis_at(0.0), {1.0, 1.0}).W);
  }
}

TEST_CASE("materials: constructors reject bad constants and name the section", "[materials]") {
  CHECK_THROWS_AS(Elastin(0.0), InputError);
  CHECK_THROWS_AS(Collagen(1e3, 0.0, 0.3), InputError);
  CHECK_THROWS_AS(Collagen(-1.0, 1.0, 0.3), InputError);
  CHECK_THROWS_AS(SmoothMuscle(1e3, -1.0), InputError);
  CHECK_THROWS_AS(Yeoh(0.0, 0.0, 1.0), InputError);
  CHECK_THROWS_AS(Yeoh(1.0, -10.0, 1.0), InputError);  // dW/dIbar1 = 1 - 20x + 3x^2 < 0 near x = 3.3
  CHECK_THROWS_AS(Yeoh(1.0, 0.0, -1.0), InputError);
  CHECK_NOTHROW(Yeoh(302e3, -228e3, 261e3));           // the paper's calcification: 228^2 < 3 * 302 * 261
  LayerParams bad = Parameters{}.media;
  bad.collagen_k2 = 0.0;
  CHECK_THROWS_WITH(TissueMaterial::layer(bad, p_literal_mechanics(), "media"), Catch::Contains("media: collagen: k2"));
  CalcificationParams cbad;
  cbad.yeoh_c1 = -1.0;
  CHECK_THROWS_WITH(TissueMaterial::calcified(cbad), Catch::Contains("calcification: Yeoh: c1"));
}

TEST_CASE("materials: volumetric helper dJ/dF and d2J/dF2 match central differences", "[materials][fd]") {
  std::mt19937 rng(41);
  double worst1 = 0, worst2 = 0;
  for (const Mat3& F : sample_deformations(rng, 5)) {
    const Volumetric v(F);
    CHECK(v.J == Approx(F.determinant()).epsilon(1e-15));
    auto J = [](const Mat3& G) { return G.determinant(); };
    auto dJ = [](const Mat3& G) { return Volumetric(G).dJ; };
    worst1 = std::max(worst1, rel_err(v.dJ, fd_stress(J, F, 1e-4)));
    worst2 = std::max(worst2, rel_err(v.d2J, fd_tangent(dJ, F, 1e-4)));
    CHECK(rel_err(Tangent(v.d2J.transpose()), v.d2J) < kExactTol);
  }
  INFO("worst relative errors: dJ " << worst1 << ", d2J " << worst2);
  CHECK(worst1 < kFdTol);
  CHECK(worst2 < kFdTol);
}
