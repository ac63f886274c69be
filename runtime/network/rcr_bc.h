#pragma once
// RCR: a three-element Windkessel outlet (svZeroDSolver WindkesselBC). Circuit: the node (P, Q) ->
// Rp -> P_c (C to ground) -> Rd -> Pd. Unknowns: P, Q of its node and P_c ("pressure_c"). Rows:
//   P - Rp Q - P_c = 0
//   Rd Q - P_c + Pd - Rd C dP_c/dt = 0
// Parameters (bc_values): Rp, C, Rd (required, >= 0), Pd (default 0). The steady start sets C = 0 (the peer's
// to_steady), so the outlet starts at its mean-flow steady state. Rd C is the time constant the cycle count of
// use_cycle_to_cycle_error reads.
#include "runtime/network/block_values.h"
#include "runtime/network/element.h"

namespace vasotone::network {

class RcrBC : public Element {
 public:
  explicit RcrBC(BlockValues& v);
  Category category() const override { return Category::Boundary; }
  bool fixes_pressure_level() const override { return true; }
  std::string check_ends(int inlets, int outlets) const override { return expect_one_end(inlets, outlets); }
  int equations() const override { return 2; }
  std::vector<std::string> internal_names() const override { return {"pressure_c"}; }
  void update_constant(DaeSystem& s, const Context& ctx) const override;
  double windkessel_time_constant() const override { return Rd_ * C_; }

 private:
  double Rp_, C_, Rd_, Pd_;
};

}  // namespace vasotone::network
