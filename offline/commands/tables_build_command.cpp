#include "offline/commands/tables_build_command.h"

#include <chrono>

#include <fmt/format.h>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/stopwatch.h"
#include "common/units.h"
#include "offline/tables/parallel.h"
#include "offline/tables/point_solver.h"
#include "offline/tables/reduced_training.h"
#include "runtime/commands/tables_command.h"
#include "runtime/local/table_store.h"

namespace vasotone::commands {

Parameters load_with_grid(const ConfigInput& input, const table::GridFile& g) {
  std::vector<std::string> sets = g.overrides;  // the grid's overrides first, the command line's win
  sets.insert(sets.end(), input.sets.begin(), input.sets.end());
  Parameters p = load_parameters(input.config, sets);
  refuse_segment_arteries(p, "a table build");
  return p;
}

namespace {
// The grid a build without GRID uses, and the store's file for the parameters of a build without --out / --table.
std::string grid_or_default(const std::string& grid) { return grid.empty() ? default_store_grid() : grid; }
std::string store_file(const std::string& given, const std::string& store, const Parameters& p) {
  if (!given.empty() && !store.empty())  // probe 2026-12-25, D9
    throw InputError("--tables names the store for a table without a file name: it has no effect with a file (" + given +
                     ")");
  if (!given.empty()) return given;
  return TableStore(store.empty() ? default_table_store() : store).path_for(table::parameter_hash(p));
}
// The grid file's [training] table over the trainer's defaults (schedules by index into the default list).
void apply_training_grid(const table::TrainingGrid& tg, offline::ReducedTrainingOptions& to) {
  for (double p : tg.chemistry_pressures) to.chemistry_pressures_mmHg.push_back(p / units::mmHg);
  if (!tg.mechanics_pressures.empty()) {
    to.mechanics_pressures_mmHg.clear();
    for (double p : tg.mechanics_pressures) to.mechanics_pressures_mmHg.push_back(p / units::mmHg);
  }
  if (tg.schedules.empty()) return;
  const std::vector<offline::TrainingSchedule> all = offline::default_training_schedules();
  to.schedules.clear();
  for (int k : tg.schedules) {
    if (k >= static_cast<int>(all.size()))
      throw InputError("grid file: training.schedules: index " + std::to_string(k) + " beyond the " +
                       std::to_string(all.size()) + " default schedules (0.." + std::to_string(all.size() - 1) + ")");
    to.schedules.push_back(all[static_cast<std::size_t>(k)]);
  }
}
}  // namespace

TablesBuildResult run_tables_build(const TablesBuildOptions& o) {
  const table::GridFile g = table::read_grid_file(grid_or_default(o.grid_file));
  const Parameters p = load_with_grid(o.input, g);
  const std::string out = store_file(o.out, o.tables, p);
  require_writable_file(out, "tables build: --out");  // before any point is computed
  const std::shared_ptr<offline::Communicator> comm = o.comm ? o.comm : offline::world_communicator();
  offline::BuildOptions bo;
  bo.out = out;
  bo.fresh = o.fresh;
  if (!o.shard.empty()) std::tie(bo.shard, bo.shards) = offline::parse_shard(o.shard);
  bo.log = o.log;
  bo.regulated_step_responses = g.regulated_step_responses;
  TablesBuildResult r;
  r.summary = offline::build_table(
      p, g.grid, [](const Parameters& vp, const offline::PointSpec& s) { return offline::solve_table_point(vp, s); },
      bo, *comm);
  r.file = out;
  r.rank = comm->rank();
  r.ranks = comm->size();
  r.parameter_hash = table::parameter_hash(p);
  return r;
}

Json tables_build_json(const TablesBuildResult& r) {
  Json j = Json::object();
  j["file"] = r.file;
  j["points_total"] = r.summary.total;
  j["points_built"] = r.summary.shard_points;
  j["resumed"] = r.summary.resumed;
  j["computed"] = r.summary.computed;
  j["complete"] = r.summary.complete;
  j["ranks"] = r.ranks;
  j["seconds"] = r.summary.seconds;
  j["parameter_hash"] = r.parameter_hash;
  return j;
}

std::string tables_build_text(const TablesBuildResult& r) {
  return fmt::format("{}: {} points ({} computed, {} from checkpoints) in {:.1f} s on {} rank(s)\n", r.file,
                     r.summary.shard_points, r.summary.computed, r.summary.resumed, r.summary.seconds, r.ranks);
}

TablesTrainResult run_tables_train(const TablesTrainOptions& o_in) {
  TablesTrainOptions o = o_in;
  o.grid_file = grid_or_default(o.grid_file);
  const table::GridFile g = table::read_grid_file(o.grid_file);
  const Parameters p = load_with_grid(o.input, g);
  o.table = store_file(o.table, o.tables, p);
  const table::TableData t = table::read_table(o.table, false);
  if (!t.complete()) throw InputError("tables train: table " + o.table + " is incomplete (build or merge it first)");
  if (t.parameter_hash != table::parameter_hash(p))
    throw InputError("tables train: table " + o.table + " was built with other parameters (hash " + t.parameter_hash +
                     ", these " + table::parameter_hash(p) + "): give the grid file and --set of its build");
  if (!(t.grid.canonical() == g.grid.canonical()))
    throw InputError("tables train: table " + o.table + " has other axes than grid file " + o.grid_file);
  require_writable_file(o.table, "tables train: table");  // replaced at the end: found before the training
  offline::ReducedTrainingOptions to;
  to.threads = o.threads;
  to.chemistry_modes = o.chemistry_modes;
  to.log = o.log;
  apply_training_grid(g.training, to);
  const auto t0 = std::chrono::steady_clock::now();
  TablesTrainResult r;
  r.variants = offline::train_reduced(p, o.table, t, to);
  write_reduced(o.table, r.variants);
  r.seconds = seconds_since(t0);
  r.file = o.table;
  r.grid = t.grid;
  return r;
}

Json tables_train_json(const TablesTrainResult& r) {
  Json j = Json::object();
  j["file"] = r.file;
  j["seconds"] = r.seconds;
  j["variants"] = reduced_variants_json(r.grid, r.variants);
  return j;
}

std::string tables_train_text(const TablesTrainResult& r) {
  std::string h = fmt::format("{}: reduced transient model added in {:.1f} s:", r.file, r.seconds);
  for (const ReducedVariant& v : r.variants) h += " " + r.grid.variants[static_cast<std::size_t>(v.variant)].name();
  return h + "\n";
}

}  // namespace vasotone::commands
