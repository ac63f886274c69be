#pragma once
// The global model's work a beat, guarded alike by `vasotone run` and `vasotone global` (probe 2026-12-25, D2:
// 10^7 Radau steps a beat ran for hours, unseen by any estimate).
#include <string>

#include "common/parameters.h"

namespace vasotone::commands {

// The fixed steps or output samples a beat the integration keys ask for, beyond 10^5 (the defaults: 100-2000),
// refused without allow_long: InputError "COMMAND: N steps or samples a beat (integration.KEY) make each periodic
// solve minutes to hours long; give --allow-long to run it anyway". The key is the one the integrator reads: on a
// network file backward Euler and generalized-alpha (every method but radau-iia) take steps_per_beat, Radau IIA
// radau_steps_per_beat (runtime/global/file_network.h); on a TOML network backward Euler steps_per_beat, SDIRK3
// sdirk_steps_per_beat, CVODE none (adaptive); samples_per_beat for every method.
void check_beat_work(const IntegrationParams& ip, bool file_network, bool allow_long, const std::string& command);

}  // namespace vasotone::commands
