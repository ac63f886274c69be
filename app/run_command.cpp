// `vasotone run SCENARIO.toml [--full] [--table FILE] [--fallback full|error] [--out DIR] [--json]`:
// a paper study on the slow time scale (issue 6), on the tables (fast) or the full FE model.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>

#include "common/config.h"
#include "common/errors.h"
#include "common/units.h"
#include "app/commands.h"
#include "runtime/local_model.h"
#include "runtime/network.h"
#include "runtime/run_output.h"
#include "runtime/scenario_runner.h"

namespace vasotone::cli {

namespace {

constexpr int kCheckpointSeconds = 5;

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_interrupt(int sig) {
  g_signal = sig;
  std::signal(sig, SIG_DFL);  // a second one ends the process at once
}

// SIGINT and SIGTERM set a flag that the slow-step loop reads (restored on scope exit).
class InterruptGuard {
 public:
  InterruptGuard() {
    g_signal = 0;
    old_int_ = std::signal(SIGINT, on_interrupt);
    old_term_ = std::signal(SIGTERM, on_interrupt);
  }
  ~InterruptGuard() {
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
  }
  static int signal() { return g_signal; }

 private:
  void (*old_int_)(int) = SIG_DFL;
  void (*old_term_)(int) = SIG_DFL;
};

}  // namespace

void register_run(CLI::App& app) {
  auto* sub = app.add_subcommand("run", "run a study (scenario TOML) on the slow time scale, tables or full FE");
  static CommonOptions o;
  static std::string scenario, table, out_dir, fallback = "full";
  static bool full = false;
  add_common_options(sub, o);
  sub->add_option("scenario", scenario, "scenario file (a config file with a [scenario] section)")->required();
  sub->add_flag("--full", full, "use the full FE local model at every evaluation (no tables)");
  sub->add_option("--table", table, "local-model table (default: the shipped tables/default.h5)");
  sub->add_option("--fallback", fallback, "when the table does not cover a query: full (solve it) or error")
      ->check(CLI::IsMember({"full", "error"}));
  sub->add_option("--out", out_dir, "output directory (default: out/<scenario name>)");
  sub->callback([] {
    // --config is a preset applied before the scenario file (e.g. pipelines/presets/literal.toml).
    std::vector<std::string> configs;
    if (!o.config.empty()) configs.push_back(o.config);
    configs.push_back(scenario);
    const Parameters p = load_parameters(configs, o.sets);
    Network net(p);  // topology errors before anything runs

    LocalModelOptions lo;
    lo.table_path = table;
    lo.fallback = fallback == "error" ? Fallback::Error : Fallback::Full;
    lo.full_factory = full_model_factory();
    lo.notify = [](const std::string& line) { std::cerr << "vasotone: " << line << "\n"; };
    std::function<std::unique_ptr<LocalModel>()> make_local;
    if (full) {
      if (!lo.full_factory) throw InputError("--full: this vasotone was built without the FE model (VASOTONE_WITH_FE=OFF)");
      make_local = [&p, &lo] { return lo.full_factory(p); };
    } else {
      make_local = [&p, &lo] { return make_table_local_model(p, lo); };
    }
    const std::string dir = out_dir.empty() ? "out/" + p.scenario.name : out_dir;
    const RunDirectory out(dir);  // writable, locked, earlier outputs removed: before anything is computed
    // The first local model is made before anything is printed, so an unusable table (--fallback error)
    // is a one-line input error; run_scenario gets it back on its first call.
    std::unique_ptr<LocalModel> first = make_local();
    auto models = [&]() -> std::unique_ptr<LocalModel> { return first ? std::move(first) : make_local(); };
    char what[160];
    std::snprintf(what, sizeof what, " (%s, %g min), %s", p.scenario.mode.c_str(), p.scenario.duration / units::minute,
                  full ? "full FE" : "table");
    note(o, "run: scenario '" + p.scenario.name + "'" + what);
    const InterruptGuard interrupt;
    auto last_checkpoint = std::chrono::steady_clock::now();
    // A killed run (SIGKILL, power loss) leaves results-incomplete.h5 as of its last checkpoint (one every
    // kCheckpointSeconds of computing); SIGINT / SIGTERM stop the run after the current slow step.
    auto after_step = [&](const ScenarioResult& so_far) {
      if (InterruptGuard::signal() != 0) return false;
      const auto now = std::chrono::steady_clock::now();
      if (now - last_checkpoint > std::chrono::seconds(kCheckpointSeconds)) {
        ScenarioResult partial = so_far;
        partial.failure = "run still going or killed after slow step " + std::to_string(so_far.steps.size() - 1) +
                          " (a checkpoint of a running vasotone)";
        write_run_outputs(dir, partial, p, net);
        last_checkpoint = now;
      }
      return true;
    };
    ScenarioResult r = run_scenario(p, models, [](const std::string& line) { std::cerr << line << "\n"; }, after_step,
                                    lo.fallback == Fallback::Error);
    if (r.interrupted) r.failure += " (" + std::string(strsignal(InterruptGuard::signal())) + ")";
    const RunOutputPaths paths = write_run_outputs(dir, r, p, net);
    const Json j = scenario_json(r, p);
    std::string human = "scenario '" + r.name + "': tau_b " + std::to_string(r.tau_b) + " Pa, " +
                        std::to_string(r.steps.size()) + " slow steps\nresults: " + paths.h5 + ", " + paths.csv + "\n";
    if (!r.complete) human += "INCOMPLETE: " + r.failure + "\n";
    emit(o, j, human);
    if (!r.complete) {
      std::cerr << "vasotone: run incomplete: " << r.failure << "\n";
      set_exit_code(r.interrupted ? 128 + InterruptGuard::signal() : r.failure_is_input ? 2 : 1);
    }
  });
}

}  // namespace vasotone::cli
