#include "runtime/network/integrator.h"

#include "runtime/network/generalized_alpha.h"
#include "runtime/network/radau_iia.h"

namespace vasotone::network {

std::optional<Method> parse_method(const std::string& name) { return parse_choice<Method>(name); }

const char* method_name(Method m) { return to_string(m); }

std::unique_ptr<Integrator> make_integrator(Method m, NetworkModel& model, double dt, double rho, double atol,
                                            int max_iterations) {
  if (m == Method::RadauIIA) return std::make_unique<RadauIIA>(model, dt, atol, max_iterations);
  return std::make_unique<GeneralizedAlpha>(model, dt, rho, atol, max_iterations, false);
}

}  // namespace vasotone::network
