// `vasotone calibrate SPEC.toml [--json] [--out DIR]` — fit wall parameters to pressure-area or
// pressure-radius curves (issue 15; docs/calibration.md; offline/calibration/calibrate_command.h).
#include <iostream>

#include "app/commands.h"
#include "offline/calibration/calibrate_command.h"

namespace vasotone::cli {

void register_calibrate(CLI::App& app) {
  auto* sub = app.add_subcommand("calibrate", "fit wall parameters to pressure-area or pressure-radius data");
  static CommonOptions o;
  static offline::CalibrateOptions co;
  static bool quiet = false;
  sub->add_option("spec", co.spec, "calibration spec (TOML, docs/calibration.md)")->required();
  add_common_options(sub, o);
  sub->add_option("--out", co.out_dir, "write calibration.json, fit.toml, residuals.csv and the plot to DIR");
  sub->add_flag("--quiet", quiet, "no progress lines on stderr");
  sub->add_flag("--evaluate", co.evaluate, "only evaluate the model at the start values (no fit)");
  sub->add_option("--start", co.starts, "start value of a free parameter: NAME=VALUE (repeatable)")->take_all();
  sub->callback([] {
    co.config = o.config;
    co.sets = o.sets;
    if (!quiet) co.progress = [](const std::string& line) { std::cerr << line << "\n"; };
    const offline::CalibrateResult r = offline::run_calibrate(co);
    emit(o, offline::calibrate_json(r), offline::calibrate_text(r));
  });
}

}  // namespace vasotone::cli
