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
// Reading or writing a file failed for a reason outside the input's content (permission denied, disk full,
// a directory where a file should be): main prints the path and exits 1.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// A broken contract inside vasotone (a bug, not bad input): main prints "internal error" and exits 1.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};
// Contract check that stays on in every build type: throws InternalError naming the condition and place.
#define VASOTONE_EXPECT(cond)                                                                              \
  do {                                                                                                     \
    if (!(cond))                                                                                           \
      throw ::vasotone::InternalError(std::string(__FILE__) + ":" + std::to_string(__LINE__) + ": " #cond); \
  } while (false)
}  // namespace vasotone
