// `vasotone tables build GRID.toml --out FILE.h5 [--shard K/N] [--fresh]` (also under mpirun -np N) and
// `vasotone tables train GRID --table FILE`: the table commands that run the full FE model (FE builds only,
// registered by fe_extensions.cpp; the others are in app/tables_command.cpp).
#include <chrono>
#include <cstdio>
#include <iostream>

#include "app/commands.h"
#include "common/errors.h"
#include "common/table_io.h"
#include "offline/tables/builder.h"
#include "offline/tables/parallel.h"
#include "offline/tables/point_solver.h"
#include "offline/tables/reduced_training.h"
#include "runtime/reduced_transient_data.h"

namespace vasotone::cli {

namespace {

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

}  // namespace

void register_tables_build(CLI::App* tables) {
  auto* sub = tables->add_subcommand(
      "build", "run the full local model over a grid (TOML) and write the HDF5 table; resumes from checkpoints");
  static CommonOptions o;
  static std::string grid_file, out, shard;
  static bool fresh = false;
  add_common_options(sub, o);
  sub->add_option("GRID", grid_file, "grid file (TOML: no_ratio, mean_pressure_mmHg, pathology, regulation, set)")
      ->required();
  sub->add_option("--out", out, "table to write (FILE.h5)")->required();
  sub->add_option("--shard", shard, "K/N: build only the points with index % N == K (merge the shards afterwards)");
  sub->add_flag("--fresh", fresh, "discard checkpoints of an earlier run of this build instead of resuming");
  sub->callback([] {
    const table::GridFile g = table::read_grid_file(grid_file);
    CommonOptions with_grid = o;
    with_grid.sets = g.overrides;  // the grid's overrides first, the command line's win
    with_grid.sets.insert(with_grid.sets.end(), o.sets.begin(), o.sets.end());
    const Parameters p = with_grid.load();
    auto comm = offline::world_communicator();
    offline::BuildOptions bo;
    bo.out = out;
    bo.fresh = fresh;
    if (!shard.empty()) std::tie(bo.shard, bo.shards) = offline::parse_shard(shard);
    bo.log = [](const std::string& s) { std::cerr << s << std::endl; };
    const offline::BuildSummary S = offline::build_table(
        p, g.grid, [](const Parameters& vp, const offline::PointSpec& s) { return offline::solve_table_point(vp, s); },
        bo, *comm);
    if (comm->rank() != 0) return;
    Json j = Json::object();
    j["file"] = out;
    j["points_total"] = S.total;
    j["points_built"] = S.shard_points;
    j["resumed"] = S.resumed;
    j["computed"] = S.computed;
    j["complete"] = S.complete;
    j["ranks"] = comm->size();
    j["seconds"] = S.seconds;
    j["parameter_hash"] = table::parameter_hash(p);
    emit(o, j,
         out + ": " + std::to_string(S.shard_points) + " points (" + std::to_string(S.computed) + " computed, " +
             std::to_string(S.resumed) + " from checkpoints) in " + fmt("%.1f", S.seconds) + " s on " +
             std::to_string(comm->size()) + " rank(s)\n");
  });
}

// `tables train GRID --table FILE`: the reduced transient model of a complete table (docs/tables.md section 7.1).
void register_tables_train(CLI::App* tables) {
  auto* sub = tables->add_subcommand(
      "train", "train the reduced transient model of a complete table on full-model transients and add it (/reduced)");
  static CommonOptions o;
  static std::string grid_file, table_path;
  static int threads = 2, chemistry_modes = 30;
  add_common_options(sub, o);
  sub->add_option("GRID", grid_file, "the grid file the table was built from (its `set` overrides apply)")->required();
  sub->add_option("--chemistry-modes", chemistry_modes, "POD modes per species (default 30; runs may use fewer: "
                  "coupling.reduced_chemistry_modes)")->check(CLI::Range(1, 100));
  sub->add_option("--table", table_path, "the complete table to add the model to (replaced atomically)")->required();
  sub->add_option("--threads", threads, "training threads (default 2)")->check(CLI::Range(1, 64));
  sub->callback([] {
    const table::GridFile g = table::read_grid_file(grid_file);
    CommonOptions with_grid = o;
    with_grid.sets = g.overrides;
    with_grid.sets.insert(with_grid.sets.end(), o.sets.begin(), o.sets.end());
    const Parameters p = with_grid.load();
    const table::TableData t = table::read_table(table_path, false);
    if (!t.complete()) throw InputError("tables train: table " + table_path + " is incomplete (build or merge it first)");
    if (t.parameter_hash != table::parameter_hash(p))
      throw InputError("tables train: table " + table_path + " was built with other parameters (hash " + t.parameter_hash +
                       ", these " + table::parameter_hash(p) + "): give the grid file and --set of its build");
    if (!(t.grid.canonical() == g.grid.canonical()))
      throw InputError("tables train: table " + table_path + " has other axes than grid file " + grid_file);
    offline::ReducedTrainingOptions to;
    to.threads = threads;
    to.chemistry_modes = chemistry_modes;
    to.log = [](const std::string& line) { std::cerr << line << std::endl; };
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<ReducedVariant> r = offline::train_reduced(p, table_path, t, to);
    write_reduced(table_path, r);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Json j = Json::object();
    j["file"] = table_path;
    j["seconds"] = sec;
    Json vs = Json::array();
    std::string human = table_path + ": reduced transient model added in " + fmt("%.1f", sec) + " s:";
    for (const ReducedVariant& v : r) {
      Json x = Json::object();
      x["variant"] = t.grid.variants[static_cast<std::size_t>(v.variant)].name();
      x["chemistry_modes"] = v.basis.r_u() + v.basis.r_v();
      x["map_modes"] = v.map.num_modes();
      x["map_fields"] = static_cast<int>(v.map.centers.rows());
      x["training_steps"] = v.training_steps;
      vs.push_back(x);
      human += " " + t.grid.variants[static_cast<std::size_t>(v.variant)].name();
    }
    j["variants"] = vs;
    emit(o, j, human + "\n");
  });
}

}  // namespace vasotone::cli
