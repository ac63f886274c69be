#include "app/commands.h"

#include <cstdlib>
#include <iostream>

#include "common/schema.h"

namespace vasotone::cli {

namespace {
int g_exit_code = 0;
}
int exit_code() { return g_exit_code; }
void set_exit_code(int code) { g_exit_code = code; }

CLI::Validator in_range(double lo, double hi) {
  const std::string bounds = ">= " + key_number(lo) + " and <= " + key_number(hi);
  return CLI::Validator(
      [lo, hi, bounds](std::string& text) {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0') return std::string("must be a number ") + bounds + ", got '" + text + "'";
        if (!(v >= lo && v <= hi)) return "must be " + bounds + ", got " + text;
        return std::string();
      },
      "in [" + key_number(lo) + ", " + key_number(hi) + "]", "in_range");
}

void add_common_options(CLI::App* sub, CommonOptions& o) {
  sub->add_option("--config", o.input.config, "TOML config file (defaults built in)");
  sub->add_option("--set", o.input.sets, "override one key: section.key=value (repeatable)")->take_all();
  sub->add_flag("--json", o.json, "print one JSON object with the results on stdout");
}

void emit(const CommonOptions& o, const Json& result, const std::string& human) {
  if (o.json)
    std::cout << result.dump(2) << "\n";
  else
    std::cout << human;
  std::cout.flush();
}

void note(const CommonOptions& o, const std::string& line) {
  if (!o.json || std::getenv("VASOTONE_VERBOSE")) std::cerr << line << "\n";
}

commands::LineSink note_sink(const CommonOptions& o, const std::string& prefix) {
  return [&o, prefix](const std::string& line) { note(o, prefix + line); };
}

void stderr_line(const std::string& line) { std::cerr << line << std::endl; }

const FeExtensions& fe_extensions() {
  static const FeExtensions x = [] {
    FeExtensions e;
    add_fe_extensions(e);
    return e;
  }();
  return x;
}

LocalModelFactory full_model_factory() { return fe_extensions().full_factory; }

// The subcommands, in --help's order. A new one: its register_X here (declaration and call), the binding in its
// own file of app/ (e.g. app/network_command.cpp), the computation in runtime/commands/ (e.g.
// runtime/commands/network_command.h); docs/development.md, "a new subcommand".
void register_params(CLI::App& app);
void register_global(CLI::App& app);
void register_run(CLI::App& app);
void register_tables(CLI::App& app);
void register_sensitivity(CLI::App& app);
void register_network(CLI::App& app);

void register_all(CLI::App& app) {
  register_params(app);
  register_global(app);
  register_run(app);
  register_tables(app);
  register_sensitivity(app);
  register_network(app);
  for (const auto& add : fe_extensions().commands) add(app);  // local, calibrate, check (FE builds)
}

}  // namespace vasotone::cli
