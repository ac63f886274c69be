#pragma once
// PRESSURE: a prescribed pressure P(t) at one node (svZeroDSolver PressureReferenceBC).
// Row: P - P(t) = 0. Parameters: P (a number or a list) and t (with a list). The steady start uses the mean.
#include "runtime/network/block_values.h"
#include "runtime/network/element.h"

namespace vasotone::network {

class PressureBC : public Element {
 public:
  explicit PressureBC(BlockValues& v) : Element(v.block(), v.kind()), P_(v.series("P")) {}
  Category category() const override { return Category::Boundary; }
  bool fixes_pressure_level() const override { return true; }
  std::string check_ends(int inlets, int outlets) const override { return expect_one_end(inlets, outlets); }
  int equations() const override { return 1; }
  void update_constant(DaeSystem& s, const Context&) const override { set(s.F, row(0), end().pressure, 1.0); }
  void update_time(DaeSystem& s, const Context& ctx) const override { s.c[row(0)] = -P_.at(ctx.time, ctx.steady); }
  std::vector<const TimeSeries*> series() const override { return {&P_}; }

 private:
  TimeSeries P_;
};

}  // namespace vasotone::network
