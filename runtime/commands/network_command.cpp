#include "runtime/commands/network_command.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/stopwatch.h"
#include "runtime/network/json_reader.h"
#include "runtime/network/simulation.h"

namespace vasotone::commands {

namespace {

// Seconds per unknown and time step of a generalized-alpha step with KLU, measured on make_tree.py trees at 1000
// steps per cycle (2026-12-25, 2 cores: 0.31 us at 1148 unknowns, 0.36 at 4604, 0.66 at 18428): the factor grows
// with the size (cache misses of the larger factors), which (1 + n / 15000) follows within 10 %.
double seconds_per_unknown_step(int unknowns) { return 0.3e-6 * (1.0 + unknowns / 15000.0); }

// Beats the periodic mode is estimated at: Anderson mixing converges the shipped and peer files in 4 to 41 beats.
constexpr double kEstimatedPeriodicBeats = 50;

// Refused up front without --allow-long (the `run` pattern): over an hour or 4 GiB of stored states.
void check_network_size(const NetworkOptions& o, int unknowns, const network::SimulationParameters& p) {
  const NetworkEstimate e = estimate_network_run(o, unknowns, p);
  if ((e.seconds > 3600 || e.bytes > 4.0 * (1 << 30)) && !o.allow_long)
    throw InputError(fmt::format("network: '{}' asks for {:.3g} time steps of {} unknowns, estimated at {:.0f} min and "
                                 "{:.3g} GiB of stored states; give --allow-long to run it anyway",
                                 o.file, e.steps, unknowns, e.seconds / 60, e.bytes / (1 << 30)));
  if (e.seconds > 10 && o.note)
    o.note(fmt::format("network: {:.3g} time steps of {} unknowns, estimated at {:.0f} s", e.steps, unknowns,
                       e.seconds));
}

// --csv naming the network file itself (another spelling, a hard link): the CSV would replace the input (probe
// 2026-12-25, D13).
void refuse_csv_onto_input(const NetworkOptions& o) {
  if (o.csv.empty() || !o.text.empty()) return;
  std::error_code ec;
  if (o.csv == o.file || std::filesystem::equivalent(o.csv, o.file, ec))
    throw InputError(
        fmt::format("--csv: '{}' is the network file itself: the results would overwrite their input; "
                    "give another name",
                    o.csv));
}

}  // namespace

NetworkEstimate estimate_network_run(const NetworkOptions& o, int unknowns, const network::SimulationParameters& p) {
  const double per_cycle = p.points_per_cycle - 1.0;
  const double cycles = o.periodic ? kEstimatedPeriodicBeats : p.cycles;
  NetworkEstimate e;
  e.steps = (p.steady_initial ? 31.0 : 0.0) + cycles * per_cycle;
  e.seconds = e.steps * unknowns * seconds_per_unknown_step(unknowns);
  const double stored = o.periodic || !p.output_all_cycles ? p.points_per_cycle
                                                           : cycles * per_cycle / p.output_interval + 1.0;
  e.bytes = stored * unknowns * 8.0 * 3.0;  // the states, their derivatives and the output table
  return e;
}

NetworkResult run_network(const NetworkOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!o.input.config.empty() || !o.input.sets.empty())
    throw InputError("network: --config and --set do not apply (the file carries its own simulation_parameters)");
  if (o.file.empty() && o.text.empty()) throw InputError("network: FILE.json is required");
  refuse_csv_onto_input(o);
  network::NetworkFile f = o.text.empty() ? network::read_network_file(o.file)
                                          : network::read_network_text(o.text, o.file.empty() ? "network" : o.file);
  if (o.method) {
    f.simulation.method = *o.method;
  }
  network::NetworkModel& m = *f.model;
  network::SimulationParameters planned = f.simulation;
  planned.cycles = static_cast<int>(network::cycles_to_run(m, f.simulation));  // the derived count, checked
  check_network_size(o, m.size(), planned);
  if (!o.csv.empty()) require_writable_file(o.csv, "--csv");  // before the work, not after it
  const network::Trajectory t =
      o.periodic ? network::periodic_state(m, f.simulation, f.initial, o.periodic_tolerance, o.max_beats)
                 : network::simulate(m, f.simulation, f.initial);
  NetworkResult r;
  r.file = o.file;
  r.csv = o.csv;
  r.periodic = o.periodic;
  r.method = network::method_name(f.simulation.method);
  r.json_results = o.json_results;
  r.variable_based = f.simulation.output_variable_based;
  r.mean_only = f.simulation.output_mean_only;
  r.unknowns = m.size();
  r.blocks = static_cast<int>(m.elements().size());
  for (const auto& e : m.elements()) r.vessels += e->category() == network::Category::Vessel;
  r.period = m.period();
  r.dt = m.period() / (f.simulation.points_per_cycle - 1.0);
  r.cycles = t.cycles;
  r.steps = t.steps;
  r.newton_iterations = t.newton_iterations;
  r.cycle_change = t.cycle_change;
  r.table = network::output_table(m, t, network::output_options(f.simulation));
  // The output layer (common/atomic_file.h): a temporary renamed onto the name only when whole.
  if (!o.csv.empty()) write_file_atomically(o.csv, "--csv", network::to_csv(r.table));
  r.seconds = seconds_since(t0);
  return r;
}

Json network_json(const NetworkResult& r) {
  Json j = Json::object();
  j["file"] = r.file;
  j["csv"] = r.csv;
  j["layout"] = r.variable_based ? "variable" : "vessel";
  j["mean_only"] = r.mean_only;
  Json s = Json::object();
  s["periodic"] = r.periodic;
  s["method"] = r.method;
  s["cycles"] = r.cycles;
  s["steps"] = r.steps;
  s["newton_iterations"] = r.newton_iterations;
  if (r.periodic) s["cycle_change"] = r.cycle_change;
  s["cardiac_period"] = r.period;
  s["time_step"] = r.dt;
  s["unknowns"] = r.unknowns;
  s["blocks"] = r.blocks;
  s["vessels"] = r.vessels;
  s["seconds"] = r.seconds;
  j["summary"] = s;
  if (!r.json_results) return j;  // --json not asked for: the summary line only
  Json names = Json::array();
  for (const std::string& n : r.table.names) names.push_back(n);
  Json results = Json::object();
  results["name"] = names;
  results["time"] = r.table.times;  // NaN (mean rows) is written as null
  for (std::size_t c = 0; c < r.table.columns.size(); ++c) {
    std::vector<double> col;
    col.reserve(r.table.values.size());
    for (const auto& row : r.table.values) col.push_back(row[c]);
    results[r.table.columns[c]] = col;
  }
  j["results"] = results;
  return j;
}

std::string network_text(const NetworkResult& r) {
  std::string h = fmt::format("{}: {} blocks ({} vessels), {} unknowns; ", r.file, r.blocks, r.vessels, r.unknowns);
  if (r.periodic)
    h += fmt::format("periodic after {} beats (change {:.1e}), ", r.cycles, r.cycle_change);
  else
    h += fmt::format("{} cycles, ", r.cycles);
  h += fmt::format("{} {} steps, output step {:.6g} (period {:.6g}), {} Newton iterations, {:.2f} ms\n", r.steps,
                   r.method, r.dt, r.period, r.newton_iterations, r.seconds * 1e3);
  if (!r.csv.empty()) h += fmt::format("{} rows written to {}\n", r.table.names.size(), r.csv);
  return h;
}

}  // namespace vasotone::commands
