#include "runtime/network/active_vessel.h"

#include <cmath>

namespace vasotone::network {

namespace {
// area(p), darea_dp(p) and d2area_dp2(p): one PCHIP evaluation, or Eq. 27's three closed forms.
void area_slope_curvature(const Surrogate& law, double p, double& A, double& dA, double& d2A) {
  if (law.pchip) {
    law.pchip->evaluate(p, A, dA, d2A);
    return;
  }
  A = law.area(p);
  dA = law.darea_dp(p);
  d2A = law.d2area_dp2(p);
}

Surrogate eq27_law(BlockValues& v) {
  const Eq27 basal = Eq27::table4_basal();
  const double a = v.scalar("a_m2", basal.a), b = v.scalar("b", basal.b), c = v.scalar("c_Pa", basal.c, Sign::Positive),
               d = v.scalar("d_m2", basal.d);
  // A lumen law: dA/dp = a b / c s (1 - s) >= 0 needs a b >= 0, and then A(p) >= A(0) > 0 for p >= 0 (probe
  // 2026-12-25, D6: a negative area or slope ran to negative pressures with exit 0).
  if (a * b < 0) v.fail("b", "makes a_m2 * b negative: the area would fall with the pressure (a negative compliance)");
  if (!(a / (1.0 + std::exp(b)) + d > 0)) v.fail("d_m2", "makes the area at p = 0, a_m2 / (1 + e^b) + d_m2, not positive");
  return Surrogate::eq27(a, b, c, d);
}
}  // namespace

ActiveVessel::ActiveVessel(BlockValues& v)
    : Element(v.block(), v.kind()), length_(v.scalar("length_m", Sign::Positive)),
      mu_(v.scalar("viscosity_Pa_s", Sign::Positive)), L_(v.scalar("L", 0.0, Sign::NonNegative)),
      S_(v.scalar("stenosis_coefficient", 0.0)), u_p_(v.scalar("pressure_unit_Pa", units::mmHg, Sign::Positive)),
      u_q_(v.scalar("flow_unit_m3_per_s", units::mL_per_s, Sign::Positive)), law_(eq27_law(v)),
      k_(8.0 * units::pi * mu_ * length_), to_R_(u_q_ / u_p_), to_G_(u_p_ / u_q_), to_dG_(u_p_ * u_p_ / u_q_) {}

void ActiveVessel::laws(double p, double& R, double& dR, double& C, double& dC) const {
  const double ps = p * u_p_;
  double A, dA;
  law_.area_and_slope(ps, A, dA);
  const double d2A = law_.d2area_dp2(ps);
  const double R_si = segment_resistance(mu_, length_, A), C_si = segment_compliance(length_, dA);
  R = R_si * u_q_ / u_p_;
  dR = -2.0 * R_si * dA / A * u_q_;  // dR_file/dp_file = dR_si/dp_si u_p u_q / u_p
  C = C_si * u_p_ / u_q_;
  dC = length_ * d2A * u_p_ * u_p_ / u_q_;
}

void ActiveVessel::eliminate(double p_in, double p_out, bool derivatives, Elimination& e) const {
  const double ps = 0.5 * (p_in + p_out) * u_p_;
  double A, dA, d2A = 0.0;
  if (derivatives)
    area_slope_curvature(law_, ps, A, dA, d2A);
  else
    law_.area_and_slope(ps, A, dA);
  e.area = A;
  const double R = k_ / (A * A) * to_R_, C = segment_compliance(length_, dA) * to_G_;  // R = segment_resistance(A)
  if (!derivatives) {
    eliminate_vessel(p_in, p_out, R, C, 0.0, 0.0, 0.0, false, e);
    return;
  }
  // The conductance G = 1/R = A^2 / (8 pi mu l) and G'(p) = 2 A A' / (8 pi mu l) (file units).
  const double G = A * A / k_ * to_G_, dG = 2.0 * A * dA / k_ * to_dG_;
  eliminate_vessel(p_in, p_out, R, C, G, dG, length_ * d2A * to_dG_, true, e);
}

void ActiveVessel::update_constant(DaeSystem& s, const Context&) const {
  const Node &a = *in_[0], &b = *out_[0];
  set(s.F, row(0), a.pressure, 1.0);
  set(s.F, row(0), b.pressure, -1.0);
  set(s.E, row(0), b.flow, -L_);
  set(s.F, row(1), a.flow, 1.0);
  set(s.F, row(1), b.flow, -1.0);
}

void ActiveVessel::update_solution(DaeSystem& s, const Context&, const Eigen::VectorXd& y,
                                   const Eigen::VectorXd& yd) const {
  const Node &a = *in_[0], &b = *out_[0];
  const double p = 0.5 * (y[a.pressure] + y[b.pressure]), Q = y[b.flow], dP = yd[a.pressure];
  double R, dR, C, dC;
  laws(p, R, dR, C, dC);
  s.c_y[row(0)] = -R * Q - S_ * std::abs(Q) * Q;
  set(s.D_y, row(0), a.pressure, -0.5 * dR * Q);
  set(s.D_y, row(0), b.pressure, -0.5 * dR * Q);
  set(s.D_y, row(0), b.flow, -R - 2.0 * S_ * std::abs(Q));
  s.c_y[row(1)] = -C * dP;
  set(s.D_y, row(1), a.pressure, -0.5 * dC * dP);
  set(s.D_y, row(1), b.pressure, -0.5 * dC * dP);
  set(s.D_yd, row(1), a.pressure, -C);
}

}  // namespace vasotone::network
