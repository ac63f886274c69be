#pragma once
// The two smooth branches of the constrained Eq. 27 fit, for interpolation across the constraint.
//
// Eq. 27 as A = a sigma(s p - b) + d, sigma(x) = 1 / (1 + e^-x), s = b/c. The paper's constraint c > 0
// (Sect. 2.3) is b/s > 0: the sigmoid's centre p* = c must lie at positive pressure. A relaxed wall
// (lambda_a -> 1.3) wants its centre below zero, so its constrained fit sits on the boundary b -> 0+
// (Table 4, lambda_a = 1.3: b = 0.013, c = 0.748 mmHg). Along N the constrained coefficients therefore
// switch, at some N*, from the free 4-parameter optimum to the 3-parameter optimum with b = 0: they are
// continuous but kinked at N*, and interpolating them between table nodes that straddle N* errs by
// several percent in A(p). Each branch alone is smooth in N:
//   free:  argmin over (a, b, s, d), b of either sign (centre anywhere)           -> F = (a, b, s, d)
//   zero:  argmin over (a, s, d) with b = 0 (centre at p = 0)                     -> Z = (a, s, d)
// and the constrained fit is F where b_F > 0, Z where b_F <= 0 (at b_F = 0 they coincide). The table
// stores both and the runtime picks the branch by the interpolated b_F, which puts the kink where the
// full model has it.
#include <array>
#include <vector>

#include "offline/sweep/pressure_sweep.h"

namespace vasotone::offline {

struct SurrogateBranches {
  std::array<double, 4> free{};  // a (m^2), b (1), s (1/Pa), d (m^2); b may be <= 0
  std::array<double, 3> zero{};  // a (m^2), s (1/Pa), d (m^2)
  double free_rms = 0, zero_rms = 0;  // m^2
};

// Both branches for the points (p_k, A_k); `constrained` is fit_surrogate's result for the same data
// (used as the start of the free branch, and as the free branch itself when it is interior).
SurrogateBranches fit_surrogate_branches(const std::vector<double>& pressure, const std::vector<double>& area,
                                         const SurrogateFit& constrained);

}  // namespace vasotone::offline
