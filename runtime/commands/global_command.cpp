#include "runtime/commands/global_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/stopwatch.h"
#include "common/units.h"
#include "runtime/commands/beat_work.h"
#include "runtime/commands/surrogate_json.h"
#include "runtime/global/file_network.h"
#include "runtime/global/inflow.h"
#include "runtime/global/network.h"
#include "runtime/global/waveform_csv.h"

namespace vasotone::commands {

namespace {

Surrogate parse_surrogate(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (item.find_first_not_of(" \t", used) != std::string::npos) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError("--surrogate: '" + item + "' is not a number (expected a,b,c,d in cm^2, -, mmHg, cm^2)");
    }
  }
  if (v.size() != 4) throw InputError("--surrogate: expected four numbers a,b,c,d (cm^2, -, mmHg, cm^2)");
  for (double x : v)
    if (!std::isfinite(x)) throw InputError("--surrogate: values must be finite");
  if (!(v[2] > 0)) throw InputError("--surrogate: c must be > 0 mmHg");
  // A lumen law, as an ActiveVessel's (runtime/network/active_vessel.cpp): dA/dp = a b / c s (1 - s) >= 0 needs
  // a b >= 0, and then A(p) >= A(0) > 0 for p >= 0 (probe 2026-12-25, D11: a zero or negative area failed as a
  // solver error, exit 1).
  if (v[0] * v[1] < 0)
    throw InputError(
        fmt::format("--surrogate: a = {} cm^2 and b = {} have opposite signs: the area would fall with "
                    "the pressure (a negative compliance)",
                    v[0], v[1]));
  const double area0 = v[0] / (1.0 + std::exp(v[1])) + v[3];
  if (!(area0 > 0))
    throw InputError(
        fmt::format("--surrogate: the area at p = 0, a / (1 + e^b) + d = {:.4g} cm^2, must be > 0", area0));
  return Surrogate::from_paper_units(v[0], v[1], v[2], v[3]);
}

Json segment_json(const SegmentSummary& m, bool active) {
  Json j = Json::object();
  if (active) j["tawss_Pa"] = m.tawss;
  j["p_mean_mmHg"] = m.p_mean / units::mmHg;
  j["p_min_mmHg"] = m.p_min / units::mmHg;
  j["p_max_mmHg"] = m.p_max / units::mmHg;
  j["pulse_pressure_mmHg"] = (m.p_max - m.p_min) / units::mmHg;
  j["q_mean_mL_per_s"] = m.q_mean / units::mL_per_s;
  if (active) {
    j["r_mean_mm"] = m.r_mean / units::mm;
    j["r_min_mm"] = m.r_min / units::mm;
    j["r_max_mm"] = m.r_max / units::mm;
  }
  j["R_mean_mmHg_s_per_mL"] = m.R_mean / units::mmHg_s_per_mL;
  j["C_mean_mL_per_mmHg"] = m.C_mean / units::mL_per_mmHg;
  return j;
}

}  // namespace

GlobalResult run_global(const GlobalOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  const Parameters p = o.input.load();
  Network net(p);
  check_beat_work(p.integration, net.from_file(), o.allow_long, "global");
  if (!o.waveform.empty()) require_writable_file(o.waveform, "--waveform");  // before the solve
  GlobalResult r;
  r.law = o.surrogate.empty() ? Surrogate::table4_basal() : parse_surrogate(o.surrogate);
  const auto active = net.active_segments();
  for (int s : active) net.set_surrogate(s, r.law);
  if (active.empty() && !o.segment.empty()) throw InputError("--segment: the network has no active segment");
  r.report = o.segment.empty() ? (active.empty() ? -1 : active.front()) : net.segment_index(o.segment);
  const std::unique_ptr<Inflow> inflow =
      net.from_file() ? net.file_network().inflow_at(p.heart.rate, p.heart) : make_inflow(p);
  r.solution = solve_periodic(net, *inflow, p.integration);
  if (!o.waveform.empty()) write_waveform_csv(o.waveform, net, r.solution);
  r.seconds = seconds_since(t_start);
  r.segments = net.segment_names();
  for (std::size_t s = 0; s < r.segments.size(); ++s)
    r.active.push_back(std::find(active.begin(), active.end(), static_cast<int>(s)) != active.end());
  r.method = p.integration.method;
  r.integrator = net.from_file() ? file_network_integrator(r.method) : to_string(r.method);
  r.physical_beats = p.integration.physical_beats;
  r.waveform = o.waveform;
  return r;
}

Json global_json(const GlobalResult& r) {
  const PeriodicSolution& sol = r.solution;
  Json j = Json::object();
  if (r.report >= 0) {
    j["segment"] = r.segments[r.report];
    Json top = segment_json(sol.segments[r.report], true);
    for (const char* k : {"tawss_Pa", "p_mean_mmHg", "p_min_mmHg", "p_max_mmHg", "pulse_pressure_mmHg",
                          "q_mean_mL_per_s", "r_mean_mm", "r_min_mm", "r_max_mm", "R_mean_mmHg_s_per_mL",
                          "C_mean_mL_per_mmHg"})
      j[k] = top[k];
  }
  j["beats_to_periodic"] = sol.beats_to_periodic;
  j["periodic_change"] = sol.periodic_change;
  j["physical_beats"] = r.physical_beats;
  j["heart_rate_bpm"] = 60.0 / sol.period;
  j["method"] = to_string(r.method);
  j["integrator"] = r.integrator;
  j["steps"] = sol.steps;
  j["surrogate"] = eq27_json(r.law);
  Json segs = Json::object();
  for (std::size_t s = 0; s < r.segments.size(); ++s) segs[r.segments[s]] = segment_json(sol.segments[s], r.active[s]);
  j["segments"] = segs;
  j["seconds"] = r.seconds;
  return j;
}

std::string global_text(const GlobalResult& r) {
  const PeriodicSolution& sol = r.solution;
  std::string h;
  if (r.report >= 0) {
    const auto& m = sol.segments[r.report];
    h += fmt::format(
        "segment '{}': TAWSS {:.4f} Pa | p mean {:.2f} mmHg ({:.2f}..{:.2f}) | q mean {:.2f} mL/s | r mean {:.3f} mm "
        "({:.3f}..{:.3f})\n",
        r.segments[r.report], m.tawss, m.p_mean / units::mmHg, m.p_min / units::mmHg, m.p_max / units::mmHg,
        m.q_mean / units::mL_per_s, m.r_mean / units::mm, m.r_min / units::mm, m.r_max / units::mm);
  }
  h +=
      fmt::format("{}: periodic after {} beats (change {:.1e}), {} physical beats, {} steps, {:.2f} ms\n", r.integrator,
                  sol.beats_to_periodic, sol.periodic_change, r.physical_beats, sol.steps, r.seconds * 1e3);
  if (!r.waveform.empty()) h += "waveforms written to " + r.waveform + "\n";
  return h;
}

}  // namespace vasotone::commands
