// The table builder (offline/tables/builder.h).
#include "offline/tables/builder.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>

#include <fmt/format.h>

#include "common/atomic_file.h"
#include "common/config.h"
#include "common/errors.h"
#include "common/stopwatch.h"
#include "common/text.h"
#include "offline/mesh/mesh.h"
#include "offline/tables/checkpoint.h"
#include "offline/tables/surrogate_grid.h"

namespace vasotone::offline {

namespace fs = std::filesystem;

Parameters variant_parameters(const Parameters& p, const table::Variant& v) {
  Parameters q = p;
  q.calcification.enabled = v.pathology == Pathology::Calcified;
  q.tone.regulation = v.regulation;
  return q;
}

table::TableMesh table_mesh(const Parameters& p, const table::Grid& g) {
  table::TableMesh M;
  for (std::size_t v = 0; v < g.variants.size(); ++v) {
    const Parameters q = variant_parameters(p, g.variants[v]);
    const Mesh mesh = build_mesh(q.geometry, q.calcification);
    if (v == 0) {
      M.nodes = mesh.nodes;
      M.elements = mesh.elements;
      M.intima_nodes = mesh.intima_nodes;
      M.n_circumferential = mesh.n_circumferential;
      M.n_radial = mesh.n_radial;
      M.n_radial_media = mesh.n_radial_media;
    } else if (mesh.nodes != M.nodes || mesh.elements != M.elements) {
      throw std::logic_error("table_mesh: variants must share nodes and elements (only tissue tags differ)");
    }
    std::vector<int> tissue(mesh.num_elements());
    for (int e = 0; e < mesh.num_elements(); ++e) tissue[e] = static_cast<int>(mesh.tissue[e]);
    M.tissue.push_back(std::move(tissue));
  }
  return M;
}

std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  int k = -1, n = -1;
  try {
    if (slash == std::string::npos) throw std::invalid_argument(text);
    std::size_t used_k = 0, used_n = 0;
    k = std::stoi(text.substr(0, slash), &used_k);
    n = std::stoi(text.substr(slash + 1), &used_n);
    if (used_k != slash || used_n != text.size() - slash - 1) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    throw InputError("--shard: expected K/N with integers 0 <= K < N, got '" + text + "'");
  }
  if (n < 1 || k < 0 || k >= n) throw InputError("--shard: expected 0 <= K < N, got '" + text + "'");
  return {k, n};
}


namespace {

std::vector<std::string> checkpoint_files(const std::string& out) {
  std::vector<std::string> files;
  const fs::path p(out);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  const std::string prefix = p.filename().string() + ".ckpt.";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0) files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Step responses (docs/tables.md section 7) are fitted at two N nodes of every (variant, p_mean) line:
//  - the node closest to N = 1 (basal): its per-row fits give the transient lambda_a field. lambda_a
//    varies with N only across the tone switch (Eq. 25a, N ~ 1 .. 1.05) and a step from N = 1 crosses
//    it, so these fits hold the row dynamics where the mechanics is sensitive;
//  - the node closest to N = 1.2 (tone saturated, lambda_a = 1.296): its media-mean fit gives the
//    media-mean NO and ROS. A step from N = 1 relaxes the wall during the response and that geometry
//    change slows the fitted lags (measured: the media-mean NO of the +50 % TAWSS ramp then lagged the
//    full model by 1.6 %, 0.17 % with the N = 1.2 fit).
// One node when both are the same.
constexpr double kMechanicsStepNoRatio = 1.0, kChemistryStepNoRatio = 1.2;
int closest_no_node(const table::Grid& g, double target) {
  int best = 0;
  for (int j = 1; j < static_cast<int>(g.no_ratio.size()); ++j)
    if (std::abs(g.no_ratio[j] - target) < std::abs(g.no_ratio[best] - target)) best = j;
  return best;
}
bool transient_node(const table::Grid& g, int jn) {
  return jn == closest_no_node(g, kMechanicsStepNoRatio) || jn == closest_no_node(g, kChemistryStepNoRatio);
}
// Point i fits a step response: at those nodes, of every variant unless the regulated ones are skipped
// (BuildOptions::regulated_step_responses: their lags serve only the lag model, which `tables train` replaces).
bool transient_point(const table::Grid& g, int i, const BuildOptions& o) {
  if (!o.regulated_step_responses && g.variants[static_cast<std::size_t>(g.variant_of(i))].regulation) return false;
  return transient_node(g, g.no_of(i));
}

table::TableData table_skeleton(const Parameters& p, const table::Grid& g) {
  table::TableData t;
  t.vasotone_version = VASOTONE_VERSION;
  t.build_time = table::utc_now();
  t.parameter_hash = table::parameter_hash(p);
  t.hashed_canonical = table::hashed_canonical(p);
  t.parameters_canonical = parameters_canonical(p, {});
  t.parameters_json = parameters_to_json(p).dump(2);
  t.grid = g;
  t.mesh = table_mesh(p, g);
  t.n_sweep = p.sweep.steps + 1;
  t.points.resize(g.num_points());
  t.done.assign(g.num_points(), 0);
  t.point_seconds.assign(g.num_points(), 0.0);
  return t;
}


// Surrogate lines of one rank, exchanged through a small binary file (no MPI messages needed).
void write_lines(const std::string& path, const std::vector<std::pair<int, table::SurrogateLine>>& lines,
                 const RefineReport& R) {
  std::string f;  // written whole through the output layer (common/atomic_file.h) at the end
  auto put = [&](const void* p, std::size_t n) { f.append(static_cast<const char*>(p), n); };
  const std::int64_t head[4] = {static_cast<std::int64_t>(lines.size()), R.refits, R.kinks, R.nodes_added};
  put(head, sizeof head);
  put(&R.max_midpoint_error, sizeof(double));
  for (const auto& [l, L] : lines) {
    const std::int64_t h[3] = {l, static_cast<std::int64_t>(L.no_ratio.size()), static_cast<std::int64_t>(L.kinks.size())};
    put(h, sizeof h);
    put(L.no_ratio.data(), L.no_ratio.size() * sizeof(double));
    put(L.coef.data(), L.coef.size() * sizeof(L.coef[0]));
    put(L.refit.data(), L.refit.size());
    put(L.kinks.data(), L.kinks.size() * sizeof(int));
  }
  write_file_atomically(path, "tables build", f);
}

std::vector<std::pair<int, table::SurrogateLine>> read_lines(const std::string& path, RefineReport* R) {
  std::ifstream f(path, std::ios::binary);
  auto get = [&](void* p, std::size_t n) { f.read(static_cast<char*>(p), static_cast<std::streamsize>(n)); };
  std::int64_t head[4] = {0, 0, 0, 0};
  get(head, sizeof head);
  get(&R->max_midpoint_error, sizeof(double));
  R->refits = static_cast<int>(head[1]);
  R->kinks = static_cast<int>(head[2]);
  R->nodes_added = static_cast<int>(head[3]);
  std::vector<std::pair<int, table::SurrogateLine>> out;
  for (std::int64_t k = 0; k < head[0]; ++k) {
    std::int64_t h[3];
    get(h, sizeof h);
    table::SurrogateLine L;
    L.no_ratio.resize(h[1]);
    L.coef.resize(h[1]);
    L.refit.resize(h[1]);
    L.kinks.resize(h[2]);
    get(L.no_ratio.data(), L.no_ratio.size() * sizeof(double));
    get(L.coef.data(), L.coef.size() * sizeof(L.coef[0]));
    get(L.refit.data(), L.refit.size());
    get(L.kinks.data(), L.kinks.size() * sizeof(int));
    out.push_back({static_cast<int>(h[0]), std::move(L)});
  }
  if (!f) throw InputError("tables build: cannot read " + path + " (written by another rank)");
  return out;
}

using Clock = std::chrono::steady_clock;

// Which points are done already: every rank reads every checkpoint (from any earlier rank count).
void resume_from_checkpoints(table::TableData& t, const table::Grid& g, const BuildOptions& o,
                             const CheckpointLayout& layout, Communicator& comm) {
  std::string read_error;
  for (const auto& f : checkpoint_files(o.out)) {
    try {
      for (auto& rec : read_checkpoint(f, layout)) {
        if (rec.index < 0 || rec.index >= g.num_points()) continue;
        t.points[rec.index] = std::move(rec.data);
        t.point_seconds[rec.index] = rec.seconds;
        t.done[rec.index] = 1;
      }
    } catch (const InputError& e) {
      read_error = e.what();
    }
  }
  if (!comm.all(read_error.empty())) throw InputError(read_error.empty() ? "another rank could not read a checkpoint" : read_error);
}

// Dynamic schedule: the points in order of decreasing estimated cost (longest first), each rank takes the
// next one from a counter shared by all ranks when it is free. Which rank computes a point does not change
// its result, so the table does not depend on the rank count or the timing. Costs relative to a regulated
// point, measured on the default table (/build/point_seconds, 2026-12-14): points without tone regulation
// reuse their sweep (0.3-0.4), step-response points cost 2.2-3.1 times their kind.
std::vector<int> schedule_order(const table::Grid& g, const std::vector<int>& todo, const BuildOptions& o) {
  std::vector<int> order = todo;
  auto cost = [&](int i) {
    double c = g.variants[g.variant_of(i)].regulation ? 1.0 : 0.35;
    if (transient_point(g, i, o)) c *= 2.5;
    return c;
  };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return cost(a) > cost(b); });
  return order;
}

PointSpec point_spec(const table::Grid& g, int i, const BuildOptions& o) {
  PointSpec spec;
  spec.index = i;
  spec.variant_index = g.variant_of(i);
  spec.variant = g.variants[spec.variant_index];
  spec.no_ratio = g.no_ratio[g.no_of(i)];
  spec.mean_pressure = g.mean_pressure[g.pressure_of(i)];
  spec.transient = transient_point(g, i, o);
  return spec;
}

// The points of `order` this rank takes from the shared counter, each checkpointed as it is done (rank 0 logs
// the progress every o.progress_interval s). Returns the first failure ("" if none); counts this rank's points.
std::string compute_points(const Parameters& p, const table::Grid& g, const PointSolver& solve, const BuildOptions& o,
                           Communicator& comm, const std::vector<int>& order, const CheckpointLayout& layout,
                           const BuildSummary& S, Clock::time_point t0, int& computed_here) {
  const bool root = comm.rank() == 0;
  const std::unique_ptr<SharedCounter> counter = comm.shared_counter();  // collective
  CheckpointWriter writer(o.out + ".ckpt." + std::to_string(comm.rank()), layout);
  computed_here = 0;
  double last_report = -1e300;
  for (long k = counter->next(); k < static_cast<long>(order.size()); k = counter->next()) {
    const int i = order[static_cast<std::size_t>(k)];
    const PointSpec spec = point_spec(g, i, o);
    const auto ts = Clock::now();
    table::PointData d;
    try {
      d = solve(variant_parameters(p, spec.variant), spec);
    } catch (const std::exception& e) {
      return fmt::format("point {} ({}, p_mean = {:.6g} mmHg, N = {:.6g}): ", i, spec.variant.name(),
                         spec.mean_pressure / units::mmHg, spec.no_ratio) +
             e.what();
    }
    writer.append(i, d, seconds_since(ts));
    ++computed_here;
    if (root && o.log) {
      const double elapsed = seconds_since(t0);
      int done_all = 0;
      for (const auto& f : checkpoint_files(o.out)) done_all += checkpoint_record_count(f, layout);
      done_all = std::min(done_all, S.shard_points);
      if (elapsed - last_report >= o.progress_interval || done_all == S.shard_points) {
        last_report = elapsed;
        const int now = done_all - S.resumed;
        const double per = now > 0 ? elapsed / now : NAN;
        const double eta = per * (S.shard_points - done_all);
        o.log(fmt::format("tables: {}/{} points ({:.0f} %), {:.2f} s/point over {} rank{}, ETA {}", done_all,
                          S.shard_points, 100.0 * done_all / std::max(1, S.shard_points), per * comm.size(),
                          comm.size(), comm.size() > 1 ? "s" : "", text::duration(eta)));
      }
    }
  }
  return "";
}

// Every rank assembles the table from all checkpoints (the other ranks' points too).
void gather_points(table::TableData& t, const BuildOptions& o, const CheckpointLayout& layout, int total) {
  for (const auto& f : checkpoint_files(o.out))
    for (auto& rec : read_checkpoint(f, layout)) {
      if (rec.index < 0 || rec.index >= total || rec.index % o.shards != o.shard) continue;
      t.points[rec.index] = std::move(rec.data);
      t.point_seconds[rec.index] = rec.seconds;
      t.done[rec.index] = 1;
    }
  for (int i = 0; i < total; ++i)
    if (i % o.shards == o.shard && !t.done[i])
      throw SolverError("tables build: point " + std::to_string(i) + " missing after the build (checkpoint lost?)");
}

// Surrogate lines of a complete table, dealt to the ranks like the points: lines with tone regulation first
// (their kinks cost most of the refits), the next line to whichever rank is free; each rank writes its lines to
// <out>.lines.<rank> and rank 0 collects them into t.lines. A line's result does not depend on the rank.
void refine_lines(table::TableData& t, const table::Grid& g, const BuildOptions& o, Communicator& comm) {
  const auto t_lines = Clock::now();
  const int np = static_cast<int>(g.mean_pressure.size());
  const int n_lines = static_cast<int>(g.variants.size() * g.mean_pressure.size());
  RefineReport R;
  std::vector<std::pair<int, table::SurrogateLine>> mine_lines;
  std::vector<int> line_order(n_lines);
  for (int l = 0; l < n_lines; ++l) line_order[l] = l;
  std::stable_sort(line_order.begin(), line_order.end(),
                   [&](int a, int b) { return g.variants[a / np].regulation > g.variants[b / np].regulation; });
  {
    const std::unique_ptr<SharedCounter> line_counter = comm.shared_counter();  // collective
    for (long k = line_counter->next(); k < n_lines; k = line_counter->next()) {
      const int l = line_order[static_cast<std::size_t>(k)];
      mine_lines.push_back({l, refine_surrogate_line(t, l / np, l % np, RefineOptions{}, &R)});
    }
  }
  write_lines(o.out + ".lines." + std::to_string(comm.rank()), mine_lines, R);
  comm.barrier();
  if (comm.rank() != 0) return;
  t.lines.assign(n_lines, {});
  RefineReport total;
  for (int r = 0; r < comm.size(); ++r) {
    const std::string f = o.out + ".lines." + std::to_string(r);
    RefineReport rr;
    for (auto& [l, line] : read_lines(f, &rr)) t.lines[l] = std::move(line);
    total.refits += rr.refits;
    total.kinks += rr.kinks;
    total.nodes_added += rr.nodes_added;
    total.max_midpoint_error = std::max(total.max_midpoint_error, rr.max_midpoint_error);
    fs::remove(f);
  }
  if (o.log)
    o.log(fmt::format("tables: surrogate lines: {} kinks, {} nodes added by {} fits of interpolated FE areas (midpoint "
                      "error {:.2g}) in {:.1f} s",
                      total.kinks, total.nodes_added, total.refits, total.max_midpoint_error, seconds_since(t_lines)));
}

}  // namespace

BuildSummary build_table(const Parameters& p, const table::Grid& g, const PointSolver& solve, const BuildOptions& o,
                         Communicator& comm) {
  g.validate();
  if (o.out.empty()) throw InputError("tables build: --out FILE.h5 is required");
  if (o.shards < 1 || o.shard < 0 || o.shard >= o.shards) throw InputError("tables build: invalid shard");
  const auto t0 = Clock::now();
  const bool root = comm.rank() == 0;
  auto log = [&](const std::string& s) {
    if (root && o.log) o.log(s);
  };

  table::TableData t = table_skeleton(p, g);
  CheckpointLayout layout;
  layout.n_nodes = t.mesh.num_nodes();
  layout.n_elements = t.mesh.num_elements();
  layout.n_sweep = t.n_sweep;
  layout.key = checkpoint_key(t.hashed_canonical, g, layout.n_nodes, layout.n_elements, layout.n_sweep);
  if (!o.regulated_step_responses) layout.key ^= 0x5eb0e5f0a11c0de1ULL;  // other points: not resumable across

  if (o.fresh) {
    if (root)
      for (const auto& f : checkpoint_files(o.out)) fs::remove(f);
    comm.barrier();
  }
  resume_from_checkpoints(t, g, o, layout, comm);

  BuildSummary S;
  S.total = g.num_points();
  std::vector<int> todo;
  for (int i = 0; i < S.total; ++i) {
    if (i % o.shards != o.shard) continue;
    ++S.shard_points;
    if (t.done[i])
      ++S.resumed;
    else
      todo.push_back(i);
  }
  const std::vector<int> order = schedule_order(g, todo, o);

  log(fmt::format("tables: {} grid points{}, {} to compute ({} from checkpoints), {}", S.shard_points,
                  o.shards > 1 ? fmt::format(" in shard {}/{}", o.shard, o.shards) : "", todo.size(), S.resumed,
                  comm.describe()));
  comm.barrier();  // everybody has read the checkpoints before anybody truncates its own

  int computed_here = 0;  // points this rank took from the counter
  const std::string failure = compute_points(p, g, solve, o, comm, order, layout, S, t0, computed_here);
  if (!comm.all(failure.empty())) {
    if (!failure.empty()) throw SolverError("tables build: " + failure + " (finished points are checkpointed)");
    throw SolverError("tables build: a point failed on another rank (finished points are checkpointed)");
  }
  comm.barrier();
  log(fmt::format("tables: {} points computed in {}{}", todo.size(), text::duration(seconds_since(t0)),
                  comm.size() > 1 ? fmt::format(" (rank 0 computed {})", computed_here) : ""));

  S.computed = static_cast<int>(todo.size());
  gather_points(t, o, layout, S.total);
  if (o.shards > 1) t.shard = std::to_string(o.shard) + "/" + std::to_string(o.shards);
  if (t.complete()) refine_lines(t, g, o, comm);
  comm.barrier();  // every rank has read the checkpoints before rank 0 removes them
  S.seconds = seconds_since(t0);
  if (root) {
    double total = 0;
    for (double s : t.point_seconds) total += s;
    t.build_seconds = total;
    table::write_table_atomic(o.out, t);
    for (const auto& f : checkpoint_files(o.out)) fs::remove(f);
    S.complete = t.complete();
    log(fmt::format("tables: wrote {} ({}/{} points{}) in {}", o.out, t.points_done(), S.total,
                    S.complete ? "" : ", incomplete: merge the shards", text::duration(S.seconds)));
  }
  comm.barrier();
  S.complete = o.shards == 1;
  return S;
}

}  // namespace vasotone::offline
