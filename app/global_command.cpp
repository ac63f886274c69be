// `vasotone global`: one periodic solve of the network with an Eq. 27 surrogate for the active segments.
#include <chrono>
#include <cstdio>
#include <sstream>

#include "common/errors.h"
#include "common/units.h"
#include "app/commands.h"
#include "runtime/inflow.h"
#include "runtime/network.h"
#include "runtime/periodic.h"
#include "runtime/waveform_csv.h"

namespace vasotone::cli {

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

void register_global(CLI::App& app) {
  auto* sub = app.add_subcommand("global", "one periodic solve of the 0D network (active segments from Eq. 27)");
  static CommonOptions o;
  static std::string surrogate_text, waveform, segment;
  add_common_options(sub, o);
  sub->add_option("--surrogate", surrogate_text,
                  "Eq. 27 coefficients a,b,c,d (cm^2, -, mmHg, cm^2) for every active segment; default: Table 4 at "
                  "lambda_a = 0.75 (1.749,1.669,73.509,0.273)");
  sub->add_option("--segment", segment, "active segment reported at the top level (default: the first active one)");
  sub->add_option("--waveform", waveform, "write t, P±, Q±, p_s, q_s, r_s, tau_s of every segment over the physical beats (CSV)");
  sub->callback([] {
    const auto t_start = std::chrono::steady_clock::now();
    const Parameters p = o.load();
    Network net(p);
    const Surrogate law = surrogate_text.empty() ? Surrogate::table4_basal() : parse_surrogate(surrogate_text);
    const auto active = net.active_segments();
    for (int s : active) net.set_surrogate(s, law);
    if (active.empty() && !segment.empty()) throw InputError("--segment: the network has no active segment");
    const int report = segment.empty() ? (active.empty() ? -1 : active.front()) : net.segment_index(segment);
    const auto inflow = make_inflow(p);
    const PeriodicSolution sol = solve_periodic(net, *inflow, p.integration);
    if (!waveform.empty()) write_waveform_csv(waveform, net, sol);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

    Json j = Json::object();
    if (report >= 0) {
      j["segment"] = net.segment_names()[report];
      Json top = segment_json(sol.segments[report], true);
      for (const char* k : {"tawss_Pa", "p_mean_mmHg", "p_min_mmHg", "p_max_mmHg", "pulse_pressure_mmHg",
                            "q_mean_mL_per_s", "r_mean_mm", "r_min_mm", "r_max_mm", "R_mean_mmHg_s_per_mL",
                            "C_mean_mL_per_mmHg"})
        j[k] = top[k];
    }
    j["beats_to_periodic"] = sol.beats_to_periodic;
    j["periodic_change"] = sol.periodic_change;
    j["physical_beats"] = p.integration.physical_beats;
    j["heart_rate_bpm"] = 60.0 / sol.period;
    j["method"] = p.integration.method;
    j["steps"] = sol.steps;
    Json sj = Json::object();
    sj["a_cm2"] = law.a / units::cm2;
    sj["b"] = law.b;
    sj["c_mmHg"] = law.c / units::mmHg;
    sj["d_cm2"] = law.d / units::cm2;
    j["surrogate"] = sj;
    Json segs = Json::object();
    for (std::size_t s = 0; s < net.segment_names().size(); ++s) {
      const bool is_active = std::find(active.begin(), active.end(), static_cast<int>(s)) != active.end();
      segs[net.segment_names()[s]] = segment_json(sol.segments[s], is_active);
    }
    j["segments"] = segs;
    j["seconds"] = seconds;

    char buf[512];
    std::string human;
    if (report >= 0) {
      const auto& m = sol.segments[report];
      std::snprintf(buf, sizeof buf,
                    "segment '%s': TAWSS %.4f Pa | p mean %.2f mmHg (%.2f..%.2f) | q mean %.2f mL/s | r mean %.3f mm "
                    "(%.3f..%.3f)\n",
                    net.segment_names()[report].c_str(), m.tawss, m.p_mean / units::mmHg, m.p_min / units::mmHg,
                    m.p_max / units::mmHg, m.q_mean / units::mL_per_s, m.r_mean / units::mm, m.r_min / units::mm,
                    m.r_max / units::mm);
      human += buf;
    }
    std::snprintf(buf, sizeof buf, "%s: periodic after %d beats (change %.1e), %d physical beats, %ld steps, %.2f ms\n",
                  p.integration.method.c_str(), sol.beats_to_periodic, sol.periodic_change, p.integration.physical_beats,
                  sol.steps, seconds * 1e3);
    human += buf;
    if (!waveform.empty()) human += "waveforms written to " + waveform + "\n";
    emit(o, j, human);
  });
}

}  // namespace vasotone::cli
