// `vasotone sensitivity SPEC.toml [--json] [--out DIR] [--threads N] [--full] [--table FILE] [--fallback ...]`:
// variance-based global sensitivity analysis (issue 17; runtime/sensitivity_analysis.h, docs/sensitivity.md).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

#include "common/config.h"
#include "common/errors.h"
#include "common/table_io.h"
#include "app/commands.h"
#include "runtime/network.h"
#include "runtime/sensitivity_analysis.h"

namespace vasotone::cli {

namespace {

struct SensitivityOptions {
  CommonOptions common;
  std::string spec, out_dir, table, fallback = "full";
  bool full = false, no_plot = false;
  int threads = 0;
};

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

std::string table_context(const SensitivityOptions& so, const Parameters& base) {
  if (so.full) return "full";
  const std::string path = so.table.empty() ? default_table_path() : so.table;
  std::string h = "?";
  try {
    h = table::read_table(path, false).parameter_hash;
  } catch (const InputError&) {
  }
  return "table " + h + " fallback " + so.fallback + " hash " + table::parameter_hash(base);
}

int run_sensitivity(const SensitivityOptions& so) {
  if (!so.common.config.empty()) throw InputError("sensitivity: give the spec file as the argument, not --config");
  sensitivity::Spec spec = sensitivity::read_spec(so.spec, so.common.sets);
  const std::string stem = std::filesystem::path(so.spec).stem().string();
  const std::string dir = so.out_dir.empty() ? "out/sensitivity/" + stem : so.out_dir;
  sensitivity::SampleModel model;
  sensitivity::AnalysisOptions ao;
  std::string parameters_text, path = "analytic";
  if (spec.model == "scenario") {
    const Parameters base = sensitivity::base_parameters(spec);
    Network net(base);  // topology errors before anything runs
    sensitivity::resolve_outputs(spec, base);
    if (!so.full) sensitivity::check_table_keys(spec, base);
    sensitivity::ScenarioModelOptions mo;
    mo.full = so.full;
    mo.local.table_path = so.table;
    mo.local.fallback = so.fallback == "error" ? Fallback::Error : Fallback::Full;
    mo.local.full_factory = full_model_factory();
    static std::mutex notify_mutex;
    mo.local.notify = [](const std::string& line) {
      std::lock_guard<std::mutex> lock(notify_mutex);
      std::cerr << "vasotone: " << line << "\n";
    };
    if (!so.full) make_table_local_model(base, mo.local);  // an unusable table is an input error now
    model = sensitivity::scenario_model(spec, base, mo);
    parameters_text = parameters_canonical(base, {});
    ao.context = table_context(so, base);
    path = so.full ? "full FE" : "table";
  } else {
    model = sensitivity::analytic_model(spec);
  }
  std::filesystem::create_directories(dir);
  // MPI ranks (the same launcher detection as `tables build`): FE builds, serial unless started by mpirun
  if (fe_extensions().distribute) fe_extensions().distribute(ao);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  ao.threads = so.threads > 0 ? so.threads : std::max(1, cores / ao.ranks);
  ao.checkpoint = dir + "/checkpoint.txt";
  ao.progress = [](const std::string& line) { std::cerr << line << "\n"; };
  note(so.common, "sensitivity: " + spec.model + " (" + path + "), " + std::to_string(spec.parameters.size()) +
                      " parameters, N = " + std::to_string(spec.base_samples) + ", " +
                      std::to_string(spec.base_samples * (spec.parameters.size() + 2)) + " runs on " +
                      std::to_string(ao.threads) + " thread(s)" +
                      (ao.ranks > 1 ? " x " + std::to_string(ao.ranks) + " MPI ranks" : std::string()) +
                      "; checkpoint " + ao.checkpoint);
  const sensitivity::Analysis a = sensitivity::run_analysis(spec, model, ao);
  if (ao.rank != 0) return 0;  // rank 0 reports
  Json j = sensitivity::analysis_json(a);
  j["path"] = path;
  j["threads"] = ao.threads;
  j["ranks"] = ao.ranks;
  const std::string h5 = sensitivity::write_analysis_h5(dir, a, parameters_text);
  j["results"] = h5;
  {
    std::ofstream f(dir + "/results.json.partial");
    f << j.dump(2) << "\n";
  }
  std::filesystem::rename(dir + "/results.json.partial", dir + "/results.json");
  std::string human = sensitivity::analysis_text(a) + "results: " + h5 + ", " + dir + "/results.json\n";
  const std::string script = so.no_plot ? "" : plot_script();
  if (!script.empty() && std::filesystem::exists("/usr/bin/python3")) {
    const std::string cmd = "/usr/bin/python3 '" + script + "' '" + dir + "' >&2";
    if (std::system(cmd.c_str()) != 0) std::cerr << "vasotone: the bar chart failed (" << cmd << ")\n";
    else human += "figure: " + dir + "/indices.png\n";
  }
  emit(so.common, j, human);
  return 0;
}

}  // namespace

void register_sensitivity(CLI::App& app) {
  auto* sub = app.add_subcommand("sensitivity", "global sensitivity analysis (Sobol' indices, Saltelli sampling)");
  auto so = std::make_shared<SensitivityOptions>();
  add_common_options(sub, so->common);
  sub->add_option("spec", so->spec, "sensitivity spec (TOML: [sensitivity], [[parameters]], [[outputs]])")->required();
  sub->add_option("--out", so->out_dir, "output directory: checkpoint, results.h5, results.json, indices.png "
                                        "(default out/sensitivity/<spec name>)");
  sub->add_option("--threads", so->threads, "threads running the model (default: all cores)")->check(CLI::NonNegativeNumber);
  sub->add_flag("--full", so->full, "the full FE local model in every run (any key may vary)");
  sub->add_option("--table", so->table, "local-model table (default: the shipped tables/default.h5)");
  sub->add_option("--fallback", so->fallback, "when the table does not cover a query: full (solve it) or error")
      ->check(CLI::IsMember({"full", "error"}));
  sub->add_flag("--no-plot", so->no_plot, "do not draw indices.png");
  sub->callback([so] { set_exit_code(run_sensitivity(*so)); });
}

}  // namespace vasotone::cli
