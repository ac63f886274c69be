// Atomic writes and merging of tables (common/table/table_io.h).
#include <algorithm>
#include <ctime>
#include <filesystem>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/table/table_io.h"

namespace vasotone::table {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::vector<SurrogateLine> coarse_surrogate_lines(const TableData& t, double b_bound) {
  const Grid& G = t.grid;
  std::vector<SurrogateLine> lines;
  for (std::size_t v = 0; v < G.variants.size(); ++v)
    for (std::size_t jp = 0; jp < G.mean_pressure.size(); ++jp) {
      SurrogateLine L;
      for (std::size_t jn = 0; jn < G.no_ratio.size(); ++jn) {
        const PointData& P = t.points[G.index(static_cast<int>(v), static_cast<int>(jp), static_cast<int>(jn))];
        L.no_ratio.push_back(G.no_ratio[jn]);
        L.coef.push_back(P.fit.to_slope_form());
        L.refit.push_back(0);
        if (jn > 0 && (L.coef[jn - 1][1] > b_bound) != (P.fit.b > b_bound)) {
          // the switch lies inside (jn-1, jn): without refinement the node on the bound side stands for it
          L.kinks.push_back(P.fit.b > b_bound ? static_cast<int>(jn) - 1 : static_cast<int>(jn));
        }
      }
      lines.push_back(std::move(L));
    }
  return lines;
}

void write_table_atomic(const std::string& path, const TableData& t) {
  AtomicFile file(path, "table " + path);
  write_table(file.temp_path(), t);
  file.commit();
}

TableData merge_tables(const std::string& out, const std::vector<std::string>& inputs,
                       const std::function<void(TableData&)>& finalize) {
  if (inputs.empty()) throw InputError("tables merge: no input tables");
  TableData m = read_table(inputs[0], true);
  for (std::size_t k = 1; k < inputs.size(); ++k) {
    const TableData t = read_table(inputs[k], true);
    const std::string who = "tables merge: " + inputs[k] + " and " + inputs[0];
    if (t.parameter_hash != m.parameter_hash)
      throw InputError(who + " were built with different parameters (hash " + t.parameter_hash + " vs " + m.parameter_hash + ")");
    if (t.grid.canonical() != m.grid.canonical()) throw InputError(who + " have different grids");
    if (t.mesh.nodes != m.mesh.nodes || t.mesh.elements != m.mesh.elements || t.mesh.tissue != m.mesh.tissue)
      throw InputError(who + " have different meshes");
    if (t.n_sweep != m.n_sweep) throw InputError(who + " have different sweep sizes");
    for (int i = 0; i < m.grid.num_points(); ++i) {
      if (!t.done[i]) continue;
      if (m.done[i]) {
        const auto& a = m.points[i];
        const auto& b = t.points[i];
        const bool same = a.c_no == b.c_no && a.c_ros == b.c_ros && a.lambda_a == b.lambda_a &&
                          a.lambda_s == b.lambda_s && a.sweep_pressure == b.sweep_pressure &&
                          a.sweep_area == b.sweep_area && a.fit.to_array() == b.fit.to_array() &&
                          a.fit_rms == b.fit_rms && a.media.no_ratio == b.media.no_ratio &&
                          a.media.ros_ratio == b.media.ros_ratio && a.media.lambda_a == b.media.lambda_a &&
                          a.unloaded_area == b.unloaded_area && a.has_transient == b.has_transient &&
                          std::equal(a.transient_weights, a.transient_weights + kTransientRates,
                                     b.transient_weights) &&
                          a.transient_rows == b.transient_rows &&
                          std::equal(&a.transient_row_weights[0][0],
                                     &a.transient_row_weights[0][0] + kMaxTransientRows * kTransientRates,
                                     &b.transient_row_weights[0][0]);
        if (!same) throw InputError(who + " disagree at point " + std::to_string(i));
        continue;
      }
      m.points[i] = t.points[i];
      m.done[i] = 1;
      if (i < static_cast<int>(t.point_seconds.size()) && i < static_cast<int>(m.point_seconds.size()))
        m.point_seconds[i] = t.point_seconds[i];
    }
    m.build_seconds += t.build_seconds;
  }
  m.shard = m.complete() ? "" : "merged";
  m.build_time = utc_now();
  m.point_seconds.resize(m.grid.num_points(), 0.0);
  m.lines.clear();
  if (m.complete() && finalize) finalize(m);
  write_table_atomic(out, m);
  return m;
}

}  // namespace vasotone::table
