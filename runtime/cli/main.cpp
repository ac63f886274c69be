// vasotone: one executable, CLI11 subcommands. Parse, build, run, report; every failure is one line.
#include <cstdio>
#include <iostream>
#include <new>

#include <CLI/CLI.hpp>

#include "common/errors.h"
#include "runtime/cli/commands.h"

#ifdef VASOTONE_WITH_FE
namespace vasotone::cli {
void register_check(CLI::App& app);  // runtime/cli/check_command.cpp (needs the FE model)
}
#endif

int main(int argc, char** argv) {
  CLI::App app{"vasotone: multiscale simulator of vascular tone regulation"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("vasotone ") + VASOTONE_VERSION);
  vasotone::cli::register_all(app);
#ifdef VASOTONE_WITH_FE
  vasotone::cli::register_check(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "vasotone: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const vasotone::InputError& e) {
    std::cerr << "vasotone: error: " << e.what() << "\n";
    return 2;
  } catch (const vasotone::SolverError& e) {
    std::cerr << "vasotone: solver failed: " << e.what() << "\n";
    return 1;
  } catch (const vasotone::IoError& e) {
    std::cerr << "vasotone: I/O error: " << e.what() << "\n";
    return 1;
  } catch (const vasotone::InternalError& e) {
    std::cerr << "vasotone: internal error: " << e.what() << " (a bug: please report it)\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "vasotone: out of memory (std::bad_alloc): the problem is too large for this machine\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "vasotone: error: " << e.what() << "\n";
    return 1;
  }
  return vasotone::cli::exit_code();
}
