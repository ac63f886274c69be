#pragma once
// ActiveVessel: the paper's active segment as an element (Eq. 1, 27; the active segments of the TOML networks,
// runtime/global/network.h, and of the network files, runtime/global/file_network.h). A vessel with its
// capacitance at the inlet, then R, S and L (the BloodVesselCRL circuit), whose R and C
// follow the segment's lumen law A(p) at the mean pressure of its ends, p = (P_in + P_out)/2:
//   R(p) = 8 pi mu_b l / A(p)^2,   C(p) = l dA/dp   (common/surrogate.h segment_resistance, segment_compliance).
// Unknowns: P_in, Q_in, P_out, Q_out. Rows:
//   P_in - P_out - R(p) Q_out - S|Q_out| Q_out - L dQ_out/dt = 0
//   Q_in - Q_out - C(p) dP_in/dt = 0
// Both are nonlinear (update_solution): with p' = dp/dP_in = dp/dP_out = 1/2,
//   d row0 / dP_in = d row0 / dP_out = -R'(p) Q_out / 2,  d row0 / dQ_out = -R(p) - 2 S |Q_out|,
//   d row1 / dP_in = d row1 / dP_out = -C'(p) P_in' / 2,   d row1 / dP_in' = -C(p),
// R'(p) = -2 R dA/dp / A, C'(p) = l d2A/dp2. The law is SI (Pa, m^2); the file's numbers are in its own units, so
// the element converts: p_SI = p u_p, R_file = R_SI u_q / u_p, C_file = C_SI u_p / u_q (u_p Pa per file pressure
// unit, u_q m^3/s per file flow unit; time in s).
// The law is the local model's (set_law, by the coupling: this is the only element it touches); the kind can
// also be written in a file with an Eq. 27 law.
// Parameters: length_m (> 0), viscosity_Pa_s (> 0), a_m2, b, c_Pa (> 0), d_m2 (the Eq. 27 law until set_law;
// defaults: Table 4's basal row), L, stenosis_coefficient (file units, default 0), pressure_unit_Pa (default
// 133.322387415: mmHg), flow_unit_m3_per_s (default 1e-6: mL/s).
#include "common/surrogate.h"
#include "runtime/network/block_values.h"
#include "runtime/network/element.h"

namespace vasotone::network {

class ActiveVessel : public Element {
 public:
  explicit ActiveVessel(BlockValues& v);
  Category category() const override { return Category::Vessel; }
  std::string check_ends(int inlets, int outlets) const override { return expect_ends(inlets, outlets, 1, 1); }
  int equations() const override { return 2; }
  bool nonlinear() const override { return true; }
  // Without L and S the rows have the per-element elimination (element.h), with R(p), C(p) of laws().
  bool eliminable() const override { return L_ == 0 && S_ == 0; }
  void eliminate(double p_in, double p_out, bool derivatives, Elimination& e) const override;
  void update_constant(DaeSystem& s, const Context& ctx) const override;
  void update_solution(DaeSystem& s, const Context& ctx, const Eigen::VectorXd& y,
                       const Eigen::VectorXd& yd) const override;

  void set_law(const Surrogate& law) { law_ = law; }
  const Surrogate& law() const { return law_; }
  double length() const { return length_; }
  double viscosity() const { return mu_; }
  double pressure_unit() const { return u_p_; }
  double flow_unit() const { return u_q_; }
  // R and C in the file's units at the file-unit mean pressure p, with their derivatives in p.
  void laws(double p, double& R, double& dR, double& C, double& dC) const;

 private:
  double length_, mu_, L_, S_, u_p_, u_q_;
  Surrogate law_;
  // eliminate()'s constants: 8 pi mu l, and SI to file units of R, of C and G, of C' and G' (1 for SI).
  double k_, to_R_, to_G_, to_dG_;
};

}  // namespace vasotone::network
