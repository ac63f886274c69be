#pragma once
// A start for the periodic mode (runtime/network/simulation.h periodic_state) from the frequency domain: the model
// linearised at a state (its matrices E + D_yd, F + D_y at t = 0, and the constant part of the nonlinear terms),
// the sources c(t) read at every kink of the time series and every point of a uniform grid of 2K intervals and taken
// as piecewise linear between them (exact for the piecewise-linear inputs of svZeroDSolver's format), and
// the periodic solution of that linear system by harmonics: Y_0 from (F + D_y) Y_0 = -C_0 and, for k = 1..K,
//   (i k w (E + D_yd) + F + D_y) Y_k = -C_k,   w = 2 pi / T,
// with C_k the exact Fourier coefficients of the piecewise-linear c (integration by parts twice:
// C_k = -1/(T (k w)^2) sum_j (s_j - s_{j-1}) e^{-i k w t_j}, s_j the slope after grid point t_j). The start is
// y(0) = Y_0 + 2 Re sum_k Y_k, y'(0) = 2 Re sum_k i k w Y_k. For a linear network with constant matrices it is the
// exact periodic state up to the truncation at K harmonics (the differential unknowns' coefficients fall as k^-3),
// so the beats that follow only remove the integrator's own difference and the truncation; for other networks it
// is an approximation the beats correct. std::nullopt if a system is singular (e.g. a closed compliance with a
// net inflow: no periodic state) or the result is not finite; the caller then starts from the steady start.
#include <optional>

#include "runtime/network/model.h"

namespace vasotone::network {

// The model in its unsteady mode; `at` the state the nonlinear terms are linearised at; harmonics K >= 1.
std::optional<State> frequency_start(NetworkModel& model, const State& at, int harmonics);

}  // namespace vasotone::network
