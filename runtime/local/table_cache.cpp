#include "runtime/local/table_cache.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <mutex>

namespace vasotone {

namespace {

struct Entry {
  CachedTable table;
  std::shared_ptr<const TableInterpolator> fields;
  std::shared_ptr<const std::vector<ReducedVariant>> reduced;
  std::map<int, std::shared_ptr<const std::vector<ReducedVariant>>> truncated;  // by chemistry modes
};

std::mutex g_mutex;
std::map<std::string, Entry> g_entries;  // key: path, size, mtime

std::string cache_key(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  const auto mtime = std::filesystem::last_write_time(path, ec);
  return path + "\n" + std::to_string(ec ? 0 : size) + "\n" +
         std::to_string(ec ? 0 : static_cast<long long>(mtime.time_since_epoch().count()));
}

}  // namespace

CachedTable cached_table(const std::string& path) {
  const std::string key = cache_key(path);
  std::lock_guard<std::mutex> lock(g_mutex);
  auto it = g_entries.find(key);
  if (it != g_entries.end()) return it->second.table;
  auto meta = std::make_shared<const table::TableData>(table::read_table(path, false));
  Entry e;
  e.table.meta = meta;
  e.table.steady = std::make_shared<const TableInterpolator>(*meta);
  return g_entries.emplace(key, std::move(e)).first->second.table;
}

std::shared_ptr<const TableInterpolator> cached_table_with_fields(const std::string& path) {
  const CachedTable t = cached_table(path);
  const std::string key = cache_key(path);
  std::lock_guard<std::mutex> lock(g_mutex);
  Entry& e = g_entries[key];
  if (e.fields) return e.fields;
  const auto la = table::read_point_field(path, "/points/lambda_a", t.meta->grid.num_points(), t.meta->mesh.num_elements());
  auto interp = std::make_shared<TableInterpolator>(*t.steady);
  interp->load_lambda_fields(*t.meta, la);
  e.fields = interp;
  return e.fields;
}

std::shared_ptr<const std::vector<ReducedVariant>> cached_reduced(const std::string& path) {
  const CachedTable t = cached_table(path);  // verifies the file (checksum over every dataset, /reduced included)
  const std::string key = cache_key(path);
  std::lock_guard<std::mutex> lock(g_mutex);
  Entry& e = g_entries[key];
  if (!e.reduced) {
    std::vector<ReducedVariant> r = read_reduced(path);
    validate_reduced(*t.meta, r, path);  // a sealed but implausible /reduced is refused by name
    e.reduced = std::make_shared<const std::vector<ReducedVariant>>(std::move(r));
  }
  return e.reduced;
}

std::shared_ptr<const std::vector<ReducedVariant>> cached_reduced(const std::string& path, int modes) {
  const auto full = cached_reduced(path);
  bool cut = false;
  for (const ReducedVariant& r : *full) cut = cut || (modes > 0 && (modes < r.basis.r_u() || modes < r.basis.r_v()));
  if (!cut) return full;
  const std::string key = cache_key(path);
  std::lock_guard<std::mutex> lock(g_mutex);
  auto& t = g_entries[key].truncated[modes];
  if (!t) {
    std::vector<ReducedVariant> v;
    for (const ReducedVariant& r : *full)
      v.push_back(truncate_chemistry(r, std::min(modes, r.basis.r_u()), std::min(modes, r.basis.r_v())));
    t = std::make_shared<const std::vector<ReducedVariant>>(std::move(v));
  }
  return t;
}

}  // namespace vasotone
