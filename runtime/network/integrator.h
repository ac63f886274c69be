#pragma once
// The time integrators of the network DAE behind one interface (docs/network.md "Integration"): one output
// interval at a time, so that the runs (runtime/network/simulation.h) and the periodic mode step exactly on the
// file's output points whatever the integrator does inside an interval.
//   radau-iia          (the default) 3-stage Radau IIA, order 5, L-stable, stiffly accurate, on a grid made of the
//                      output points and every sample time of the file's time series (the kinks of the
//                      piecewise-linear inputs), runtime/network/radau_iia.h;
//   generalized-alpha  the peer's scheme at the output step, runtime/network/generalized_alpha.h.
#include <memory>
#include <optional>
#include <string>

#include "common/choices.h"
#include "runtime/network/model.h"

namespace vasotone::network {
enum class Method { RadauIIA, GeneralizedAlpha };
}  // namespace vasotone::network

namespace vasotone {
// The integrator names, once (common/choices.h): `vasotone network --method`, the Python module's method.
template <>
struct Choice<network::Method> {
  static constexpr ChoiceNames<network::Method> names[] = {{network::Method::RadauIIA, "radau-iia"},
                                                           {network::Method::GeneralizedAlpha, "generalized-alpha"}};
};
}  // namespace vasotone

namespace vasotone::network {

std::optional<Method> parse_method(const std::string& name);  // parse_choice<Method>
const char* method_name(Method m);                            // to_string(m)

class Integrator {
 public:
  virtual ~Integrator() = default;
  // From `old` at time t to t + dt() (one output interval). SolverError naming the time if a step fails.
  virtual State advance(const State& old, double t) = 0;
  virtual double dt() const = 0;
  virtual long steps() const = 0;  // time steps taken (an interval split at a kink counts its pieces)
  virtual long newton_iterations() const = 0;
};

// The integrator `m` of the unsteady run at the output step dt; rho (generalized-alpha), atol and max_iterations
// (Newton: max |residual| <= atol, at most max_iterations solves per step) as the file's simulation_parameters.
std::unique_ptr<Integrator> make_integrator(Method m, NetworkModel& model, double dt, double rho, double atol,
                                            int max_iterations);

}  // namespace vasotone::network
