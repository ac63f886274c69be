// `vasotone tables build|info|query|merge` (issue 5): local-model tables in HDF5 (docs/tables.md).
//   build GRID.toml --out FILE.h5 [--shard K/N] [--fresh]    (FE builds only; also under mpirun -np N)
//   info FILE [--json]
//   query FILE --no-ratio N [--pathology P] [--mean-pressure-mmHg P] [--fallback full|error]
//   merge OUT.h5 IN1.h5 IN2.h5 ...
// build and train run the FE model: app/fe/tables_build_command.cpp.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <functional>
#include <sstream>

#include "common/config.h"
#include "common/errors.h"
#include "common/table_io.h"
#include "common/units.h"
#include "app/commands.h"
#include "runtime/local_model.h"
#include "runtime/reduced_transient_data.h"

namespace vasotone::cli {

namespace {

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

Json mmHg_list(const std::vector<double>& pa) {
  Json a = Json::array();
  for (double x : pa) a.push_back(x / units::mmHg);
  return a;
}

void register_info(CLI::App* tables) {
  auto* sub = tables->add_subcommand("info", "axes, ranges, points, parameter hash and completeness of a table");
  static CommonOptions o;
  static std::string file;
  add_common_options(sub, o);
  sub->add_option("FILE", file, "table (HDF5)")->required();
  sub->callback([] {
    const table::TableData t = table::read_table(file, false);
    const Parameters p = o.load();
    const std::string run_hash = table::parameter_hash(p);
    double rms_max = 0, p_max = 0;
    for (std::size_t i = 0; i < t.points.size(); ++i)
      if (t.done[i]) {
        rms_max = std::max(rms_max, t.points[i].fit_rms);
        if (!t.points[i].sweep_pressure.empty()) p_max = std::max(p_max, t.points[i].sweep_pressure.back());
      }
    Json j = Json::object();
    j["file"] = file;
    j["schema_version"] = t.schema_version;
    j["vasotone_version"] = t.vasotone_version;
    j["build_time"] = t.build_time;
    j["parameter_hash"] = t.parameter_hash;
    j["parameters_match"] = run_hash == t.parameter_hash;
    j["run_parameter_hash"] = run_hash;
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
    sweep["max_pressure_mmHg"] = p_max / units::mmHg;
    j["sweep"] = sweep;
    j["fit_rms_max_cm2"] = rms_max / units::cm2;
    int transient = 0;
    for (std::size_t i = 0; i < t.points.size(); ++i) transient += t.done[i] && t.points[i].has_transient;
    j["transient_fits"] = transient;
    j["build_seconds"] = t.build_seconds;
    // The reduced transient model (docs/tables.md section 7.1), when the table has one.
    const std::vector<ReducedVariant> reduced = read_reduced(file);
    Json red = Json::array();
    std::string reduced_text = reduced.empty() ? "none (transients of regulated walls: lag model, section 7)" : "";
    for (const ReducedVariant& r : reduced) {
      Json x = Json::object();
      x["variant"] = t.grid.variants[static_cast<std::size_t>(r.variant)].name();
      x["chemistry_modes"] = r.basis.r_u() + r.basis.r_v();
      x["map_modes"] = r.map.num_modes();
      x["map_fields"] = static_cast<int>(r.map.centers.rows());
      x["training_steps"] = r.training_steps;
      red.push_back(x);
      reduced_text += (reduced_text.empty() ? "" : "; ") + t.grid.variants[static_cast<std::size_t>(r.variant)].name() +
                      " (" + std::to_string(r.basis.r_u()) + " + " + std::to_string(r.basis.r_v()) + " chemistry modes, map " +
                      std::to_string(r.map.num_modes()) + " modes on " + std::to_string(r.map.centers.rows()) + " fields)";
    }
    j["reduced"] = red;

    std::ostringstream h;
    h << file << ": vasotone table, schema " << t.schema_version << ", built " << t.build_time << " by vasotone "
      << t.vasotone_version << "\n";
    h << "  points     " << t.points_done() << "/" << t.grid.num_points()
      << (t.complete() ? " (complete)" : " (INCOMPLETE" + (t.shard.empty() ? std::string() : ", shard " + t.shard) + ")")
      << "\n";
    h << "  N          " << t.grid.no_ratio.size() << " values in [" << t.grid.no_ratio.front() << ", "
      << t.grid.no_ratio.back() << "]\n";
    h << "  p_mean     " << t.grid.mean_pressure.size() << " values in [" << t.grid.mean_pressure.front() / units::mmHg
      << ", " << t.grid.mean_pressure.back() / units::mmHg << "] mmHg\n";
    h << "  variants  ";
    for (const auto& v : t.grid.variants) h << " " << v.name();
    h << "\n  mesh       " << t.mesh.num_nodes() << " nodes, " << t.mesh.num_elements() << " elements\n";
    h << "  sweep      " << t.n_sweep << " points, 0.." << p_max / units::mmHg << " mmHg; max fit rms "
      << fmt("%.3g", rms_max / units::cm2) << " cm^2\n";
    h << "  transient  " << transient << " step-response fits\n";
    h << "  reduced    " << reduced_text << "\n";
    h << "  hash       " << t.parameter_hash
      << (run_hash == t.parameter_hash ? " (matches the current parameters)"
                                       : " (DIFFERS from the current parameters: " + run_hash + ")")
      << "\n";
    emit(o, j, h.str());
  });
}

void register_query(CLI::App* tables) {
  auto* sub = tables->add_subcommand("query", "the interpolated Eq. 27 surrogate and media means at one point");
  static CommonOptions o;
  static std::string file, pathology = "healthy", fallback = "full";
  static double N = 1.0, p_mmHg = 100.0;
  static std::vector<double> pressures_mmHg;
  add_common_options(sub, o);
  sub->add_option("FILE", file, "table (HDF5)")->required();
  sub->add_option("--pressures-mmHg", pressures_mmHg,
                  "pressures at which to evaluate the runtime lumen law (comma-separated; default: the sweep pressures)")
      ->delimiter(',');
  sub->add_option("--no-ratio", N, "endothelial NO ratio N = C_NO,e / C_NO^b")->required();
  sub->add_option("--pathology", pathology, "healthy | calcified")->check(CLI::IsMember({"healthy", "calcified"}));
  sub->add_option("--mean-pressure-mmHg", p_mmHg, "cycle-mean segment pressure (default 100 mmHg)");
  sub->add_option("--fallback", fallback, "when the table cannot answer: full (solve with the FE model) or error")
      ->check(CLI::IsMember({"full", "error"}));
  sub->callback([] {
    const Parameters p = o.load();
    std::vector<std::string> notes;
    LocalModelOptions lo;
    lo.table_path = file;
    lo.fallback = fallback == "error" ? Fallback::Error : Fallback::Full;
    lo.full_factory = full_model_factory();
    lo.notify = [&](const std::string& s) {
      notes.push_back(s);
      note(o, "vasotone: note: " + s);
    };
    if (!(N >= 0) || !std::isfinite(N)) throw InputError("--no-ratio must be a finite number >= 0");
    if (!(p_mmHg >= 0) || !std::isfinite(p_mmHg)) throw InputError("--mean-pressure-mmHg must be >= 0");
    auto model = make_table_local_model(p, lo);
    const LocalQuery q{N, p_mmHg * units::mmHg, parse_pathology(pathology)};
    const LocalResponse r = model->steady(q);
    Json j = Json::object();
    j["source"] = local_source_name(r.source);
    j["table"] = file;
    j["no_ratio"] = N;
    j["mean_pressure_mmHg"] = p_mmHg;
    j["pathology"] = pathology;
    j["regulation"] = p.tone.regulation;
    Json fit = Json::object();
    fit["a_cm2"] = r.surrogate.a / units::cm2;
    fit["b"] = r.surrogate.b;
    fit["c_mmHg"] = r.surrogate.c / units::mmHg;
    fit["d_cm2"] = r.surrogate.d / units::cm2;
    j["fit"] = fit;
    Json pr = Json::array(), ar = Json::array();
    std::ostringstream h;
    h << "source " << local_source_name(r.source) << " (" << model->describe() << ")\n";
    h << "Eq. 27: a = " << fmt("%.6g", r.surrogate.a / units::cm2) << " cm^2, b = " << fmt("%.6g", r.surrogate.b)
      << ", c = " << fmt("%.6g", r.surrogate.c / units::mmHg) << " mmHg, d = " << fmt("%.6g", r.surrogate.d / units::cm2)
      << " cm^2\n  p [mmHg]   A [cm^2]\n";
    std::vector<double> at;
    for (double x : pressures_mmHg) {
      if (!std::isfinite(x) || x < 0) throw InputError("--pressures-mmHg: every pressure must be a finite number >= 0, got " + fmt("%g", x));
      at.push_back(x * units::mmHg);
    }
    if (at.empty())
      for (int k = 0; k <= p.sweep.steps; ++k) at.push_back(p.sweep.pressure(k));
    Json law = Json::object();
    law["law"] = r.surrogate.law_name();
    Json range = Json::array();
    range.push_back(Json(r.surrogate.p_lo / units::mmHg));
    range.push_back(Json(r.surrogate.p_hi / units::mmHg));
    law["range_mmHg"] = range;
    j["surrogate"] = law;
    for (double pk : at) {
      if (pk > r.surrogate.p_hi * (1 + 1e-12)) {
        notes.push_back(fmt("%g", pk / units::mmHg) + " mmHg is above the law's range (" +
                        fmt("%g", r.surrogate.p_hi / units::mmHg) + " mmHg): extrapolated");
        note(o, "vasotone: note: " + notes.back());
      }
      pr.push_back(pk / units::mmHg);
      ar.push_back(r.surrogate.area(pk) / units::cm2);
      h << fmt("%10.2f", pk / units::mmHg) << fmt("%11.5f", r.surrogate.area(pk) / units::cm2) << "\n";
    }
    j["pressure_mmHg"] = pr;
    j["area_cm2"] = ar;
    j["no_media_mean_ratio"] = r.no_media_mean;
    j["ros_media_mean_ratio"] = r.ros_media_mean;
    j["lambda_a_media_mean"] = r.lambda_a_media_mean;
    j["unloaded_radius_mm"] = r.unloaded_radius / units::mm;
    j["fit_rms_cm2"] = r.fit_rms / units::cm2;
    j["sweep_max_pressure_mmHg"] = r.max_pressure / units::mmHg;
    Json nj = Json::array();
    for (const auto& s : notes) nj.push_back(s);
    j["notes"] = nj;
    h << "media means: NO " << fmt("%.6f", r.no_media_mean) << ", ROS " << fmt("%.6f", r.ros_media_mean)
      << ", lambda_a " << fmt("%.6f", r.lambda_a_media_mean) << "; unloaded radius "
      << fmt("%.5f", r.unloaded_radius / units::mm) << " mm\n";
    emit(o, j, h.str());
  });
}

void register_merge(CLI::App* tables) {
  auto* sub = tables->add_subcommand("merge", "join shard tables of one build (--shard K/N) into one table");
  static CommonOptions o;
  static std::string out;
  static std::vector<std::string> inputs;
  add_common_options(sub, o);
  sub->add_option("OUT", out, "merged table (written as OUT.partial, then renamed)")->required();
  sub->add_option("INPUTS", inputs, "shard tables")->required()->expected(1, -1);
  sub->callback([] {
    // Without the FE code the coefficient lines cannot be refined (they need fit_surrogate): say so.
    std::function<void(table::TableData&)> finish = fe_extensions().finish_merged_table;
    if (!finish)
      finish = [](table::TableData&) {
        throw InputError("tables merge: this vasotone has no FE code to finish the table (surrogate lines); "
                         "merge with an FE build");
      };
    const table::TableData m = table::merge_tables(out, inputs, finish);
    Json j = Json::object();
    j["file"] = out;
    j["inputs"] = static_cast<int>(inputs.size());
    j["points_done"] = m.points_done();
    j["points_total"] = m.grid.num_points();
    j["complete"] = m.complete();
    j["parameter_hash"] = m.parameter_hash;
    emit(o, j,
         out + ": " + std::to_string(m.points_done()) + "/" + std::to_string(m.grid.num_points()) + " points from " +
             std::to_string(inputs.size()) + " tables" + (m.complete() ? " (complete)\n" : " (still incomplete)\n"));
  });
}

}  // namespace

void register_tables(CLI::App& app) {
  auto* tables = app.add_subcommand("tables", "local-model tables: build, info, query, merge (docs/tables.md)");
  tables->require_subcommand(1);
  for (const auto& add : fe_extensions().tables_commands) add(tables);  // build, train (FE builds)
  register_info(tables);
  register_query(tables);
  register_merge(tables);
}

}  // namespace vasotone::cli
