// The Catch2 main of every test executable, with a scratch directory per process.
//
// Tests write their files under std::filesystem::temp_directory_path(), and the vasotone processes they start
// inherit the environment. Before the session, TMPDIR is pointed at a fresh directory
// <system temp>/vasotone_tests_<pid>; after it the directory is removed, unless VASOTONE_KEEP_TEST_SCRATCH is set
// (then its path is printed, to look at a failing test's files). Without this the fault tests alone left ~400 MB per ctest run in /tmp (the
// interrupted runs' outputs), and a CI machine's disk filled over a few runs.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>

namespace {
namespace fs = std::filesystem;

fs::path make_scratch() {
  std::error_code ec;
  const fs::path root = fs::temp_directory_path(ec);
  if (ec) return {};
  const fs::path dir = root / ("vasotone_tests_" + std::to_string(::getpid()));
  fs::remove_all(dir, ec);
  if (!fs::create_directories(dir, ec) || ec) return {};
  ::setenv("TMPDIR", dir.c_str(), 1);
  return dir;
}
}  // namespace

int main(int argc, char* argv[]) {
  const pid_t owner = ::getpid();
  const fs::path scratch = make_scratch();
  const int failed = Catch::Session().run(argc, argv);
  if (!scratch.empty() && ::getpid() == owner) {  // a forked child that returns here leaves it alone
    std::error_code ec;
    if (std::getenv("VASOTONE_KEEP_TEST_SCRATCH") == nullptr)
      fs::remove_all(scratch, ec);
    else
      std::cerr << "test scratch directory kept: " << scratch.string() << "\n";
  }
  return failed;
}
