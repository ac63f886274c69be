// The default table's location (runtime/local/local_model.h). The table-interpolating
// LocalModel itself is composed in runtime/local/composite_local_model.cpp.
#include "runtime/local/local_model.h"

#include <cstdlib>
#include <fstream>
#include <string>

#include <dlfcn.h>
#include <unistd.h>

#include "common/errors.h"

namespace vasotone {

namespace {
bool readable(const std::string& path) { return std::ifstream(path).good(); }
std::string folder_of(const std::string& s) {
  const auto slash = s.rfind('/');
  return slash == std::string::npos ? std::string{} : s.substr(0, slash);
}
std::string executable_dir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return {};
  return folder_of(std::string(buf, static_cast<std::size_t>(n)));
}
// The folder of the binary this code is linked into: the executable for build/vasotone and the tests, the shared
// object for the Python module (build/python/vasotone*.so, loaded by /usr/bin/python3).
std::string code_dir() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&default_table_path), &info) == 0 || !info.dli_fname) return {};
  char buf[4096];
  if (!::realpath(info.dli_fname, buf)) return {};
  return folder_of(buf);
}
// tables/default.h5 in `dir` or up to three levels above it, or empty.
std::string table_above(std::string dir) {
  for (int level = 0; level < 4 && !dir.empty(); ++level) {
    const std::string candidate = dir + "/tables/default.h5";
    if (readable(candidate)) return candidate;
    dir = folder_of(dir);
  }
  return {};
}
}  // namespace

std::string default_table_path() {
  if (const char* env = std::getenv("VASOTONE_TABLE"); env && *env) return env;
  // build/vasotone, build/tests/tests_runtime, ...: up to three levels above the executable; then above the
  // binary holding this code (build/python/vasotone*.so in a python3 process).
  if (std::string t = table_above(executable_dir()); !t.empty()) return t;
  if (std::string t = table_above(code_dir()); !t.empty()) return t;
  return "tables/default.h5";  // relative to the working directory: the error message names it
}

}  // namespace vasotone
