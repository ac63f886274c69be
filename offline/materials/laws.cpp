#include "offline/materials/laws.h"

#include <cmath>

#include "common/errors.h"
#include "common/text.h"

namespace vasotone::offline {

namespace {
std::string num(double v) { return text::short_number(v); }  // as an ostream at precision 6: "%g"
void require(bool ok, const std::string& what) {
  if (!ok) throw InputError(what);
}
}  // namespace

// ---------------------------------------------------------------------------------------------- Elastin
Elastin::Elastin(double mu_) : mu(mu_) {
  require(std::isfinite(mu) && mu > 0.0, "elastin: shear modulus mu must be > 0, got " + num(mu) + " Pa");
}

void Elastin::accumulate(const Kinematics& k, const LocalBasis&, const InelasticState&, MaterialResponse& out) const {
  // Eq. 11: W = mu/2 (Ibar1 - 3), so dW/dIbar1 = mu/2, d2W/dIbar1^2 = 0.
  const InvariantTerms t = of_Ibar1(k.Ibar1());
  out.W += t.W;
  add_isochoric_I1(k, t.d1, t.d2, out.P, out.A);
}

void Elastin::add_to(const Kinematics& k, const LocalBasis&, const InelasticState&, PointSum& sum) const {
  sum.add_isochoric(of_Ibar1(k.Ibar1()));
}

MaterialResponse Elastin::evaluate(const Mat3& F, const LocalBasis& basis, const InelasticState& state) const {
  MaterialResponse r;
  accumulate(Kinematics(F), basis, state, r);
  return r;
}

// --------------------------------------------------------------------------------------------- Collagen
Collagen::Collagen(double k1_, double k2_, double angle_, bool straightening_)
    : k1(k1_), k2(k2_), angle(angle_), straightening(straightening_), cos_phi(std::cos(angle_)),
      sin_phi(std::sin(angle_)) {
  require(std::isfinite(k1) && k1 >= 0.0, "collagen: k1 must be >= 0, got " + num(k1) + " Pa");
  require(std::isfinite(k2) && k2 > 0.0, "collagen: k2 must be > 0 (it divides k1 in Eq. 11), got " + num(k2));
  require(std::isfinite(angle) && angle >= 0.0 && angle <= 0.5 * units::pi + 1e-12,
          "collagen: fibre angle must lie in [0, 90] deg from e_theta, got " + num(angle * 180.0 / units::pi) +
              " deg");
}

InvariantTerms Collagen::of_I4(double I4, double lambda_s) const {
  assert(lambda_s > 0.0);
  const double inv_ls2 = 1.0 / (lambda_s * lambda_s);
  const double E = I4 * inv_ls2 - 1.0;  // I4e - 1 (Eq. 10 with Eq. 8)
  if (E <= 0.0 || k1 == 0.0) return {};  // Macaulay bracket: fibres bear no compression
  const double q = k2 * E * E;
  const double ex = std::exp(q);
  InvariantTerms t;
  // Corrected Eq. 11 (docs/model.md §1); expm1 keeps precision for small q, ex - 1 is exact enough above.
  t.W = 0.5 * k1 / k2 * (q < 1e-3 ? std::expm1(q) : ex - 1.0);
  // d/dI4 through dI4e/dI4 = 1/lambda_s^2.
  t.d1 = k1 * E * ex * inv_ls2;
  t.d2 = k1 * (1.0 + 2.0 * q) * ex * inv_ls2 * inv_ls2;
  return t;
}

void Collagen::accumulate(const Kinematics& k, const LocalBasis& basis, const InelasticState& state,
                          MaterialResponse& out) const {
  if (k1 == 0.0) return;
  for (int j = 0; j < 2; ++j) {
    const Vec3 a = fibre(basis, j);
    const InvariantTerms t = of_I4(a.dot(k.C * a), straightening_stretch(state));
    if (t.d1 == 0.0 && t.d2 == 0.0) continue;
    out.W += t.W;
    add_fibre(k, a, t.d1, t.d2, out.P, out.A);
  }
}

void Collagen::add_to(const Kinematics& k, const LocalBasis& basis, const InelasticState& state, PointSum& sum) const {
  if (k1 == 0.0) return;
  const double lambda_s = straightening_stretch(state);
  for (int j = 0; j < 2; ++j) {
    const Vec3 a = fibre(basis, j);
    const InvariantTerms t = of_I4(a.dot(k.C * a), lambda_s);
    if (t.d1 == 0.0 && t.d2 == 0.0) continue;  // slack: nothing to add
    sum.add_fibre(a, t);
  }
}

MaterialResponse Collagen::evaluate(const Mat3& F, const LocalBasis& basis, const InelasticState& state) const {
  MaterialResponse r;
  accumulate(Kinematics(F), basis, state, r);
  return r;
}

// ---------------------------------------------------------------------------------------- Smooth muscle
SmoothMuscle::SmoothMuscle(double stiffness_, double max_stress_)
    : C_smc(stiffness_), P_max(max_stress_), two_C_over_P(2.0 * stiffness_ / max_stress_) {
  require(std::isfinite(C_smc) && C_smc > 0.0, "SMC: stiffness C_smc must be > 0, got " + num(C_smc) + " Pa");
  require(std::isfinite(P_max) && P_max > 0.0, "SMC: maximum stress P_max must be > 0, got " + num(P_max) + " Pa");
}

double SmoothMuscle::energy(double lambda_e) const {
  // Eq. 16, with log(1 + exp(x)) evaluated without overflow.
  return P_max / C_smc * (P_max * softplus(two_C_over_P * (lambda_e - 1.0)) - C_smc * lambda_e);
}
double SmoothMuscle::stress(double lambda_e) const {
  // d/dlambda_e of Eq. 16: Pmax [2 sigmoid(x) - 1] = Pmax tanh(x/2), x = 2 Csmc/Pmax (lambda_e - 1).
  return P_max * std::tanh(C_smc * (lambda_e - 1.0) / P_max);
}
double SmoothMuscle::stiffness(double lambda_e) const {
  const double t = std::tanh(C_smc * (lambda_e - 1.0) / P_max);
  return C_smc * (1.0 - t * t);
}

InvariantTerms SmoothMuscle::of_I(double I, double lambda_a) const {
  assert(lambda_a > 0.0 && I > 0.0);
  const double sqrtI = std::sqrt(I);
  const double lambda_e = sqrtI / lambda_a;  // Eq. 15 with Eq. 13-14
  const double g = stress(lambda_e);
  const double h = stiffness(lambda_e);
  // Chain rule to I: dlambda_e/dI = 1 / (2 lambda_a sqrt(I)).
  return {energy(lambda_e), g / (2.0 * lambda_a * sqrtI),
          h / (4.0 * lambda_a * lambda_a * I) - g / (4.0 * lambda_a * I * sqrtI)};
}

void SmoothMuscle::accumulate(const Kinematics& k, const LocalBasis& basis, const InelasticState& state,
                              MaterialResponse& out) const {
  const Vec3& e = basis.e_theta;
  const InvariantTerms t = of_I(e.dot(k.C * e), state.lambda_a);
  out.W += t.W;
  add_fibre(k, e, t.d1, t.d2, out.P, out.A);
}

void SmoothMuscle::add_to(const Kinematics& k, const LocalBasis& basis, const InelasticState& state,
                          PointSum& sum) const {
  const Vec3& e = basis.e_theta;
  sum.add_fibre(e, of_I(e.dot(k.C * e), state.lambda_a));
}

MaterialResponse SmoothMuscle::evaluate(const Mat3& F, const LocalBasis& basis, const InelasticState& state) const {
  MaterialResponse r;
  accumulate(Kinematics(F), basis, state, r);
  return r;
}

// ------------------------------------------------------------------------------------------------- Yeoh
Yeoh::Yeoh(double c1_, double c2_, double c3_) : c1(c1_), c2(c2_), c3(c3_) {
  require(std::isfinite(c1) && std::isfinite(c2) && std::isfinite(c3), "Yeoh: constants must be finite");
  require(c1 > 0.0, "Yeoh: c1 (half the initial shear modulus) must be > 0, got " + num(c1) + " Pa");
  // dW/dIbar1 = c1 + 2 c2 x + 3 c3 x^2 with x = Ibar1 - 3 >= 0 must stay > 0 (else the law loses
  // ellipticity in simple shear at finite strain).
  bool ok = true;
  double x_bad = 0.0;
  if (c3 < 0.0 || (c3 == 0.0 && c2 < 0.0)) {
    ok = false;
    x_bad = c3 < 0.0 ? (-c2 - std::sqrt(c2 * c2 - 3.0 * c1 * c3)) / (3.0 * c3) : -c1 / (2.0 * c2);
  } else if (c3 > 0.0) {
    const double x_min = -c2 / (3.0 * c3);
    if (x_min > 0.0 && c1 - c2 * c2 / (3.0 * c3) <= 0.0) {
      ok = false;
      x_bad = x_min;
    }
  }
  require(ok, "Yeoh: dW/dIbar1 = c1 + 2 c2 (Ibar1-3) + 3 c3 (Ibar1-3)^2 is not positive at Ibar1 - 3 = " +
                  num(x_bad) + " (c1 = " + num(c1) + ", c2 = " + num(c2) + ", c3 = " + num(c3) + " Pa)");
}

void Yeoh::accumulate(const Kinematics& k, const LocalBasis&, const InelasticState&, MaterialResponse& out) const {
  const InvariantTerms t = of_Ibar1(k.Ibar1());
  out.W += t.W;
  add_isochoric_I1(k, t.d1, t.d2, out.P, out.A);
}

void Yeoh::add_to(const Kinematics& k, const LocalBasis&, const InelasticState&, PointSum& sum) const {
  sum.add_isochoric(of_Ibar1(k.Ibar1()));
}

MaterialResponse Yeoh::evaluate(const Mat3& F, const LocalBasis& basis, const InelasticState& state) const {
  MaterialResponse r;
  accumulate(Kinematics(F), basis, state, r);
  return r;
}

// ----------------------------------------------------------------------------------------------- TissueMaterial
// Every constant is checked (the constructors throw) even where the term is left out (k1 = 0, no SMC), as before
// the tissues were lists.
TissueMaterial TissueMaterial::layer(const LayerParams& p, const MechanicsParams& m, const std::string& section) {
  try {
    // Checked in the order the former constructor's arguments were (right to left): the same first message.
    auto smc = std::make_shared<SmoothMuscle>(p.smc_stiffness, p.smc_max_stress);
    auto collagen = std::make_shared<Collagen>(p.collagen_k1, p.collagen_k2, p.collagen_angle, p.smc);
    auto elastin = std::make_shared<Elastin>(p.elastin_shear_modulus * m.elastin_factor());
    std::vector<Term> terms{elastin};
    if (p.collagen_k1 > 0.0) terms.push_back(collagen);
    if (p.smc) terms.push_back(smc);
    return TissueMaterial(std::move(terms));
  } catch (const InputError& e) {
    throw InputError(section + ": " + e.what());
  }
}

TissueMaterial TissueMaterial::calcified(const CalcificationParams& p, const std::string& section) {
  try {
    return TissueMaterial({std::make_shared<Yeoh>(p.yeoh_c1, p.yeoh_c2, p.yeoh_c3)});
  } catch (const InputError& e) {
    throw InputError(section + ": " + e.what());
  }
}

void TissueMaterial::accumulate(const Kinematics& k, const LocalBasis& basis, const InelasticState& state,
                                MaterialResponse& out, bool with_tangent) const {
  PointSum sum;
  for (const Term& t : terms_) t->add_to(k, basis, state, sum);
  sum.finish(k, out, with_tangent);
}

MaterialResponse TissueMaterial::evaluate(const Mat3& F, const LocalBasis& basis, const InelasticState& state) const {
  MaterialResponse r;
  accumulate(Kinematics(F), basis, state, r);
  return r;
}

MaterialResponse TissueMaterial::evaluate_stress(const Mat3& F, const LocalBasis& basis,
                                                 const InelasticState& state) const {
  MaterialResponse r;
  accumulate(Kinematics(F), basis, state, r, false);
  return r;
}

}  // namespace vasotone::offline
