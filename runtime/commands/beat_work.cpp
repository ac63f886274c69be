#include "runtime/commands/beat_work.h"

#include <utility>

#include <fmt/format.h>

#include "common/errors.h"

namespace vasotone::commands {

namespace {
// The integration key of the fixed steps a beat the method runs with, and its value; {nullptr, 0} for CVODE on a
// TOML network (adaptive steps).
std::pair<const char*, int> fixed_steps(const IntegrationParams& ip, bool file_network) {
  switch (ip.method) {
    case IntegrationMethod::BackwardEuler:
      return {"steps_per_beat", ip.steps_per_beat};
    case IntegrationMethod::RadauIIA:
      return {"radau_steps_per_beat", ip.radau_steps_per_beat};
    case IntegrationMethod::Sdirk3:  // generalized-alpha on a network file
      return file_network ? std::pair<const char*, int>{"steps_per_beat", ip.steps_per_beat}
                          : std::pair<const char*, int>{"sdirk_steps_per_beat", ip.sdirk_steps_per_beat};
    case IntegrationMethod::Cvode:  // generalized-alpha on a network file
      break;
  }
  return file_network ? std::pair<const char*, int>{"steps_per_beat", ip.steps_per_beat}
                      : std::pair<const char*, int>{nullptr, 0};
}
}  // namespace

void check_beat_work(const IntegrationParams& ip, bool file_network, bool allow_long, const std::string& command) {
  constexpr int kMaxPerBeat = 100000;
  auto [key, per_beat] = fixed_steps(ip, file_network);
  if (ip.samples_per_beat > per_beat) {
    key = "samples_per_beat";
    per_beat = ip.samples_per_beat;
  }
  if (per_beat > kMaxPerBeat && !allow_long)
    throw InputError(
        fmt::format("{}: {} steps or samples a beat (integration.{}) make each periodic solve minutes to "
                    "hours long; give --allow-long to run it anyway",
                    command, per_beat, key));
}

}  // namespace vasotone::commands
