// The default table's location (runtime/local/local_model.h). The table-interpolating
// LocalModel itself is composed in runtime/local/composite_local_model.cpp.
#include "runtime/local/local_model.h"

#include <cstdlib>
#include <fstream>
#include <string>

#include <unistd.h>

#include "common/errors.h"

namespace vasotone {

namespace {
bool readable(const std::string& path) { return std::ifstream(path).good(); }
std::string executable_dir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return {};
  std::string s(buf, static_cast<std::size_t>(n));
  const auto slash = s.rfind('/');
  return slash == std::string::npos ? std::string{} : s.substr(0, slash);
}
}  // namespace

std::string default_table_path() {
  if (const char* env = std::getenv("VASOTONE_TABLE"); env && *env) return env;
  const std::string dir = executable_dir();
  // build/vasotone, build/tests/tests_runtime, ...: look up to three levels above the executable.
  std::string up = dir;
  for (int level = 0; level < 4 && !up.empty(); ++level) {
    const std::string candidate = up + "/tables/default.h5";
    if (readable(candidate)) return candidate;
    const auto slash = up.rfind('/');
    up = slash == std::string::npos ? std::string{} : up.substr(0, slash);
  }
  return "tables/default.h5";  // relative to the working directory: the error message names it
}

}  // namespace vasotone
