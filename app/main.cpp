// vasotone: one executable, CLI11 subcommands. Parse, build, run, report; every failure is one line.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <iostream>
#include <new>

#include <CLI/CLI.hpp>

#include "app/commands.h"
#include "common/errors.h"
#include "common/input_file.h"

using vasotone::printable_message;

namespace {
// A command-line number that is not finite ("nan", "inf", "1e999", also as --opt=nan): several options use NaN
// internally for "not given", so such a value would silently mean the default. Refused up front, for every
// option (a file literally named "nan" must be given as ./nan).
std::string non_finite_argument(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    const auto eq = a.find('=');
    if (a.rfind("--", 0) == 0 && eq != std::string::npos) a = a.substr(eq + 1);
    if (a.rfind("--set", 0) == 0 || a.empty()) continue;
    char* end = nullptr;
    const double v = std::strtod(a.c_str(), &end);
    if (end && *end == '\0' && end != a.c_str() && !std::isfinite(v)) return argv[i];
  }
  return "";
}

int run_cli(int argc, char** argv) {
  if (const std::string bad = non_finite_argument(argc, argv); !bad.empty()) {
    std::cerr << "vasotone: error: '" << bad << "' is not a finite number (every numeric option needs one)\n";
    return 2;
  }
  CLI::App app{"vasotone: multiscale simulator of vascular tone regulation"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("vasotone ") + VASOTONE_VERSION);
  vasotone::cli::register_all(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "vasotone: error: " << printable_message(e.what()) << " (see --help)\n";
    return 2;
  } catch (const vasotone::InputError& e) {
    std::cerr << "vasotone: error: " << printable_message(e.what()) << "\n";
    return 2;
  } catch (const vasotone::SolverError& e) {
    std::cerr << "vasotone: solver failed: " << printable_message(e.what()) << "\n";
    return 1;
  } catch (const vasotone::IoError& e) {
    std::cerr << "vasotone: I/O error: " << printable_message(e.what()) << "\n";
    return 1;
  } catch (const vasotone::InternalError& e) {
    std::cerr << "vasotone: internal error: " << printable_message(e.what()) << " (a bug: please report it)\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "vasotone: out of memory (std::bad_alloc): the problem is too large for this machine\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "vasotone: error: " << printable_message(e.what()) << "\n";
    return 1;
  }
  return vasotone::cli::exit_code();
}

// An exception that escaped run_cli, as main's last word: printable_message allocates, so the fixed words alone if
// that fails.
void report_escaped(const char* what) noexcept {
  try {
    std::cerr << "vasotone: internal error: " << printable_message(what) << " (a bug: please report it)\n";
  } catch (...) {
    std::fputs("vasotone: internal error (a bug: please report it)\n", stderr);
  }
}
}  // namespace

// What escapes run_cli (CLI11's setup before the parse, an allocation in one of its handlers, a thrown value that is
// not a std::exception) is still one line and exit 1, never std::terminate (docs/robustness.md, "Exit codes").
int main(int argc, char** argv) {
  try {
    return run_cli(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fputs("vasotone: out of memory (std::bad_alloc): the problem is too large for this machine\n", stderr);
  } catch (const std::exception& e) {
    report_escaped(e.what());
  } catch (...) {
    std::fputs("vasotone: internal error: an exception of unknown type (a bug: please report it)\n", stderr);
  }
  return 1;
}
