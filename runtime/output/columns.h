#pragma once
// The output columns of a study, written once (issue 28 item 4): the slow-step quantities of an active segment
// (slow.csv, results.h5 /slow, `run --json`, the output expressions of `sensitivity`, the Python module's
// RunResult.segments) and the fast-time waveforms of every segment (results.h5 /fast/step_KKKK, the Python
// module's RunResult.waveforms). A new column is one line here (docs/development.md, "Newcomer's task: a new
// scenario output column").
#include <array>
#include <iterator>
#include <vector>

#include "common/units.h"
#include "runtime/coupling/scenario_result.h"
#include "runtime/global/network.h"
#include "runtime/global/periodic.h"

namespace vasotone {

// One slow-step column: its key (with its unit), the unit as output expressions print it, the factor from SI, and
// the SI value of a segment's step.
struct SlowColumn {
  const char* key;
  const char* unit;
  double scale;  // SI -> the key's unit
  double (*value)(const SegmentStep&);
};
inline constexpr SlowColumn kSlowColumns[] = {
    {"p_mean_mmHg", "mmHg", 1 / units::mmHg, [](const SegmentStep& s) { return s.p_mean; }},
    {"pulse_pressure_mmHg", "mmHg", 1 / units::mmHg, [](const SegmentStep& s) { return s.pulse_pressure; }},
    {"tawss_Pa", "Pa", 1.0, [](const SegmentStep& s) { return s.tawss; }},
    {"r_mean_mm", "mm", 1 / units::mm, [](const SegmentStep& s) { return s.r_mean; }},
    {"r_unloaded_mm", "mm", 1 / units::mm, [](const SegmentStep& s) { return s.r_unloaded; }},
    {"no_endothelial_ratio", "1", 1.0, [](const SegmentStep& s) { return s.no_endothelial_ratio; }},
    {"no_media_mean_ratio", "1", 1.0, [](const SegmentStep& s) { return s.media.no_ratio; }},
    {"ros_media_mean_ratio", "1", 1.0, [](const SegmentStep& s) { return s.media.ros_ratio; }},
    {"lambda_a_media_mean", "1", 1.0, [](const SegmentStep& s) { return s.media.lambda_a; }},
    {"R_mmHg_s_per_mL", "mmHg s/mL", 1 / units::mmHg_s_per_mL, [](const SegmentStep& s) { return s.R_mean; }},
    {"C_mL_per_mmHg", "mL/mmHg", 1 / units::mL_per_mmHg, [](const SegmentStep& s) { return s.C_mean; }},
};

// One waveform column: its key and the SI value of one unit of it (the samples are divided by it).
struct WaveColumn {
  const char* key;
  double unit;  // SI value of the key's unit
  double SegmentState::*field;
};
inline constexpr WaveColumn kWaveColumns[] = {
    {"p_mmHg", units::mmHg, &SegmentState::p},
    {"q_mL_per_s", units::mL_per_s, &SegmentState::q},
    {"r_mm", units::mm, &SegmentState::radius},
    {"tau_Pa", 1.0, &SegmentState::tau},
    {"R_mmHg_s_per_mL", units::mmHg_s_per_mL, &SegmentState::resistance},
    {"C_mL_per_mmHg", units::mL_per_mmHg, &SegmentState::compliance},
};
using WaveColumns = std::array<std::vector<double>, std::size(kWaveColumns)>;

// The waveform columns of segment s over the samples of sol (kWaveColumns order, in the keys' units); net holds
// the lumen laws the solution was computed with.
inline WaveColumns waveform_columns(const Network& net, const PeriodicSolution& sol, int s) {
  WaveColumns out;
  for (auto& c : out) c.reserve(sol.t.size());
  for (std::size_t n = 0; n < sol.t.size(); ++n) {
    const SegmentState st = net.segment_state(s, sol.y[n], sol.f[n]);
    for (std::size_t c = 0; c < out.size(); ++c) out[c].push_back(st.*(kWaveColumns[c].field) / kWaveColumns[c].unit);
  }
  return out;
}

}  // namespace vasotone
