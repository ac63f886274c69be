#pragma once
// `vasotone network FILE.json`: a network in svZeroDSolver's JSON format run with the file's own
// simulation_parameters (runtime/network/, docs/network.md); app/network_command.cpp binds the options and prints.
#include <optional>
#include <string>

#include "common/json.h"
#include "runtime/commands/command_input.h"
#include "runtime/network/integrator.h"
#include "runtime/network/output.h"
#include "runtime/network/simulation.h"

namespace vasotone::commands {

struct NetworkOptions {
  ConfigInput input;      // --config / --set do not apply (InputError if given): the file carries its own parameters
  std::string file;       // the network JSON
  std::string text;       // or the JSON itself (the Python module's dict); `file` then only names it in messages
  std::string csv;        // OUT.csv in the peer's layout; empty: none
  bool periodic = false;  // the last beat of the converged periodic state instead of the file's cycles
  std::optional<network::Method> method;  // --method: "radau-iia" | "generalized-alpha"; none: the default (radau-iia)
  // --periodic-tolerance: the beat-start change that ends the beats (docs/network.md: 1e-6 leaves the default
  // integrator's error on systemic-77 at 2.9e-7 / 1.5e-5 of the peaks; 1e-10 takes 53 beats instead of 6)
  double periodic_tolerance = 1e-6;
  int max_beats = 500;
  bool allow_long = false;   // run a file estimated at over an hour or 4 GiB of stored states anyway
  LineSink note;             // the estimate of a long run (stderr); may be empty
  bool json_results = true;  // the results table in network_json (the CLI sets it from --json: the text summary
                             // does not pay for a JSON copy of every row)
};

struct NetworkResult {
  std::string file, csv;
  std::string method;  // the unsteady run's integrator
  bool periodic = false, variable_based = false, mean_only = false, json_results = true;
  int unknowns = 0, blocks = 0, vessels = 0;
  double period = 0, dt = 0;
  int cycles = 0;  // cycles integrated after the steady start (--periodic: the beats it took, the last included)
  long steps = 0, newton_iterations = 0;
  double cycle_change = 0;  // --periodic: the last beat-start change (scaled, max norm)
  network::OutputTable table;
  double seconds = 0;  // wall time: read, run, CSV
};

// The work a file asks for, estimated before it runs (docs/network.md "Limits").
struct NetworkEstimate {
  double steps = 0;    // time steps, the steady start's included (--periodic: for 50 beats)
  double seconds = 0;  // from a cost per unknown and step measured on binary trees (docs/benchmarks.md)
  double bytes = 0;    // the stored states and the output table
};
NetworkEstimate estimate_network_run(const NetworkOptions& o, int unknowns, const network::SimulationParameters& p);

// InputError (bad file, --config/--set given, a run over an hour or 4 GiB without allow_long), SolverError,
// IoError (the CSV; an unwritable --csv is found before the run).
NetworkResult run_network(const NetworkOptions& o);
Json network_json(const NetworkResult& r);
std::string network_text(const NetworkResult& r);

}  // namespace vasotone::commands
