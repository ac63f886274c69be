#pragma once
// `vasotone local chem` — NO/ROS reaction-diffusion in the wall and its control of tone (issue 4; paper
// Sect. 2.2.3-2.2.4, 3.1, Fig. 7). app/fe/local_chem_command.cpp binds the options and prints.
//
//   vasotone local chem [--tawss-ratio R | --no-ratio N] [--ramp-min T] [--duration-min T] [--steady]
//                       [--tau-basal-Pa T] [--table F] [--mean-pressure-mmHg P] [--profile-times-min t1,t2,...]
//                       [--profile-theta-deg TH] [--element-fields] [--vtu DIR] [--config F] [--set k=v] [--json]
//
// From the basal state (C = C^b, lambda_a = lambda_b), the endothelial TAWSS goes to R tau_b (Eq. 24, 29) or
// the endothelial NO ratio to N (ROS at basal, Eq. 24a) linearly over --ramp-min, then is held until
// --duration-min; --steady solves the steady state at the target directly. The wall deformation the
// diffusion uses is the FE state at --mean-pressure-mmHg (docs/model.md §2, default 94 mmHg, the paper's basal
// segment mean). tau_b is the global model's basal TAWSS by default (the basal periodic solve as `run` does it,
// on the table path: tau_basal.h; --table picks the table), --tau-basal-Pa T overrides it; the output says which.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "common/json.h"
#include "common/parameters.h"
#include "offline/chemistry/wall_chemistry.h"
#include "offline/commands/tau_basal.h"
#include "offline/fe/cross_section_model.h"

namespace vasotone::commands {

struct LocalChemOptions {
  ConfigInput input;
  double tawss_ratio = std::numeric_limits<double>::quiet_NaN();
  double no_ratio = std::numeric_limits<double>::quiet_NaN();
  double ramp_min = 2.0;
  double duration_min = 30.0;
  bool steady = false;
  TauBasalOptions tau_basal;
  double mean_pressure_mmHg = 94.0;
  std::vector<double> profile_times_min;
  double profile_theta_deg = 0.0;
  bool element_fields = false;
  std::string vtu_dir;
  bool allow_long = false;
  LocalModelFactory full_factory;  // for tau_b from the global model where the table does not cover
  LineSink note;                   // what is run, tau_b's source (stderr, silent with --json)
};

// The wall: mechanics when the diffusion needs the deformation or VTU output is asked for.
struct ChemWall {
  std::unique_ptr<offline::CrossSectionModel> model;  // null without mechanics
  std::unique_ptr<offline::WallChemistry> wc;
};

// The chemistry run: media means over time, the profiles at the requested times, the solver counts.
struct ChemRun {
  std::vector<double> ts, s_en, s_no, s_ros, s_la, s_wall;
  Json series = Json::object();
  Json profiles = Json::array();
  offline::ChemCouplingReport rep;
};

struct LocalChemResult {
  LocalChemOptions options;  // as run (the formatters read the mode and the requested outputs)
  Parameters parameters;
  ChemWall wall;             // in its final state
  offline::EndothelialState target;
  TauBasal tau_b;            // only with a TAWSS target
  Json target_json = Json::object();
  ChemRun run;
  offline::WallSummary summary;
  offline::RadialProfile profile;
  double r_basal = 0, r_end = 0;  // lumen radius at p_mean, basal and final (NaN without mechanics)
  double seconds = 0;
};

LocalChemResult run_local_chem(const LocalChemOptions& o);
Json local_chem_json(const LocalChemResult& r);
std::string local_chem_text(const LocalChemResult& r);

}  // namespace vasotone::commands
