#pragma once
// BloodVesselCRL: a vessel with its capacitance at the inlet, then R, S, L (svZeroDSolver
// BloodVesselCRL). Unknowns: P_in, Q_in, P_out, Q_out. Rows:
//   P_in - P_out - (R + S|Q_out|) Q_out - L dQ_out/dt = 0
//   Q_in - Q_out - C dP_in/dt = 0
// Parameters: R_poiseuille (required, >= 0), C, L, stenosis_coefficient (>= 0, default 0). The derivative of the
// stenosis term is taken on Q_out, where the term is (the peer's Jacobian puts it on Q_in; the converged answer
// is the same).
#include "runtime/network/block_values.h"
#include "runtime/network/element.h"

namespace vasotone::network {

class BloodVesselCRL : public Element {
 public:
  explicit BloodVesselCRL(BlockValues& v);
  Category category() const override { return Category::Vessel; }
  std::string check_ends(int inlets, int outlets) const override { return expect_ends(inlets, outlets, 1, 1); }
  int equations() const override { return 2; }
  bool nonlinear() const override { return S_ != 0.0; }
  std::vector<Short> shorts() const override {
    if (R_ == 0 && L_ == 0 && S_ == 0) return {{in_[0], out_[0], "R_poiseuille"}};
    return {};
  }
  // Without L and S (and with R > 0) the rows have the per-element elimination (element.h): R and C constant.
  bool eliminable() const override { return L_ == 0 && S_ == 0 && R_ > 0; }
  void eliminate(double p_in, double p_out, bool derivatives, Elimination& e) const override {
    eliminate_vessel(p_in, p_out, R_, C_, G_, 0.0, 0.0, derivatives, e);
    e.area = std::numeric_limits<double>::quiet_NaN();
  }
  void update_constant(DaeSystem& s, const Context& ctx) const override;
  void update_solution(DaeSystem& s, const Context& ctx, const Eigen::VectorXd& y,
                       const Eigen::VectorXd& yd) const override;

 private:
  double R_, C_, L_, S_;
  double G_ = 1.0 / R_;  // the conductance (eliminate)
};

}  // namespace vasotone::network
