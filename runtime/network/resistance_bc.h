#pragma once
// RESISTANCE: a resistance R to a distal pressure Pd (svZeroDSolver ResistanceBC).
// Row: P - R Q - Pd = 0. Parameters: R (>= 0), Pd (required; numbers).
#include "runtime/network/block_values.h"
#include "runtime/network/element.h"

namespace vasotone::network {

class ResistanceBC : public Element {
 public:
  explicit ResistanceBC(BlockValues& v)
      : Element(v.block(), v.kind()), R_(v.scalar("R", Sign::NonNegative)), Pd_(v.scalar("Pd")) {}
  Category category() const override { return Category::Boundary; }
  bool fixes_pressure_level() const override { return true; }
  std::string check_ends(int inlets, int outlets) const override { return expect_one_end(inlets, outlets); }
  int equations() const override { return 1; }
  void update_constant(DaeSystem& s, const Context&) const override {
    set(s.F, row(0), end().pressure, 1.0);
    set(s.F, row(0), end().flow, -R_);
    s.c[row(0)] = -Pd_;
  }

 private:
  double R_, Pd_;
};

}  // namespace vasotone::network
