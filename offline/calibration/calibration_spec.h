#pragma once
// The calibration spec of `vasotone calibrate SPEC.toml` (docs/calibration.md section 2): the data, the
// base parameters, the free parameters with their bounds, the curves' tone states, the optimiser.
//
//   data = "table4_pressure_area.csv"          # CSV (calibration_data.h), relative to the spec file
//   config = "base.toml"                       # optional base config (relative to the spec file)
//   set = ["geometry.mesh_refinement=1"]       # optional fixed overrides, applied after config
//   residual = "relative"                      # "relative": (model - data) / data; "absolute": model - data
//   [optimizer]                                # all optional
//   global = "GN_CRS2_LM"                      # NLopt global derivative-free stage, or "none"
//   global_evaluations = 0                     # 0: 20 (n + 1)
//   local_evaluations = 0                      # LN_BOBYQA polish; 0: 30 (n + 1)
//   x_tolerance = 1e-4                         # BOBYQA stop: step in the scaled [0, 1] variables
//   seed = 1                                   # nlopt::srand: the global stage is deterministic
//   hessian_step = 0.01                        # identifiability: central-difference step in ln(value)
//   threads = 2                                # curves evaluated in parallel
//   global_set = ["geometry.mesh_circumferential=48"]  # overrides for the global stage only
//   [[parameter]]                              # one per free parameter
//   name = "elastin"                           # label (default: the first key)
//   keys = ["media.elastin_shear_modulus_kPa", "adventitia.elastin_shear_modulus_kPa"]
//   factor = true                              # value multiplies each key's base value (tied factor);
//                                              # false (default): every key is set to the value;
//                                              # a key in several factors takes their product
//   lower = 0.5; upper = 4; start = 1          # bounds and start of the value (start default: base)
//   log = true                                 # optimise ln(value) (default when lower > 0)
//   [curves.ID]                                # tone state of curve ID when the data has no lambda_a:
//   lambda_a = 0.75                            # a uniform lambda_a, or
//   tone = "basal"                             # tone.lambda_basal | "min" | "max" (may be free keys)
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/parameters.h"

namespace vasotone::offline {

struct FreeParameter {
  std::string name;
  std::vector<std::string> keys;  // "section.key", real-valued keys of the parameter registry
  bool factor = false;
  double lower = 0.0, upper = 0.0;
  double start = std::numeric_limits<double>::quiet_NaN();  // NaN: the base value (1 for a factor)
  bool log_scale = true;
};

struct CurveTone {
  double lambda_a = std::numeric_limits<double>::quiet_NaN();
  std::optional<CurveToneState> tone;  // "basal", "min", "max"; none: lambda_a is given
};

struct OptimizerSpec {
  GlobalOptimizer global = GlobalOptimizer::Crs2Lm;  // "GN_CRS2_LM" | "GN_DIRECT_L" | "GN_ISRES" | "none"
  int global_evaluations = 0;
  int local_evaluations = 0;
  double x_tolerance = 1e-4;
  unsigned seed = 1;
  double hessian_step = 0.01;
  int threads = 2;
  // Overrides for the global stage only (e.g. a coarser mesh: it only has to find the basin; the polish and
  // the Hessian run on the spec's own parameters).
  std::vector<std::string> global_set;
};

struct CalibrationSpec {
  std::string path;         // the spec file
  std::string data_path;    // resolved against the spec's folder
  std::string config_path;  // resolved; empty: none
  std::vector<std::string> sets;
  CalibrationResidual residual = CalibrationResidual::Relative;  // "relative" | "absolute"
  OptimizerSpec optimizer;
  std::vector<FreeParameter> parameters;
  std::map<std::string, CurveTone> curves;
};

// `origin` is the spec's path (messages, and the folder relative paths are resolved against).
CalibrationSpec parse_calibration_spec(const std::string& text, const std::string& origin);
CalibrationSpec read_calibration_spec(const std::string& path);

// The value (config units) of the real key "section.key" in p; InputError naming `where` if it is not one.
double key_value(const Parameters& p, const std::string& key, const std::string& where);
// Sets the real key "section.key" to `value` (config units), with the registry's range check.
void set_key_value(Parameters& p, const std::string& key, double value);

}  // namespace vasotone::offline
