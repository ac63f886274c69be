#pragma once
// CORONARY: the open-loop coronary outlet of Kim et al. (svZeroDSolver OpenLoopCoronaryBC). Circuit:
// P -> Ra -> P_1 (Ca to ground) -> Ram -> P_cim (Cim to Pim(t)) -> Rv -> Pv, with the internal unknown
// V_im = Cim [(P_cim - Pim) - (P_cim0 - Pim0)] ("volume_im"). Rows (unsteady):
//   Cim Rv Q - V_im + Cim (-Pim + Pv + Pim0 - P_cim0) - Cim Rv dV_im/dt - Ca Cim Rv dP/dt + Ra Ca Cim Rv dQ/dt = 0
//   Cim Rv P - Cim Rv Ra Q - (Rv + Ram) V_im - Cim Rv Ram dV_im/dt + Ram Cim Pv
//       - Cim (Rv + Ram)(Pim + P_cim0 - Pim0) = 0
// Steady start:  V_im = 0  and  -P + (Ra + Ram + Rv) Q + Pv = 0.
// At the state the unsteady run starts from (initialise): P_cim0 = (P - Ra Q) - Ram (Q - Ca (dP/dt - Ra dQ/dt)) and
// Pim0 = Pim as the last update saw it (its mean after a steady start, Pim(0) without one), as the peer does.
// Parameters (bc_values): Ra1 = Ra, Ra2 = Ram, Rv1 = Rv, Ca, Cc = Cim (required, >= 0), Pim (list) with t, P_v = Pv.
// CORONARY_VAR_RES (runtime/network/coronary_var_res_bc.h) is this element with Ram(t).
#include "runtime/network/block_values.h"
#include "runtime/network/element.h"

namespace vasotone::network {

class CoronaryBC : public Element {
 public:
  explicit CoronaryBC(BlockValues& v);
  Category category() const override { return Category::Boundary; }
  bool fixes_pressure_level() const override { return true; }
  std::string check_ends(int inlets, int outlets) const override { return expect_one_end(inlets, outlets); }
  int equations() const override { return 2; }
  std::vector<std::string> internal_names() const override { return {"volume_im"}; }
  void update_constant(DaeSystem& s, const Context& ctx) const override;
  void update_time(DaeSystem& s, const Context& ctx) const override;
  void initialise(const Context& ctx, const Eigen::VectorXd& y, const Eigen::VectorXd& yd) override;
  std::vector<const TimeSeries*> series() const override { return {&Pim_}; }

 protected:
  CoronaryBC(BlockValues& v, bool read_Ram);  // CORONARY_VAR_RES reads its own Ram parameters
  virtual double Ram(double /*time*/, double /*period*/) const { return Ram_; }

 private:
  double Ra_, Rv_, Ca_, Cim_, Pv_, Ram_ = 0.0;
  TimeSeries Pim_;
  double P_cim0_ = 0.0, Pim0_ = 0.0;
};

}  // namespace vasotone::network
