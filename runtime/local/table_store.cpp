#include "runtime/local/table_store.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "common/config.h"
#include "common/errors.h"
#include "common/h5.h"
#include "common/table/table_io.h"
#include "runtime/local/local_model.h"

namespace vasotone {

namespace {

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

// The /parameter_hash attribute of a table file, empty when the file is not a readable table. Cached by path,
// size and modification time (a store is scanned once per process, a rebuilt file read again).
std::string stored_hash(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return {};
  const std::string key = fmt::format("{}\n{}\n{}.{}", path, static_cast<long long>(st.st_size),
                                      static_cast<long long>(st.st_mtim.tv_sec), st.st_mtim.tv_nsec);
  static std::mutex mutex;
  static std::map<std::string, std::string> cache;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = cache.find(key); it != cache.end()) return it->second;
  }
  std::string hash;
  try {
    const h5::QuietErrors quiet;
    const h5::File f = h5::File::open(path, h5::File::Mode::read, h5::Report{});
    hash = f.attribute_string("parameter_hash");
  } catch (const std::exception&) {
    hash.clear();  // not a table: skipped
  }
  const std::lock_guard<std::mutex> lock(mutex);
  cache[key] = hash;
  return hash;
}

}  // namespace

std::string default_table_store() {
  if (const char* env = std::getenv("VASOTONE_TABLES"); env && *env) return env;
  return folder_of(default_table_path());
}

std::string TableStore::find(const std::string& hash) const {
  const std::string direct = path_for(hash);
  // DIR/HASH.h5 is the store's table of that hash even when it cannot be read: the table model then says what is
  // wrong with it (damaged, or built with other parameters) instead of "no table".
  struct stat st {};
  if (::stat(direct.c_str(), &st) == 0 && S_ISREG(st.st_mode)) return direct;
  std::vector<std::string> files;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".h5") files.push_back(it->path().string());
  std::sort(files.begin(), files.end());
  for (const auto& f : files)
    if (f != direct && stored_hash(f) == hash) return f;
  return {};
}

std::string default_store_grid() {
  const std::string tables = folder_of(default_table_path());
  const std::string grid = folder_of(tables) + "/pipelines/grids/default.toml";
  struct stat st {};
  return ::stat(grid.c_str(), &st) == 0 ? grid : std::string("pipelines/grids/default.toml");
}

double estimated_build_minutes(const std::string& grid, int ranks) {
  try {
    const int points = table::read_grid_file(grid).grid.num_points();
    // The shipped table (docs/tables.md, issue 26): 720 points in 242 s on 2 ranks (about 2 x 242 s serial), the
    // training 406 s on 2 threads, on an idle 2-core machine.
    const double seconds = points * (242.0 * 2.0 / std::max(1, std::min(ranks, 2)) + 406.0) / 720.0;
    return seconds / 60.0;
  } catch (const std::exception&) {
    return 0.0;
  }
}

std::vector<std::string> table_build_sets(const Parameters& segment_params, const std::string& grid) {
  // What a build of `grid` gives without --set: the defaults with the grid's own `set` list.
  Parameters base;
  try {
    for (const auto& a : table::read_grid_file(grid).overrides) apply_override(base, a);
  } catch (const std::exception&) {
    base = Parameters{};  // the command then names a grid that cannot be read: tables build says why
  }
  std::istringstream mine(parameters_canonical(segment_params, table::hashed_sections()));
  std::istringstream theirs(parameters_canonical(base, table::hashed_sections()));
  std::vector<std::string> sets;
  for (std::string a, b; std::getline(mine, a) && std::getline(theirs, b);) {
    if (a == b || a.rfind("calcification.enabled=", 0) == 0 || a.rfind("tone.regulation=", 0) == 0) continue;
    sets.push_back(a);  // the variant axis keys are the grid's
  }
  return sets;
}

std::string table_build_command(const Parameters& segment_params, const std::string& grid, const std::string& out) {
  std::string sets;
  for (const auto& a : table_build_sets(segment_params, grid)) sets += " --set '" + a + "'";
  return fmt::format("vasotone tables build {0}{1} --out {2} && vasotone tables train {0}{1} --table {2}", grid, sets,
                     out);
}

}  // namespace vasotone
