#pragma once
// The number of equal substeps of at most h_max that cover a span: the chemistry's time stepping (runtime/reduced/
// reduced_chemistry.cpp, offline/chemistry/). Counted in double and bounded: a count beyond int (a tiny h_max, a
// huge span) was undefined behaviour that ran one step (probe 2026-12-25, D1).
#include <algorithm>
#include <cmath>
#include <string>

#include "common/errors.h"
#include "common/text.h"

namespace vasotone {

inline constexpr double kMaxSubsteps = 1e8;

// ceil(span / h_max) (at least 1); InputError naming `what` beyond kMaxSubsteps.
inline int substep_count(double span, double h_max, const std::string& what) {
  const double n = std::ceil(span / h_max - 1e-9);
  if (!(n <= kMaxSubsteps))
    throw InputError(what + ": a step of " + text::short_number(span) + " s in substeps of at most " +
                     text::short_number(h_max) + " s takes " + text::short_number(n) +
                     " substeps, more than 10^8: give a larger time step");
  return std::max(1, static_cast<int>(n));
}

}  // namespace vasotone
