#pragma once
// CSV of the fast-time waveforms over the physical beats: t, and per segment P±, Q±, p_s, q_s, r_s, tau_s.
#include <string>

#include "runtime/global/network.h"
#include "runtime/global/periodic.h"

namespace vasotone {
// Writes to path via a temporary file renamed at the end, so a failed write leaves nothing that looks complete.
void write_waveform_csv(const std::string& path, const Network& net, const PeriodicSolution& sol);
}  // namespace vasotone
