#pragma once
// The global-local coupling's fixed point on TAWSS (paper Sect. 2.4.3, Eq. 32-33): find tau with
// g(tau) = tau, g the transfer function "TAWSS -> endothelial NO -> local model -> R, C -> global model ->
// TAWSS", by Aitken-Steffensen:
//     tau_{j+1} = tau_j - (g(tau_j) - tau_j)^2 / (g(g(tau_j)) - 2 g(tau_j) + tau_j).
// The paper prints a "+" in Eq. 32; only "-" is Steffensen's method (for an affine g it lands on the fixed
// point in one step, the "+" doubles the error): see docs/model.md. The stopping rule is Eq. 33 on the
// endothelial NO, err_j = |C_{j+1} - C_j| / C_NO^b < tol, with the paper's restart: when err_{j+1} > err_j,
// tau_{j+1} <- (tau_{j+1} + tau_j)/2.
#include <functional>
#include <string>
#include <vector>

namespace vasotone {

struct FixedPointOptions {
  double tolerance = 1e-3;  // on |C_{j+1} - C_j| / C_NO^b (Eq. 33)
  int max_iterations = 50;  // Steffensen updates
};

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
};
VectorFixedPointResult solve_tawss_fixed_point(
    const std::function<std::vector<double>(const std::vector<double>&)>& g,
    const std::function<double(int, double)>& no_ratio, const std::vector<double>& tau_start,
    const FixedPointOptions& options);

// One segment: the vector method with one component.
// g: the transfer function; no_ratio: tau -> C_NO,e / C_NO^b (Eq. 24a-b, 29), used by the stopping rule.
FixedPointResult solve_tawss_fixed_point(const std::function<double(double)>& g,
                                         const std::function<double(double)>& no_ratio, double tau_start,
                                         const FixedPointOptions& options);

}  // namespace vasotone
