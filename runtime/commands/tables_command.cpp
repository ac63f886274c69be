#include "runtime/commands/tables_command.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/units.h"
#include "runtime/commands/surrogate_json.h"

namespace vasotone::commands {

namespace {

Json mmHg_list(const std::vector<double>& pa) {
  Json a = Json::array();
  for (double x : pa) a.push_back(x / units::mmHg);
  return a;
}

std::string variant_name(const TablesInfoResult& r, const ReducedVariant& v) {
  return r.table.grid.variants[static_cast<std::size_t>(v.variant)].name();
}

std::string reduced_text(const TablesInfoResult& r) {
  if (r.reduced.empty()) return "none (transients of regulated walls: lag model, section 7)";
  std::string s;
  for (const ReducedVariant& v : r.reduced)
    s += fmt::format("{}{} ({} + {} chemistry modes, map {} modes on {} fields)", s.empty() ? "" : "; ",
                     variant_name(r, v), v.basis.r_u(), v.basis.r_v(), v.map.num_modes(), v.map.centers.rows());
  return s;
}

}  // namespace

Json reduced_variants_json(const table::Grid& grid, const std::vector<ReducedVariant>& reduced) {
  Json red = Json::array();
  for (const ReducedVariant& v : reduced) {
    Json x = Json::object();
    x["variant"] = grid.variants[static_cast<std::size_t>(v.variant)].name();
    x["chemistry_modes"] = v.basis.r_u() + v.basis.r_v();
    x["map_modes"] = v.map.num_modes();
    x["map_fields"] = static_cast<int>(v.map.centers.rows());
    x["training_steps"] = v.training_steps;
    red.push_back(x);
  }
  return red;
}

TablesInfoResult run_tables_info(const TablesInfoOptions& o) {
  TablesInfoResult r;
  r.file = o.file;
  r.table = table::read_table(o.file, false);
  r.run_hash = table::parameter_hash(o.input.load_wall("tables info"));
  const table::TableData& t = r.table;
  for (std::size_t i = 0; i < t.points.size(); ++i)
    if (t.done[i]) {
      r.fit_rms_max = std::max(r.fit_rms_max, t.points[i].fit_rms);
      if (!t.points[i].sweep_pressure.empty())
        r.sweep_max_pressure = std::max(r.sweep_max_pressure, t.points[i].sweep_pressure.back());
      r.transient_fits += t.points[i].has_transient;
    }
  r.reduced = read_reduced(o.file);
  validate_reduced(r.table, r.reduced, o.file);
  return r;
}

Json tables_info_json(const TablesInfoResult& r) {
  const table::TableData& t = r.table;
  Json j = Json::object();
  j["file"] = r.file;
  j["schema_version"] = t.schema_version;
  j["vasotone_version"] = t.vasotone_version;
  j["build_time"] = t.build_time;
  j["parameter_hash"] = t.parameter_hash;
  j["parameters_match"] = r.run_hash == t.parameter_hash;
  j["run_parameter_hash"] = r.run_hash;
  j["complete"] = t.complete();
  j["points_done"] = t.points_done();
  j["points_total"] = t.grid.num_points();
  j["shard"] = t.shard;
  Json axes = Json::object();
  axes["no_ratio"] = Json(t.grid.no_ratio);
  axes["mean_pressure_mmHg"] = mmHg_list(t.grid.mean_pressure);
  Json vars = Json::array();
  for (const auto& v : t.grid.variants) vars.push_back(v.name());
  axes["variants"] = vars;
  j["axes"] = axes;
  Json mesh = Json::object();
  mesh["nodes"] = t.mesh.num_nodes();
  mesh["elements"] = t.mesh.num_elements();
  j["mesh"] = mesh;
  Json sweep = Json::object();
  sweep["points"] = t.n_sweep;
  sweep["max_pressure_mmHg"] = r.sweep_max_pressure / units::mmHg;
  j["sweep"] = sweep;
  j["fit_rms_max_cm2"] = r.fit_rms_max / units::cm2;
  j["transient_fits"] = r.transient_fits;
  j["build_seconds"] = t.build_seconds;
  j["reduced"] = reduced_variants_json(t.grid, r.reduced);
  return j;
}

std::string tables_info_text(const TablesInfoResult& r) {
  const table::TableData& t = r.table;
  const auto& g = t.grid;
  std::string h = fmt::format("{}: vasotone table, schema {}, built {} by vasotone {}\n", r.file, t.schema_version,
                              t.build_time, t.vasotone_version);
  h += fmt::format("  points     {}/{}{}\n", t.points_done(), g.num_points(),
                   t.complete() ? " (complete)" : " (INCOMPLETE" + (t.shard.empty() ? "" : ", shard " + t.shard) + ")");
  h += fmt::format("  N          {} values in [{:g}, {:g}]\n", g.no_ratio.size(), g.no_ratio.front(),
                   g.no_ratio.back());
  h += fmt::format("  p_mean     {} values in [{:g}, {:g}] mmHg\n", g.mean_pressure.size(),
                   g.mean_pressure.front() / units::mmHg, g.mean_pressure.back() / units::mmHg);
  h += "  variants  ";
  for (const auto& v : g.variants) h += " " + v.name();
  h += fmt::format("\n  mesh       {} nodes, {} elements\n", t.mesh.num_nodes(), t.mesh.num_elements());
  h += fmt::format("  sweep      {} points, 0..{:g} mmHg; max fit rms {:.3g} cm^2\n", t.n_sweep,
                   r.sweep_max_pressure / units::mmHg, r.fit_rms_max / units::cm2);
  h += fmt::format("  transient  {} step-response fits\n", r.transient_fits);
  h += "  reduced    " + reduced_text(r) + "\n";
  h += fmt::format("  hash       {}{}\n", t.parameter_hash,
                   r.run_hash == t.parameter_hash ? " (matches the current parameters)"
                                                  : " (DIFFERS from the current parameters: " + r.run_hash + ")");
  return h;
}

namespace {

// The lumen law's pressures of `tables query`: --pressures-mmHg (checked), else the sweep pressures; Pa.
std::vector<double> query_pressures(const TablesQueryOptions& o, const Parameters& p) {
  std::vector<double> at;
  for (double x : o.pressures_mmHg) {
    if (!std::isfinite(x) || x < 0)
      throw InputError(fmt::format("--pressures-mmHg: every pressure must be a finite number >= 0, got {:g}", x));
    at.push_back(x * units::mmHg);
  }
  if (at.empty())
    for (int k = 0; k <= p.sweep.steps; ++k) at.push_back(p.sweep.pressure(k));
  return at;
}

}  // namespace

TablesQueryResult run_tables_query(const TablesQueryOptions& o) {
  const Parameters p = o.input.load_wall("tables query");
  TablesQueryResult r;
  auto add_note = [&r, &o](const std::string& s) {
    r.notes.push_back(s);
    if (o.note) o.note(s);
  };
  LocalModelOptions lo;
  lo.table_path = o.file;
  lo.fallback = o.fallback;
  lo.full_factory = o.full_factory;
  lo.notify = add_note;
  const double N = o.no_ratio, p_mmHg = o.mean_pressure_mmHg;
  if (!(N >= 0) || !std::isfinite(N)) throw InputError("--no-ratio must be a finite number >= 0");
  // Finite in Pa too (probe 2026-12-25, D11: 1e308 mmHg is inf Pa, and the query failed as a solver error); no
  // artery holds 10^5 mmHg.
  if (!(p_mmHg >= 0) || !(p_mmHg <= 1e5)) throw InputError("--mean-pressure-mmHg must be in [0, 1e5] mmHg");
  auto model = make_table_local_model(p, lo);
  r.response = model->steady(LocalQuery{N, p_mmHg * units::mmHg, o.pathology});
  r.model = model->describe();
  r.file = o.file;
  r.pathology = to_string(o.pathology);
  r.regulation = p.tone.regulation;
  r.no_ratio = N;
  r.mean_pressure_mmHg = p_mmHg;
  const Surrogate& law = r.response.surrogate;
  for (double pk : query_pressures(o, p)) {
    if (pk > law.p_hi * (1 + 1e-12))
      add_note(fmt::format("{:g} mmHg is above the law's range ({:g} mmHg): extrapolated", pk / units::mmHg,
                           law.p_hi / units::mmHg));
    r.pressure_mmHg.push_back(pk / units::mmHg);
    r.area_cm2.push_back(law.area(pk) / units::cm2);
  }
  return r;
}

Json tables_query_json(const TablesQueryResult& r) {
  const LocalResponse& x = r.response;
  Json j = Json::object();
  j["source"] = local_source_name(x.source);
  j["table"] = r.file;
  j["no_ratio"] = r.no_ratio;
  j["mean_pressure_mmHg"] = r.mean_pressure_mmHg;
  j["pathology"] = r.pathology;
  j["regulation"] = r.regulation;
  j["fit"] = eq27_json(x.surrogate);
  j["surrogate"] = lumen_law_json(x.surrogate);
  j["pressure_mmHg"] = Json(r.pressure_mmHg);
  j["area_cm2"] = Json(r.area_cm2);
  j["no_media_mean_ratio"] = x.media.no_ratio;
  j["ros_media_mean_ratio"] = x.media.ros_ratio;
  j["lambda_a_media_mean"] = x.media.lambda_a;
  j["unloaded_radius_mm"] = x.unloaded_radius / units::mm;
  j["fit_rms_cm2"] = x.fit_rms / units::cm2;
  j["sweep_max_pressure_mmHg"] = x.max_pressure / units::mmHg;
  Json nj = Json::array();
  for (const auto& s : r.notes) nj.push_back(s);
  j["notes"] = nj;
  return j;
}

std::string tables_query_text(const TablesQueryResult& r) {
  const LocalResponse& x = r.response;
  const Eq27& s = x.surrogate.coefficients;
  std::string h = fmt::format("source {} ({})\n", local_source_name(x.source), r.model);
  h += fmt::format("Eq. 27: a = {:.6g} cm^2, b = {:.6g}, c = {:.6g} mmHg, d = {:.6g} cm^2\n  p [mmHg]   A [cm^2]\n",
                   s.a / units::cm2, s.b, s.c / units::mmHg, s.d / units::cm2);
  for (std::size_t k = 0; k < r.pressure_mmHg.size(); ++k)
    h += fmt::format("{:10.2f}{:11.5f}\n", r.pressure_mmHg[k], r.area_cm2[k]);
  h += fmt::format("media means: NO {:.6f}, ROS {:.6f}, lambda_a {:.6f}; unloaded radius {:.5f} mm\n", x.media.no_ratio,
                   x.media.ros_ratio, x.media.lambda_a, x.unloaded_radius / units::mm);
  return h;
}

namespace {
// The /reduced of the merge's inputs: each one validated against its own table; those that have one must agree.
struct MergedReduced {
  std::vector<ReducedVariant> variants;
  std::string from;  // the first input that has it
};
MergedReduced reduced_of_inputs(const std::vector<std::string>& inputs) {
  MergedReduced m;
  for (const std::string& in : inputs) {
    std::vector<ReducedVariant> r = read_reduced(in);
    if (r.empty()) continue;
    validate_reduced(table::read_table(in, false), r, in);
    if (m.variants.empty()) {
      m.variants = std::move(r);
      m.from = in;
    } else if (!same_reduced(m.variants, r)) {
      throw InputError("tables merge: " + in + " and " + m.from +
                       " carry different reduced transient models (/reduced): merge the tables without them and "
                       "retrain the result with `vasotone tables train`");
    }
  }
  if (m.variants.empty()) return m;
  std::vector<std::uint8_t> done;  // the union of the inputs' points: a reduced model belongs to a complete table
  for (const std::string& in : inputs) {
    const table::TableData t = table::read_table(in, false);
    done.resize(t.done.size(), 0);
    for (std::size_t i = 0; i < t.done.size() && i < done.size(); ++i) done[i] |= t.done[i];
  }
  if (std::count(done.begin(), done.end(), std::uint8_t(1)) != static_cast<std::ptrdiff_t>(done.size()))
    throw InputError("tables merge: " + m.from +
                     " carries a reduced transient model (/reduced), but the merged table "
                     "would be incomplete: a reduced model belongs to a complete table (merge every shard)");
  return m;
}
}  // namespace

TablesMergeResult run_tables_merge(const TablesMergeOptions& o) {
  // Without the FE code the coefficient lines cannot be refined (they need fit_surrogate): say so.
  std::function<void(table::TableData&)> finish = o.finish;
  if (!finish)
    finish = [](table::TableData&) {
      throw InputError("tables merge: this vasotone has no FE code to finish the table (surrogate lines); "
                       "merge with an FE build");
    };
  require_writable_file(o.out, "tables merge: OUT");  // before the inputs are read
  const MergedReduced red = reduced_of_inputs(o.inputs);
  if (!red.variants.empty()) {  // valid for the merged table, or refused before anything is written
    const auto lines = finish;
    finish = [&red, lines](table::TableData& m) {
      lines(m);
      try {
        validate_reduced(m, red.variants, red.from);
      } catch (const InputError& e) {
        throw InputError(std::string("tables merge: the reduced transient model (/reduced) of ") + red.from +
                         " does not fit the merged table (" + e.what() + "); merge without it and retrain");
      }
    };
  }
  const table::TableData m = table::merge_tables(o.out, o.inputs, finish);
  if (!red.variants.empty()) {
    try {
      write_reduced(o.out, red.variants);
    } catch (...) {
      std::error_code ec;
      std::filesystem::remove(o.out, ec);  // never a merged table without the /reduced its inputs had
      throw;
    }
  }
  TablesMergeResult r;
  r.reduced_variants = static_cast<int>(red.variants.size());
  r.file = o.out;
  r.inputs = static_cast<int>(o.inputs.size());
  r.points_done = m.points_done();
  r.points_total = m.grid.num_points();
  r.complete = m.complete();
  r.parameter_hash = m.parameter_hash;
  return r;
}

Json tables_merge_json(const TablesMergeResult& r) {
  Json j = Json::object();
  j["file"] = r.file;
  j["inputs"] = r.inputs;
  j["points_done"] = r.points_done;
  j["points_total"] = r.points_total;
  j["complete"] = r.complete;
  j["parameter_hash"] = r.parameter_hash;
  j["reduced_variants"] = r.reduced_variants;
  return j;
}

std::string tables_merge_text(const TablesMergeResult& r) {
  return fmt::format("{}: {}/{} points from {} tables{}", r.file, r.points_done, r.points_total, r.inputs,
                     r.complete ? (r.reduced_variants ? " (complete, with the reduced transient model of " +
                                                            std::to_string(r.reduced_variants) + " variants)\n"
                                                      : std::string(" (complete)\n"))
                                : std::string(" (still incomplete)\n"));
}

}  // namespace vasotone::commands
