#pragma once
// `vasotone global`: one periodic solve of the network with an Eq. 27 surrogate for the active segments
// (app/global_command.cpp binds the options and prints).
#include <string>
#include <vector>

#include "common/json.h"
#include "common/surrogate.h"
#include "runtime/commands/command_input.h"
#include "runtime/global/periodic.h"

namespace vasotone::commands {

struct GlobalOptions {
  ConfigInput input;
  std::string surrogate;  // "a,b,c,d" (cm^2, -, mmHg, cm^2); empty: Table 4 at lambda_a = 0.75
  std::string segment;    // active segment reported at the top level; empty: the first active one
  std::string waveform;   // CSV of every segment's waveforms over the physical beats; empty: none
  bool allow_long = false;  // run over 10^5 fixed steps or output samples a beat anyway (check_beat_work)
};

struct GlobalResult {
  std::vector<std::string> segments;  // names, by index
  std::vector<bool> active;           // by index
  int report = -1;                    // the reported segment, -1 if the network has no active one
  Surrogate law;                      // of every active segment
  PeriodicSolution solution;
  IntegrationMethod method = IntegrationMethod::Cvode;  // integration.method
  std::string integrator;  // what ran: integration.method's name, or a network file's (file_network_integrator)
  int physical_beats = 0;
  std::string waveform;               // the CSV written, or empty
  double seconds = 0;                 // wall time: parameters, solve and CSV
};

// Throws InputError (bad --surrogate / --segment / parameters, over 10^5 steps a beat without allow_long),
// SolverError, IoError.
GlobalResult run_global(const GlobalOptions& o);
Json global_json(const GlobalResult& r);
std::string global_text(const GlobalResult& r);

}  // namespace vasotone::commands
