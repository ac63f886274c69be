#include "common/newton.h"

#include <fmt/format.h>

namespace vasotone::nonlinear {

const char* to_string(Status s) {
  switch (s) {
    case Status::Converged:
      return "converged";
    case Status::MaxIterations:
      return "no convergence";
    case Status::NotAdmissible:
      return "residual not evaluable (non-finite or outside the domain)";
    case Status::Singular:
      return "singular Jacobian or non-finite Newton step";
    case Status::LineSearchFailed:
      return "line search found no acceptable step";
  }
  return "unknown status";
}

std::string Result::message() const {
  return fmt::format("{} after {} iterations (residual {:.3e}, last step length {:g})", to_string(status), iterations,
                     residual, step_length);
}

}  // namespace vasotone::nonlinear
