#pragma once
// Subcommand registration. Each subcommand lives in its own file and adds itself in register_all.
// Common options of every subcommand: --config FILE, repeated --set section.key=value, --json.
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/json.h"
#include "common/parameters.h"
#include "runtime/local_model.h"

namespace vasotone::table {
struct TableData;
}
namespace vasotone::sensitivity {
struct AnalysisOptions;
}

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

// What only an executable with the FE model (offline/) has. app/fe/fe_extensions.cpp fills it when the FE target
// is built (VASOTONE_WITH_FE, app/CMakeLists.txt), app/no_fe/fe_extensions.cpp leaves it empty otherwise; the
// commands ask for a slot and say "needs the FE model" (or have no such subcommand) when it is empty.
struct FeExtensions {
  std::vector<std::function<void(CLI::App&)>> commands;         // top-level subcommands, after the others
  std::vector<std::function<void(CLI::App*)>> tables_commands;  // `tables build`, `tables train`: before `info`
  LocalModelFactory full_factory;                               // `run --full`, a table's fallback
  std::function<void(table::TableData&)> finish_merged_table;   // `tables merge`: the surrogate lines
  std::function<void(sensitivity::AnalysisOptions&)> distribute;  // `sensitivity`: MPI ranks and barrier
};
void add_fe_extensions(FeExtensions& x);  // app/fe/ or app/no_fe/, whichever CMake compiles
const FeExtensions& fe_extensions();

// Exit code set by a command that ran (0 unless a check failed).
int exit_code();
void set_exit_code(int code);

}  // namespace vasotone::cli
