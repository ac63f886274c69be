#pragma once
// Runs this build's vasotone executable (VASOTONE_BINARY, defined for every test target by tests/CMakeLists.txt)
// with the given arguments, for the tests that check the command line end to end: exit status and output.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace vasotone_test {

struct CliResult {
  int status = -1;  // exit status; -1 when the process did not exit normally
  std::string out, err;
};

// What happens to the executable's stderr: kept apart in `err`, appended to `out` as a terminal shows it, or
// dropped.
enum class Stderr { Separate, IntoStdout, Discard };

inline CliResult run_vasotone(const std::string& args, Stderr mode = Stderr::Separate) {
  static int calls = 0;
  const std::string base = (std::filesystem::temp_directory_path() /
                            ("vasotone_cli_" + std::to_string(::getpid()) + "_" + std::to_string(++calls)))
                               .string();
  std::string redirect = " > " + base + ".out";
  switch (mode) {
    case Stderr::Separate: redirect += " 2> " + base + ".err"; break;
    case Stderr::IntoStdout: redirect += " 2>&1"; break;
    case Stderr::Discard: redirect += " 2> /dev/null"; break;
  }
  const int s = std::system((std::string(VASOTONE_BINARY) + " " + args + redirect).c_str());
  auto slurp = [](const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  };
  CliResult r;
  r.status = (s != -1 && WIFEXITED(s)) ? WEXITSTATUS(s) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  std::error_code ec;
  std::filesystem::remove(base + ".out", ec);
  std::filesystem::remove(base + ".err", ec);
  return r;
}

}  // namespace vasotone_test
