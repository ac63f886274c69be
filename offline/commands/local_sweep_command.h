#pragma once
// `vasotone local sweep` — pressure sweep of the FE cross-section and its Eq. 27 fit (issue 3; paper Sect. 2.3,
// 2.4.1, Fig. 4 / Table 4 runs). app/fe/local_sweep_command.cpp binds the options and prints.
//
//   vasotone local sweep [--lambda-a X | --tawss-ratio R | --no-ratio N] [--tau-basal-Pa T] [--table F]
//                        [--mean-pressure-mmHg P] [--vtu DIR] [--config F] [--set k=v ...] [--json]
//
// --lambda-a imposes a uniform SMC active stretch in the healthy media with lambda_s from Eq. 26 (default:
// tone.lambda_basal). The element state is built by one function, sweep_element_state(), so other state sources
// (e.g. the chemistry's NO field) plug in there.
// --tawss-ratio / --no-ratio (chemistry, issue 4): the lambda_a field is the steady chemistry's (Eq. 22-26,
// offline/chemistry/wall_chemistry.h) for that endothelial level, with the diffusion in the wall state at
// --mean-pressure-mmHg (default 94 mmHg, the paper's basal segment mean); tau_b is the global model's basal TAWSS
// (tau_basal.h; --table picks the table) unless --tau-basal-Pa T is given.
#include <limits>
#include <string>
#include <vector>

#include "common/json.h"
#include "common/parameters.h"
#include "offline/commands/tau_basal.h"
#include "offline/fe/cross_section_model.h"
#include "offline/sweep/pressure_sweep.h"

namespace vasotone::commands {

struct LocalSweepOptions {
  ConfigInput input;
  double lambda_a = std::numeric_limits<double>::quiet_NaN();  // NaN: tone.lambda_basal
  std::string vtu_dir;                                         // empty: no VTU files
  // Chemistry-determined lambda_a field (issue 4): NaN = not used.
  double tawss_ratio = std::numeric_limits<double>::quiet_NaN();
  double no_ratio = std::numeric_limits<double>::quiet_NaN();
  TauBasalOptions tau_basal;
  double mean_pressure_mmHg = 94.0;
  LocalModelFactory full_factory;  // for tau_b from the global model where the table does not cover
  LineSink note;                   // what is run, tau_b's source (stderr, silent with --json)
};

// The per-element inelastic state of the sweep and how it was chosen (for the output).
struct SweepState {
  std::vector<offline::InelasticState> state;
  Json description = Json::object();
  std::string summary;
};

struct LocalSweepResult {
  Parameters parameters;
  SweepState state;                      // its `state` vector is not kept (moved into the sweep)
  offline::SweepResult sweep;
  offline::CrossSectionModel::Stats stats;
  int elements = 0;
  std::vector<double> radius, fitted;    // at the sweep pressures: FE radius, Eq. 27 area
  std::string vtu_dir;
  double seconds = 0;
};

LocalSweepResult run_local_sweep(const LocalSweepOptions& o);
Json local_sweep_json(const LocalSweepResult& r);
std::string local_sweep_text(const LocalSweepResult& r);

}  // namespace vasotone::commands
