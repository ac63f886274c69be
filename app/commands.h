#pragma once
// Subcommand registration. Each subcommand lives in its own file and adds itself in register_all.
// Common options of every subcommand: --config FILE, repeated --set section.key=value, --json.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/choices.h"
#include "common/json.h"
#include "common/parameters.h"
#include "runtime/commands/command_input.h"
#include "runtime/commands/run_command.h"
#include "runtime/local/local_model.h"
#include "runtime/local/table_store.h"

namespace vasotone::table {
struct TableData;
}
namespace vasotone::sensitivity {
struct AnalysisOptions;
}

namespace vasotone::cli {

struct CommonOptions {
  commands::ConfigInput input;  // --config, --set
  bool json = false;
};

void add_common_options(CLI::App* sub, CommonOptions& o);
// A numeric option within [lo, hi], refused as "--OPTION: must be >= LO and <= HI, got V" (probe 2026-12-25, D12:
// CLI::Range printed its bounds with %f, "Value 1e-300 not in range 0.000000 to 1.000000" for a bound of 1e-15).
CLI::Validator in_range(double lo, double hi);
// Print the result: JSON on stdout with --json, else the human summary on stdout.
void emit(const CommonOptions& o, const Json& result, const std::string& human);
// Progress and notes for humans: stderr, silent with --json unless VASOTONE_VERBOSE is set.
void note(const CommonOptions& o, const std::string& line);
// note() as a sink for a command's options (o must outlive it: it lives in the command's Command struct).
commands::LineSink note_sink(const CommonOptions& o, const std::string& prefix = "");
// A line on stderr, flushed (progress lines that are not silenced by --json).
void stderr_line(const std::string& line);

// The options of one subcommand, owned by its callback (no static option variables): the common ones and the
// command's own (commands::XOptions, bound to the subcommand's options by the register_* function).
template <class Options>
struct Command {
  CommonOptions common;
  Options options;
};

// A Command for subcommand sub, with the common options added.
template <class Options>
std::shared_ptr<Command<Options>> add_command(CLI::App* sub) {
  auto c = std::make_shared<Command<Options>>();
  add_common_options(sub, c->common);
  return c;
}

// The callback of a command that binds, runs and prints: options.input from --config / --set, then
// prepare(options, common) (the hooks and sinks of the executable), run, print JSON (--json) or text.
template <class Options, class Result, class Prepare>
void set_callback(CLI::App* sub, std::shared_ptr<Command<Options>> c, Result (*run)(const Options&),
                  Json (*to_json)(const Result&), std::string (*to_text)(const Result&), Prepare prepare) {
  sub->callback([c, run, to_json, to_text, prepare] {
    c->options.input = c->common.input;
    prepare(c->options, c->common);
    const Result r = run(c->options);
    emit(c->common, to_json(r), to_text(r));
  });
}
template <class Options, class Result>
void set_callback(CLI::App* sub, std::shared_ptr<Command<Options>> c, Result (*run)(const Options&),
                  Json (*to_json)(const Result&), std::string (*to_text)(const Result&)) {
  set_callback(sub, c, run, to_json, to_text, [](Options&, const CommonOptions&) {});
}

// A choice option (common/choices.h): its names checked by CLI11 (IsMember, CLI11's message, exit 2), then the
// field (E, or std::optional<E>) set to the enum: the options structs hold enums, not names.
template <class E, class Field>
CLI::Option* add_choice_option(CLI::App* sub, const std::string& name, Field& field, const std::string& doc) {
  return sub
      ->add_option_function<std::string>(
          name, [&field](const std::string& v) { field = *parse_choice<E>(v); }, doc)
      ->check(CLI::IsMember(choice_names<E>()));
}

// Every subcommand on `app`. The list is in app/commands.cpp: each register_X is defined in its own file of app/
// (e.g. app/network_command.cpp) and declared beside the list, so a new subcommand touches the list and its own files.
void register_all(CLI::App& app);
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
  TableBuilder build_table;  // `run --build-tables`: tables build + tables train into the store
  std::function<void(commands::RunOptions&)> distribute_run;  // `run` under mpirun: ranks, collective builds
};
void add_fe_extensions(FeExtensions& x);  // app/fe/ or app/no_fe/, whichever CMake compiles
const FeExtensions& fe_extensions();

// Exit code set by a command that ran (0 unless a check failed).
int exit_code();
void set_exit_code(int code);

}  // namespace vasotone::cli
