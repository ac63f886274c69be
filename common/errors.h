#pragma once
#include <stdexcept>
#include <string>

namespace vasotone {
// A mistake in what the user gave us (config, CLI, input file): main prints one line and exits 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// A solver that could not do its job (no convergence, singular system): main exits 1.
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
}  // namespace vasotone
