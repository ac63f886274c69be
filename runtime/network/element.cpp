#include "runtime/network/element.h"

#include "common/errors.h"

namespace vasotone::network {

std::string expect_ends(int inlets, int outlets, int want_in, int want_out) {
  if (inlets == want_in && outlets == want_out) return "";
  return "has " + std::to_string(inlets) + " inlet and " + std::to_string(outlets) + " outlet connections, needs " +
         std::to_string(want_in) + " and " + std::to_string(want_out);
}

void Element::eliminate(double, double, bool, Elimination&) const {
  throw InternalError("block '" + name_ + "' (" + kind_ + "): its rows have no per-element elimination");
}

std::string expect_one_end(int inlets, int outlets) {
  if (inlets + outlets == 1) return "";
  return "is connected " + std::to_string(inlets + outlets) + " times, needs exactly one connection";
}

}  // namespace vasotone::network
