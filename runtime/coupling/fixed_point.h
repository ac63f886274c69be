#pragma once
// The global-local coupling's fixed point on TAWSS (paper Sect. 2.4.3, Eq. 32-33): find tau with
// g(tau) = tau, g the transfer function "TAWSS -> endothelial NO -> local model -> R, C -> global model ->
// TAWSS", by Aitken-Steffensen:
//     tau_{j+1} = tau_j - (g(tau_j) - tau_j)^2 / (g(g(tau_j)) - 2 g(tau_j) + tau_j).
// The paper prints a "+" in Eq. 32; only "-" is Steffensen's method (for an affine g it lands on the fixed
// point in one step, the "+" doubles the error): see docs/model.md. The stopping rule is Eq. 33 on the
// endothelial NO, err_j = |C_{j+1} - C_j| / C_NO^b < tol, with the paper's restart: when err_{j+1} > err_j,
// tau_{j+1} <- (tau_{j+1} + tau_j)/2.
//
// The secant variant (coupling.fixed_point = "secant") takes one evaluation an update,
//     tau_{j+1} = tau_j + (g(tau_j) - tau_j) / (1 - s_j),
// s_j the slope dg/dtau through the last two evaluations (where they are far enough apart to be above the noise of
// the periodic solve, kSlopeSeparation) or carried from the previous update or slow step; an update without a
// usable slope (none known, not finite, or >= kMaxSlope: the update would not point to a fixed point) is Aitken's,
// whose two evaluations give one. Same stopping rule and restart. Both find the same fixed point: they differ by
// where within the tolerance they stop (tests/runtime/fixed_point_test.cpp).
#include <functional>
#include <string>
#include <vector>

#include "common/choices.h"

namespace vasotone {

struct FixedPointOptions {
  double tolerance = 1e-3;  // on |C_{j+1} - C_j| / C_NO^b (Eq. 33)
  int max_iterations = 50;  // Steffensen updates
  FixedPointMethod method = FixedPointMethod::Aitken;
};

// Secant slopes: two evaluations closer than kSlopeSeparation |tau| give no slope (the noise the periodic solve's
// tolerance leaves in g would dominate it); slopes >= kMaxSlope are not used.
inline constexpr double kSlopeSeparation = 1e-6;
inline constexpr double kMaxSlope = 0.9;

struct FixedPointIterate {
  double tau;      // tau_j
  double g;        // g(tau_j)
  double gg;       // g(g(tau_j)) (NaN when not evaluated)
  double error;    // err_j (Eq. 33) of the update from tau_j
  bool restarted;  // tau_{j+1} was halved back towards tau_j
};

struct FixedPointResult {
  bool converged = false;
  double tau = 0;                 // the fixed point (last iterate if not converged)
  int iterations = 0;             // Steffensen updates
  int evaluations = 0;            // calls of g
  int restarts = 0;
  std::vector<FixedPointIterate> history;
  std::string message;            // why it stopped, when not converged
};

// Several active segments coupled through the network: tau and g are vectors (one entry per segment, one
// global solve evaluates all of them) and the update is Steffensen's componentwise; err is the largest
// component's. For one segment this is exactly the scalar method.
struct VectorFixedPointIterate {
  std::vector<double> tau, g, gg;  // tau_j, g(tau_j), g(g(tau_j)) (gg empty when not evaluated)
  double error;                    // err_j: the largest component's
  bool restarted;
};
struct VectorFixedPointResult {
  bool converged = false;
  std::vector<double> tau;
  int iterations = 0, evaluations = 0, restarts = 0;
  std::vector<double> errors;  // err_j per iteration
  std::vector<VectorFixedPointIterate> history;
  std::string message;
  std::vector<double> slope;               // secant: per component, the last slope known (NaN: none)
  std::vector<double> last_tau, last_g;    // the last evaluation (where, and its value)
};
// slope_start (secant only; empty or NaN entries: unknown): the slopes to begin with, e.g. the previous slow step's.
VectorFixedPointResult solve_tawss_fixed_point(
    const std::function<std::vector<double>(const std::vector<double>&)>& g,
    const std::function<double(int, double)>& no_ratio, const std::vector<double>& tau_start,
    const FixedPointOptions& options, const std::vector<double>& slope_start = {});

// The secant slopes through evaluations (tau_a, g_a) and (tau_b, g_b), per component; entries kept where the two
// are closer than kSlopeSeparation or the slope is not finite.
void update_secant_slopes(std::vector<double>& slope, const std::vector<double>& tau_a, const std::vector<double>& g_a,
                          const std::vector<double>& tau_b, const std::vector<double>& g_b);

// One segment: the vector method with one component.
// g: the transfer function; no_ratio: tau -> C_NO,e / C_NO^b (Eq. 24a-b, 29), used by the stopping rule.
FixedPointResult solve_tawss_fixed_point(const std::function<double(double)>& g,
                                         const std::function<double(double)>& no_ratio, double tau_start,
                                         const FixedPointOptions& options);

}  // namespace vasotone
