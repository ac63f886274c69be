#pragma once
// `vasotone sensitivity SPEC.toml [--out DIR] [--threads N] [--full] [--table FILE] [--fallback ...] [--no-plot]`:
// variance-based global sensitivity analysis (issue 17; runtime/analysis/sensitivity_analysis.h, docs/sensitivity.md);
// app/sensitivity_command.cpp binds the options and prints.
#include <functional>
#include <string>

#include "common/json.h"
#include "runtime/commands/command_input.h"
#include "runtime/local/local_model.h"
#include "runtime/analysis/sensitivity_analysis.h"

namespace vasotone::commands {

struct SensitivityOptions {
  ConfigInput input;  // only --set (applied to the spec); a --config is refused: the spec is the argument
  std::string spec, out_dir, table;    // out_dir empty: out/sensitivity/<spec name>
  Fallback fallback = Fallback::Full;  // "full" | "error"
  bool full = false;  // the full FE local model in every run (needs full_factory)
  int threads = 0;    // 0: all cores (divided by the MPI ranks)
  bool allow_long = false;  // run an analysis estimated at over an hour or 4 GiB anyway
  std::string plot_script;  // draws DIR/indices.png with /usr/bin/python3; empty: no figure
  LocalModelFactory full_factory;  // empty without the FE model
  std::function<void(sensitivity::AnalysisOptions&)> distribute;  // MPI rank, ranks, barrier; empty: serial
  LineSink note;      // the one-line summary before the runs
  LineSink notify;    // the local model's notes (called under a lock: runs are threaded)
  LineSink progress;  // progress lines and a failed figure
};

struct SensitivityResult {
  int rank = 0;                 // MPI rank: only rank 0 has the rest
  sensitivity::Analysis analysis;
  Json json;                    // analysis_json + path, threads, ranks, results (also DIR/results.json)
  std::string dir, h5;          // the output directory and DIR/results.h5
  bool figure = false;          // DIR/indices.png drawn
};

SensitivityResult run_sensitivity(const SensitivityOptions& o);
Json sensitivity_json(const SensitivityResult& r);
std::string sensitivity_text(const SensitivityResult& r);

}  // namespace vasotone::commands
