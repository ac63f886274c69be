#include "runtime/commands/run_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <optional>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include <fmt/format.h>

#include "common/config.h"
#include "common/errors.h"
#include "common/interrupt.h"
#include "common/table/table_io.h"
#include "common/units.h"
#include "runtime/commands/beat_work.h"
#include "runtime/global/network.h"
#include "runtime/local/table_store.h"

namespace vasotone::commands {

namespace {

// A checkpoint appends the steps since the last one (RunCheckpoint), so its cost does not grow with the run; one
// every kCheckpointSeconds of computing bounds what a killed run loses.
constexpr double kCheckpointSeconds = 5;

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
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  static int signal() { return g_signal; }

 private:
  void (*old_int_)(int) = SIG_DFL;
  void (*old_term_)(int) = SIG_DFL;
};

void say(const LineSink& sink, const std::string& line) {
  if (sink) sink(line);
}

// The run's header names the path the queries take: a table path whose table is unusable runs on the full FE
// model (the reason was noted just before).
std::string path_label(bool full, const std::vector<std::unique_ptr<LocalModel>>& models) {
  if (full) return "full FE";
  std::size_t tables = 0;
  for (const auto& m : models) tables += m->uses_table() ? 1 : 0;
  if (tables == models.size()) return "table";
  if (tables == 0) return "full FE (the table is not used: see above)";
  return fmt::format("table for {} of {} active segments, full FE for the others (see above)", tables, models.size());
}

// The local model of one active segment on the table path: --table for every segment if given, else the table
// of the store built with the segment's parameter hash; without one, a note with the command that builds it and
// the full FE model (--fallback error: refused).
std::unique_ptr<LocalModel> segment_table_model(const std::string& segment, const Parameters& sp,
                                                const LocalModelOptions& lo, const TableStore& store,
                                                const RunOptions& o) {
  const LineSink& notify = o.notify;
  if (!lo.table_path.empty()) return make_table_local_model(sp, lo);
  const std::string hash = table::parameter_hash(sp);
  const auto table_model = [&](const std::string& path) {
    LocalModelOptions own = lo;
    own.table_path = path;
    return make_table_local_model(sp, own);
  };
  if (const std::string found = store.find(hash); !found.empty()) return table_model(found);
  const std::string grid = o.build_grid.empty() ? default_store_grid() : o.build_grid;
  const double serial = estimated_build_minutes(grid, 1), two = estimated_build_minutes(grid, 2);
  const std::string estimate =
      serial > 0 ? fmt::format("about {:.0f} min on an idle 2-core machine, {:.0f} min with `mpirun -np 2` for the "
                               "points",
                               std::ceil(serial), std::ceil(two))
                 : "";
  const std::string artery = segment_artery(sp.network.segments.at(segment));
  if (o.build_tables) {
    if (!o.build_table) throw InputError("--build-tables: this vasotone was built without the FE model");
    say(notify, fmt::format("segment '{}' (artery {}): building its table (hash {}) into {}{}", segment, artery, hash,
                            store.path_for(hash), estimate.empty() ? "" : " (" + estimate + ")"));
    o.build_table(table_build_sets(sp, grid), grid, store.path_for(hash));
    if (const std::string built = store.find(hash); !built.empty()) return table_model(built);
    throw InputError(fmt::format("segment '{}': the table built into {} does not have the segment's hash {}", segment,
                                 store.path_for(hash), hash));
  }
  const std::string what = fmt::format(
      "segment '{}' (artery {}): no table for its parameters (hash {}) in the table store {}; build it{} "
      "with: {} (or run with --build-tables)",
      segment, artery, hash, store.dir(), estimate.empty() ? "" : " (" + estimate + ")",
      table_build_command(sp, grid, store.path_for(hash)));
  if (lo.fallback == Fallback::Error) throw InputError(what + " (--fallback=error)");
  if (!lo.full_factory) throw InputError(what + " (and this vasotone has no FE fallback)");
  say(notify, what + "; the full FE model answers it meanwhile");
  return lo.full_factory(sp);
}

// One local model per active segment, in network order (segment_parameters of each).
std::vector<std::unique_ptr<LocalModel>> first_local_models(const Parameters& p, const Network& net,
                                                            const SegmentModelFactory& make_local) {
  std::vector<std::unique_ptr<LocalModel>> out;
  for (int s : net.active_segments()) {
    const std::string& name = net.segment_names()[s];
    out.push_back(make_local(name, segment_parameters(p, name)));
  }
  return out;
}

}  // namespace

int RunResult::exit_code() const {
  if (scenario.complete) return 0;
  return scenario.interrupted ? 128 + signal : scenario.failure_is_input ? 2 : 1;
}

namespace {
// Refused up front without --allow-long (the `local chem` pattern): a study estimated at over an hour or 4 GiB.
// Time: ~2 ms per slow step and active segment on the table path (the 60-min heart-rate studies, 61 steps, take
// 0.1-0.8 s), ~0.5 s on the full path; memory: ~0.2 MB per slow step (the converged beat waveforms each step keeps;
// measured: 1 GB after 5 507 steps of a 10^4-step run).
void check_study_size(const RunOptions& o, const Parameters& p, const Network& net) {
  const double steps = std::round(p.scenario.duration / p.coupling.slow_time_step);
  const double segments = std::max<double>(1, net.active_segments().size());
  const double seconds = steps * segments * (o.full ? 0.5 : 0.002), bytes = steps * 0.2e6;
  // The global model's own work per slow step (probe 2026-12-25, D2), as `global` guards it.
  check_beat_work(p.integration, net.from_file(), o.allow_long, "run");
  if ((seconds > 3600 || bytes > 4.0 * (1 << 30)) && !o.allow_long)
    throw InputError(
        fmt::format("run: {:.0f} slow steps ({} active segment(s)): estimated {:.3g} h and {:.3g} GiB "
                    "of results; give --allow-long to run it anyway",
                    steps, static_cast<int>(segments), seconds / 3600, bytes / (1 << 30)));
}

// The options as a rank > 0 of an MPI launch uses them: no lines, no outputs (it helps build the tables).
RunOptions helper_rank_options(RunOptions o) {
  o.note = o.notify = o.progress = nullptr;
  o.write_outputs = false;
  return o;
}

void check_build_options(const RunOptions& o) {
  if (!o.table.empty() && !o.tables.empty())  // probe 2026-12-25, D9: --tables was dropped silently
    throw InputError("--table FILE answers every segment: it has no effect with --tables (give one of them)");
  if (o.build_tables && (o.full || !o.table.empty()))
    throw InputError(std::string("--build-tables builds the table store's missing tables: it has no effect with ") +
                     (o.full ? "--full" : "--table"));
  if (!o.build_grid.empty() && !o.build_tables) throw InputError("--build-grid: it has no effect without --build-tables");
  if (!o.build_grid.empty()) table::read_grid_file(o.build_grid);  // a bad grid named before anything runs
  if (o.ranks > 1 && !o.build_tables)
    throw InputError(fmt::format("run: started by an MPI launcher ({} ranks), which only --build-tables uses (the "
                                 "ranks share the missing tables' points); give --build-tables or run it without mpirun",
                                 o.ranks));
}
}  // namespace

RunResult run_study(const RunOptions& given) {
  const RunOptions o = given.rank > 0 ? helper_rank_options(given) : given;
  std::vector<std::string> configs;
  if (!o.input.config.empty()) configs.push_back(o.input.config);
  configs.push_back(o.scenario);
  RunResult res;
  res.parameters = load_parameters(configs, o.input.sets);
  const Parameters& p = res.parameters;
  check_segment_pathologies(p);
  Network net(p);  // topology errors before anything runs
  check_study_size(o, p, net);

  LocalModelOptions lo;
  lo.table_path = o.table;
  lo.fallback = o.fallback;
  lo.full_factory = o.full_factory;
  lo.notify = [&o](const std::string& line) { say(o.notify, line); };
  check_build_options(o);
  if (o.full && !lo.full_factory)
    throw InputError("--full: this vasotone was built without the FE model (VASOTONE_WITH_FE=OFF)");
  const TableStore store(o.tables.empty() ? default_table_store() : o.tables);
  const char* env_store = std::getenv("VASOTONE_TABLES");
  const std::string store_from = !o.tables.empty() ? "--tables" : env_store && *env_store ? "$VASOTONE_TABLES" : "";
  if (!store_from.empty() && !o.full && o.table.empty() && !std::filesystem::is_directory(store.dir()))
    throw InputError(store_from + ": the table store '" + store.dir() + "' is not a folder");
  const SegmentModelFactory make_local = [&o, &lo, &store](const std::string& segment, const Parameters& sp) {
    return o.full ? lo.full_factory(sp) : segment_table_model(segment, sp, lo, store, o);
  };
  const std::string dir = o.out_dir.empty() ? "out/" + p.scenario.name : o.out_dir;
  std::optional<RunDirectory> out;  // writable, locked, earlier outputs removed: before anything is computed
  if (o.write_outputs) out.emplace(dir);
  // The local models are made before anything is printed, so an unusable table (--fallback error) is a
  // one-line input error; run_scenario gets them back, segment by segment.
  std::vector<std::unique_ptr<LocalModel>> made = first_local_models(p, net, make_local);
  if (o.rank > 0) {  // its part of the table builds is done
    res.helper_rank = true;
    return res;
  }
  std::size_t next = 0;
  const SegmentModelFactory models = [&](const std::string& segment, const Parameters& sp) {
    return next < made.size() && made[next] ? std::move(made[next++]) : make_local(segment, sp);
  };
  say(o.note, fmt::format("run: scenario '{}' ({}, {:g} min), {}", p.scenario.name, to_string(p.scenario.mode),
                          p.scenario.duration / units::minute, path_label(o.full, made)));
  std::optional<InterruptGuard> interrupt;
  if (o.own_signals) interrupt.emplace();
  auto last_checkpoint = std::chrono::steady_clock::now();
  // A killed run (SIGKILL, power loss) leaves results-incomplete.h5 as of its last checkpoint, one every
  // kCheckpointSeconds of computing; SIGINT / SIGTERM stop the run after the current slow step.
  std::optional<RunCheckpoint> checkpoint;
  if (o.write_outputs) checkpoint.emplace(dir, p, net);
  auto after_step = [&](const ScenarioResult& so_far) {
    if (InterruptGuard::signal() != 0 || interrupt_requested()) return false;
    const auto now = std::chrono::steady_clock::now();
    if (checkpoint && std::chrono::duration<double>(now - last_checkpoint).count() > kCheckpointSeconds) {
      checkpoint->append(so_far);
      last_checkpoint = std::chrono::steady_clock::now();
    }
    return true;
  };
  res.scenario = run_scenario(p, models, [&o](const std::string& line) { say(o.progress, line); }, after_step,
                              lo.fallback == Fallback::Error);
  res.signal = InterruptGuard::signal();
  ScenarioResult& r = res.scenario;
  if (r.interrupted && res.signal != 0) r.failure += " (" + std::string(strsignal(res.signal)) + ")";
  if (checkpoint) checkpoint->close();
  if (o.write_outputs) res.paths = write_run_outputs(dir, r, p, net);
  return res;
}

Json run_json(const RunResult& r) { return scenario_json(r.scenario, r.parameters); }

std::string run_text(const RunResult& r) {
  const ScenarioResult& s = r.scenario;
  std::string h = fmt::format("scenario '{}': tau_b {:f} Pa, {} slow steps\nresults: {}, {}\n", s.name, s.tau_b,
                              s.steps.size(), r.paths.h5, r.paths.csv);
  if (!s.complete) h += "INCOMPLETE: " + s.failure + "\n";
  return h;
}

}  // namespace vasotone::commands
