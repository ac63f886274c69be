#pragma once
// Wall-clock seconds since a time point: for the timings that outputs report, never for results.
#include <chrono>

namespace vasotone {

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace vasotone
