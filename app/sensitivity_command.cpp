// `vasotone sensitivity SPEC.toml [--json] [--out DIR] [--threads N] [--full] [--table FILE] [--fallback ...]`:
// variance-based global sensitivity analysis (issue 17; runtime/commands/sensitivity_command.h,
// docs/sensitivity.md).
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "runtime/commands/sensitivity_command.h"

namespace vasotone::cli {

namespace {

// pipelines/sensitivity/plot_sensitivity.py of this source tree, found from the executable as the shipped
// table is (build/vasotone -> ../pipelines); "" if absent.
std::string plot_script() {
  std::error_code ec;
  auto dir = std::filesystem::read_symlink("/proc/self/exe", ec).parent_path();
  for (int up = 0; up < 4 && !ec; ++up, dir = dir.parent_path()) {
    const auto s = dir / "pipelines/sensitivity/plot_sensitivity.py";
    if (std::filesystem::exists(s)) return s.string();
  }
  return "";
}

}  // namespace

void register_sensitivity(CLI::App& app) {
  auto* sub = app.add_subcommand("sensitivity", "global sensitivity analysis (Sobol' indices, Saltelli sampling)");
  auto c = add_command<commands::SensitivityOptions>(sub);
  auto no_plot = std::make_shared<bool>(false);
  commands::SensitivityOptions& so = c->options;
  sub->add_option("spec", so.spec, "sensitivity spec (TOML: [sensitivity], [[parameters]], [[outputs]])")->required();
  sub->add_option("--out", so.out_dir, "output directory: checkpoint, results.h5, results.json, indices.png "
                                       "(default out/sensitivity/<spec name>)");
  sub->add_option("--threads", so.threads, "threads running the model (default: all cores)")->check(CLI::NonNegativeNumber);
  sub->add_flag("--full", so.full, "the full FE local model in every run (any key may vary)");
  sub->add_flag("--allow-long", so.allow_long, "run an analysis estimated at over an hour or 4 GiB anyway");
  sub->add_option("--table", so.table, "local-model table (default: the shipped tables/default.h5)");
  add_choice_option<Fallback>(sub, "--fallback", so.fallback,
                              "when the table does not cover a query: full (solve it) or error");
  sub->add_flag("--no-plot", *no_plot, "do not draw indices.png");
  sub->callback([c, no_plot] {
    commands::SensitivityOptions& o = c->options;
    o.input = c->common.input;
    o.full_factory = full_model_factory();
    o.distribute = fe_extensions().distribute;
    o.plot_script = *no_plot ? "" : plot_script();
    o.note = note_sink(c->common);
    o.notify = [](const std::string& line) { std::cerr << "vasotone: " << line << "\n"; };
    o.progress = stderr_line;
    const commands::SensitivityResult r = commands::run_sensitivity(o);
    if (r.rank == 0) emit(c->common, commands::sensitivity_json(r), commands::sensitivity_text(r));
    set_exit_code(0);
  });
}

}  // namespace vasotone::cli
