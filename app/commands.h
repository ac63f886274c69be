#pragma once
// Subcommand registration. Each subcommand lives in its own file and adds itself in register_all.
// Common options of every subcommand: --config FILE, repeated --set section.key=value, --json.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/json.h"
#include "common/parameters.h"
#include "runtime/local_model.h"

namespace vasotone::cli {

struct CommonOptions {
  std::string config;
  std::vector<std::string> sets;
  bool json = false;
  Parameters load() const;  // defaults + config + --set, validated
};

void add_common_options(CLI::App* sub, CommonOptions& o);
// Print the result: JSON on stdout with --json, else the human summary on stdout.
void emit(const CommonOptions& o, const Json& result, const std::string& human);
// Progress and notes for humans: stderr, silent with --json unless VASOTONE_VERBOSE is set.
void note(const CommonOptions& o, const std::string& line);

void register_all(CLI::App& app);
void register_params(CLI::App& app);
void register_global(CLI::App& app);
void register_run(CLI::App& app);
void register_tables(CLI::App& app);
void register_sensitivity(CLI::App& app);
// The full FE local model, or an empty factory when this executable has no FE code.
LocalModelFactory full_model_factory();
#ifdef VASOTONE_WITH_FE
void register_local(CLI::App& app);
void register_calibrate(CLI::App& app);
#endif

// Exit code set by a command that ran (0 unless a check failed).
int exit_code();
void set_exit_code(int code);

}  // namespace vasotone::cli
