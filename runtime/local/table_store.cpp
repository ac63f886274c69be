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
  std::vector<std::string> found;
  for (const auto& f : files)
    if (f != direct && stored_hash(f) == hash) found.push_back(f);
  // Two tables of one hash (copies, or builds on other grids, one perhaps without a variant): the store does not
  // pick one by name (probe 2026-12-25, D13: the alphabetically first was taken even where it lacked the variant).
  if (found.size() > 1) {
    std::string names;
    for (std::size_t i = 0; i < found.size() && i < 4; ++i) names += (i ? ", '" : "'") + found[i] + "'";
    if (found.size() > 4) names += fmt::format(" and {} more", found.size() - 4);
    throw InputError(
        fmt::format("the table store '{}' holds {} tables of the parameter hash {} ({}): keep one, or "
                    "name the one to use {}, which the store takes first",
                    dir_, found.size(), hash, names, direct));
  }
  return found.empty() ? std::string() : found.front();
}

std::string default_store_grid() {
  const std::string tables = folder_of(default_table_path());
  const std::string grid = folder_of(tables) + "/pipelines/grids/fast.toml";
  struct stat st {};
  return ::stat(grid.c_str(), &st) == 0 ? grid : std::string("pipelines/grids/fast.toml");
}

double estimated_build_minutes(const std::string& grid, int ranks) {
  try {
    const table::GridFile g = table::read_grid_file(grid);
    const double points = g.grid.num_points();
    // Training runs: the schedules (16 by default) at the chemistry nodes (default every p_mean node) and at the
    // mechanics nodes (default 2).
    const double schedules = g.training.schedules.empty() ? 16.0 : static_cast<double>(g.training.schedules.size());
    const double chem = g.training.chemistry_pressures.empty() ? static_cast<double>(g.grid.mean_pressure.size())
                                                               : static_cast<double>(g.training.chemistry_pressures.size());
    const double mech = g.training.mechanics_pressures.empty() ? 2.0 : static_cast<double>(g.training.mechanics_pressures.size());
    // CPU seconds on the 2-core machine (docs/tables.md sections 10, 10.1): a steady point 0.67 s (default grid 720
    // points in 2 x 242 s, the fast grid 540 in 361 s); the training 98 s + 5.58 s per schedule run (a line
    // through the default grid's 812 s for 128 runs and the fast grid's 282 s for 33), on 2 threads.
    const double point_cpu = 0.67 * points, train_cpu = 98.0 + 5.58 * schedules * (chem + mech);
    return (point_cpu / std::max(1, std::min(ranks, 2)) + train_cpu / 2.0) / 60.0;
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
