#include "runtime/commands/sensitivity_command.h"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "common/atomic_file.h"
#include "common/config.h"
#include "common/errors.h"
#include "common/process.h"
#include "common/h5.h"
#include "common/hash.h"
#include "common/input_file.h"
#include "common/table/table_checksum.h"
#include "common/table/table_io.h"
#include "common/worker_threads.h"
#include "runtime/global/network.h"

namespace vasotone::commands {

namespace {

std::string table_context(const SensitivityOptions& so, const Parameters& base) {
  if (so.full) return "full";
  const std::string path = so.table.empty() ? default_table_path() : so.table;
  std::string h = "?";
  try {
    h = table::read_table(path, false).parameter_hash;
  } catch (const InputError&) {
  }
  return "table " + h + " fallback " + to_string(so.fallback) + " hash " + table::parameter_hash(base);
}

// The content of every other input the runs read, for the checkpoint key (AnalysisOptions::inputs): the table's data
// checksum (verified by the read: it is the XXH64 of every dataset) and the bytes of every file a text parameter
// names (heart.waveform_csv, ...).
std::vector<std::pair<std::string, std::string>> content_inputs(const SensitivityOptions& so, const Parameters& base) {
  std::vector<std::pair<std::string, std::string>> in;
  if (!so.full) {
    const std::string path = so.table.empty() ? default_table_path() : so.table;
    std::string sum = "none";
    try {
      h5::QuietErrors quiet;
      sum = h5::File::open(path, h5::File::Mode::read, {}).attribute_string(table::kChecksumAttribute);
    } catch (const std::exception&) {
    }
    in.push_back({"the table " + path, sum});
  }
  Parameters p = base;
  for (const auto& [section, keys] : describe_sections(p))
    for (const KeySpec& k : keys) {
      const std::string* file = k.text();
      if (!file || file->empty()) continue;
      std::error_code ec;
      if (!std::filesystem::is_regular_file(*file, ec)) continue;
      // through the bounded reader (regular files only, a size cap): the files a spec names are inputs too
      const std::string bytes = read_bounded_file(*file, section + "." + k.name, std::size_t{256} << 20);
      in.push_back({"the file " + section + "." + k.name + " = " + *file, hash::fnv1a_hex(bytes)});
    }
  return in;
}

// The model of a `scenario` spec (tables or full FE); sets the context and path of the analysis.
sensitivity::SampleModel scenario_sample_model(const SensitivityOptions& so, sensitivity::Spec& spec,
                                               sensitivity::AnalysisOptions& ao, std::string& parameters_text) {
  const Parameters base = sensitivity::base_parameters(spec);
  Network net(base);  // topology errors before anything runs
  sensitivity::resolve_outputs(spec, base);
  if (!so.full) sensitivity::check_table_keys(spec, base);
  sensitivity::ScenarioModelOptions mo;
  mo.full = so.full;
  mo.local.table_path = so.table;
  mo.local.fallback = so.fallback;
  mo.local.full_factory = so.full_factory;
  static std::mutex notify_mutex;
  mo.local.notify = [notify = so.notify](const std::string& line) {
    std::lock_guard<std::mutex> lock(notify_mutex);
    if (notify) notify(line);
  };
  if (!so.full) make_table_local_model(base, mo.local);  // an unusable table is an input error now
  sensitivity::SampleModel model = sensitivity::scenario_model(spec, base, mo);
  parameters_text = parameters_canonical(base, {});
  ao.context = table_context(so, base);
  ao.inputs = content_inputs(so, base);
  return model;
}

// DIR/results.json, whole under a temporary name first (common/atomic_file.h).
void write_results_json(const std::string& dir, const Json& j) {
  write_file_atomically(dir + "/results.json", "--out", j.dump(2) + "\n");
}

// The bar chart (pipelines/sensitivity/plot_sensitivity.py), started with an argument vector (no shell: any
// character of --out or of the spec's name is only a character): true if drawn.
bool draw_figure(const SensitivityOptions& so, const std::string& dir) {
  if (so.plot_script.empty() || !std::filesystem::exists("/usr/bin/python3")) return false;
  const ProgramResult p = run_program({"/usr/bin/python3", absolute_path(so.plot_script), absolute_path(dir)});
  if (p.ok) return true;
  if (so.progress) so.progress("vasotone: the bar chart failed (" + so.plot_script + ": " + p.failure + ")");
  return false;
}

// Refused up front without --allow-long (the `local chem` / `check consistency` pattern): an analysis estimated at
// over an hour or 4 GiB. Memory: the samples, values, status and failure text per run (8 (d + K) + 41 bytes);
// time per run: the Ishigami / linear models ~1 us, the table path ~2 ms per slow step and active segment
// (measured: the heart-rate spec, 61 steps, 0.14 s per run), the full path ~0.5 s per step and segment.
void check_analysis_size(const SensitivityOptions& so, const sensitivity::Spec& spec, const Parameters* base,
                         int threads, int ranks) {
  const double d = static_cast<double>(spec.parameters.size()), K = static_cast<double>(spec.outputs.size());
  const double runs = static_cast<double>(spec.base_samples) * (d + 2);
  const double bytes = runs * (8 * (d + K) + 41);
  double per_run = 1e-6;
  if (base) {
    const double steps = std::max(1.0, base->scenario.duration / base->coupling.slow_time_step);
    const double segments = std::max<double>(1, Network(*base).active_segments().size());
    per_run = steps * segments * (so.full ? 0.5 : 0.002);
  }
  const double seconds = runs * per_run / std::max(1, threads * ranks);
  if ((seconds > 3600 || bytes > 4.0 * (1 << 30)) && !so.allow_long)
    throw InputError(
        fmt::format("sensitivity: N = {} base samples, {:.4g} runs: estimated {:.3g} h on {} thread(s) "
                    "and {:.3g} GiB of run values; give --allow-long to run it anyway",
                    spec.base_samples, runs, seconds / 3600, threads * ranks, bytes / (1 << 30)));
}

}  // namespace

SensitivityResult run_sensitivity(const SensitivityOptions& so) {
  if (!so.input.config.empty()) throw InputError("sensitivity: give the spec file as the argument, not --config");
  sensitivity::Spec spec = sensitivity::read_spec(so.spec, so.input.sets);
  const std::string stem = std::filesystem::path(so.spec).stem().string();
  SensitivityResult r;
  r.dir = so.out_dir.empty() ? "out/sensitivity/" + stem : so.out_dir;
  sensitivity::SampleModel model;
  sensitivity::AnalysisOptions ao;
  std::string parameters_text, path = "analytic";
  if (spec.model == SensitivityModel::Scenario) {
    model = scenario_sample_model(so, spec, ao, parameters_text);
    path = so.full ? "full FE" : "table";
  } else {
    model = sensitivity::analytic_model(spec);
  }
  check_thread_count(so.threads, "--threads");
  if (so.distribute) so.distribute(ao);  // MPI ranks (the same launcher detection as `tables build`)
  // The folder, before any run: created, writable, and (rank 0, the writer of results.h5) locked against
  // any other vasotone into it (common/atomic_file.h).
  // The other ranks join rank 0's folder (their checkpoint.K.txt go in; everyone else stays out).
  std::unique_ptr<OutputDirectory> lock;
  std::unique_ptr<JoinedOutputDirectory> joined;
  if (ao.rank == 0) {
    lock = std::make_unique<OutputDirectory>(r.dir, "sensitivity");
  } else {
    joined = std::make_unique<JoinedOutputDirectory>(r.dir);
    require_writable_directory(r.dir, "--out");  // created if rank 0 has not yet
  }
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  ao.threads = so.threads > 0 ? so.threads : std::max(1, cores / ao.ranks);
  {
    const Parameters base =
        spec.model == SensitivityModel::Scenario ? sensitivity::base_parameters(spec) : Parameters{};
    check_analysis_size(so, spec, spec.model == SensitivityModel::Scenario ? &base : nullptr, ao.threads, ao.ranks);
  }
  ao.checkpoint = r.dir + "/checkpoint.txt";
  ao.progress = so.progress;
  if (so.note)
    so.note(fmt::format("sensitivity: {} ({}), {} parameters, N = {}, {} runs on {} thread(s){}; checkpoint {}",
                        to_string(spec.model), path, spec.parameters.size(), spec.base_samples,
                        spec.base_samples * (spec.parameters.size() + 2), ao.threads,
                        ao.ranks > 1 ? fmt::format(" x {} MPI ranks", ao.ranks) : std::string(), ao.checkpoint));
  r.analysis = sensitivity::run_analysis(spec, model, ao);
  r.rank = ao.rank;
  if (ao.rank != 0) return r;  // rank 0 reports
  r.json = sensitivity::analysis_json(r.analysis);
  r.json["path"] = path;
  r.json["threads"] = ao.threads;
  r.json["ranks"] = ao.ranks;
  r.h5 = sensitivity::write_analysis_h5(r.dir, r.analysis, parameters_text);
  r.json["results"] = r.h5;
  write_results_json(r.dir, r.json);
  r.figure = draw_figure(so, r.dir);
  return r;
}

Json sensitivity_json(const SensitivityResult& r) { return r.json; }

std::string sensitivity_text(const SensitivityResult& r) {
  std::string h = sensitivity::analysis_text(r.analysis) + "results: " + r.h5 + ", " + r.dir + "/results.json\n";
  if (r.figure) h += "figure: " + r.dir + "/indices.png\n";
  return h;
}

}  // namespace vasotone::commands
