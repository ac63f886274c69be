// The library side of `vasotone calibrate SPEC.toml [--json] [--out DIR]` (issue 15; docs/calibration.md):
// reads the spec and the data, runs calibrate (or evaluates at the start values), builds the JSON
// report, the text summary and the --config fragment; app/fe/calibrate_command.cpp binds the options and prints.
#include "offline/calibration/calibrate_command.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>

#include <fmt/format.h>

#include "common/atomic_file.h"
#include "common/config.h"
#include "common/errors.h"
#include "common/stopwatch.h"
#include "common/units.h"

namespace vasotone::offline {

namespace {

// --start NAME=VALUE: the start value of the free parameter NAME (its name in the spec).
void apply_starts(CalibrationSpec& spec, const std::vector<std::string>& starts) {
  for (const auto& a : starts) {
    const auto eq = a.find('=');
    if (eq == std::string::npos) throw InputError("--start " + a + ": expected NAME=VALUE");
    const std::string name = a.substr(0, eq), value = a.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(v)) throw InputError("--start " + a + ": expected a number");
    bool found = false;
    std::string known;
    for (auto& f : spec.parameters) {
      known += (known.empty() ? "" : ", ") + f.name;
      if (f.name != name) continue;
      if (v < f.lower || v > f.upper) throw InputError("--start " + a + ": outside [lower, upper] of '" + name + "'");
      f.start = v;
      found = true;
    }
    if (!found) throw InputError("--start " + a + ": no free parameter '" + name + "' (known: " + known + ")");
  }
}

// --evaluate: the model at the start values only, reported like a fit (no optimisation, no Hessian).
CalibrationResult evaluate_only(CalibrationProblem& pb) {
  const auto t0 = std::chrono::steady_clock::now();
  CalibrationResult r;
  r.start = r.global_best = r.best = pb.start();
  r.at_best = pb.evaluate(r.start);
  if (r.at_best.failed) throw SolverError("calibrate --evaluate: " + r.at_best.failure);
  r.start_objective = r.global_objective = r.at_best.objective;
  r.global_status = r.local_status = "not run (--evaluate)";
  r.identifiability.note = "not computed (--evaluate)";
  r.total_seconds = seconds_since(t0);
  return r;
}

// The RMS of objective J as the report gives it: in percent for relative residuals.
std::string rms_text(double J, bool relative) {
  return relative ? fmt::format("{:.3f} %", 100.0 * std::sqrt(J)) : fmt::format("{:.4g}", std::sqrt(J));
}

// The data's column unit: SI value / unit = column value.
double column(const CalibrationData& d, double si) { return si / d.value_unit; }

Json matrix_json(const Eigen::MatrixXd& m) {
  Json a = Json::array();
  for (int i = 0; i < m.rows(); ++i) {
    Json r = Json::array();
    for (int j = 0; j < m.cols(); ++j) r.push_back(m(i, j));
    a.push_back(r);
  }
  return a;
}

// The --config fragment: the spec's and the command line's fixed overrides, then the fitted keys.
std::string config_fragment(const CalibrationProblem& pb, const CalibrationResult& r,
                            const std::vector<std::string>& sets, const std::string& base_config) {
  std::map<std::string, std::map<std::string, std::string>> sections;
  auto put = [&](const std::string& key, const std::string& value) {
    const auto dot = key.find_last_of('.');
    if (dot == std::string::npos) return;
    sections[key.substr(0, dot)][key.substr(dot + 1)] = value;
  };
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos) continue;
    auto trim = [](std::string x) {
      x.erase(0, x.find_first_not_of(" \t"));
      x.erase(x.find_last_not_of(" \t") + 1);
      return x;
    };
    std::string v = trim(s.substr(eq + 1));
    const bool bare = v.find_first_not_of("0123456789+-.eE") != std::string::npos && v != "true" && v != "false" &&
                      v.front() != '"' && v.front() != '[';
    put(trim(s.substr(0, eq)), bare ? "\"" + v + "\"" : v);
  }
  for (const auto& [k, v] : pb.key_values(r.best)) put(k, fmt::format("{:.8g}", v));
  std::string t =
      "# vasotone calibrate " + pb.spec().path + ": best fit to " + pb.data().path + ", RMS " +
      fmt::format("{:.4g}", std::sqrt(r.at_best.objective) *
                                (pb.spec().residual == CalibrationResidual::Relative ? 100.0 : 1.0)) +
      (pb.spec().residual == CalibrationResidual::Relative ? " %" : " (absolute, relative to the data's RMS)") + ".\n";
  t += "# The spec's fixed overrides and the fitted keys; use with --config";
  t += base_config.empty() ? ".\n" : " (on top of the base config " + base_config + ": merge the two).\n";
  for (const auto& [sec, keys] : sections) {
    t += "\n[" + sec + "]\n";
    for (const auto& [k, v] : keys) t += k + " = " + v + "\n";
  }
  return t;
}

Json identifiability_json(const CalibrationProblem& pb, const Identifiability& id) {
  Json j = Json::object();
  j["available"] = id.available;
  j["note"] = id.note;
  j["evaluations"] = id.evaluations;
  j["seconds"] = id.seconds;
  Json names = Json::array();
  for (const auto& f : pb.spec().parameters) names.push_back((f.log_scale ? "ln " : "") + f.name);
  j["coordinates"] = names;
  if (!id.available) return j;
  j["hessian"] = matrix_json(id.hessian);
  Json ev = Json::array();
  for (int i = 0; i < id.eigenvalues.size(); ++i) ev.push_back(id.eigenvalues(i));
  j["eigenvalues"] = ev;
  j["eigenvectors"] = matrix_json(id.eigenvectors);
  j["condition_number"] = std::isfinite(id.condition) ? Json(id.condition) : Json();
  if (id.correlation.size() > 0) j["correlation"] = matrix_json(id.correlation);
  Json se = Json::array();
  for (double s : id.standard_error) se.push_back(s);
  j["standard_error"] = se;
  return j;
}

Json parameters_json(const CalibrationProblem& pb, const CalibrationResult& r) {
  Json a = Json::array();
  const auto& ps = pb.spec().parameters;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const auto& f = ps[i];
    Json j = Json::object();
    j["name"] = f.name;
    Json keys = Json::array();
    for (const auto& k : f.keys) keys.push_back(k);
    j["keys"] = keys;
    j["factor"] = f.factor;
    j["log"] = f.log_scale;
    j["lower"] = f.lower;
    j["upper"] = f.upper;
    j["start"] = r.start[i];
    j["global_best"] = r.global_best[i];
    j["value"] = r.best[i];
    const double x = pb.to_unit(static_cast<int>(i), r.best[i]);
    j["at_bound"] = x < 1e-3 ? Json("lower") : x > 1 - 1e-3 ? Json("upper") : Json();
    if (i < r.identifiability.standard_error.size()) j["standard_error"] = r.identifiability.standard_error[i];
    a.push_back(j);
  }
  return a;
}

Json result_json(const CalibrationProblem& pb, const CalibrationResult& r) {
  const auto& d = pb.data();
  const bool rel = pb.spec().residual == CalibrationResidual::Relative;
  const Parameters p = pb.parameters_at(r.best);
  Json j = Json::object();
  j["spec"] = pb.spec().path;
  j["data"] = d.path;
  j["observable"] = d.observable == Observable::Area ? "area" : "radius";
  j["residual"] = to_string(pb.spec().residual);
  j["parameters"] = parameters_json(pb, r);
  Json kv = Json::object();
  for (const auto& [k, v] : pb.key_values(r.best)) kv[k] = v;
  j["key_values"] = kv;
  j["objective"] = r.at_best.objective;
  j["start_objective"] = r.start_objective;
  j["global_objective"] = r.global_objective;
  if (!std::isnan(r.global_coarse_objective)) j["global_stage_objective"] = r.global_coarse_objective;
  j["rms"] = std::sqrt(r.at_best.objective);
  if (rel) j["rms_percent"] = 100.0 * std::sqrt(r.at_best.objective);
  Json curves = Json::array(), points = Json::array();
  std::size_t k = 0;
  for (std::size_t c = 0; c < d.curves.size(); ++c) {
    const auto& dc = d.curves[c];
    Json cj = Json::object();
    cj["id"] = dc.id;
    cj["lambda_a"] = pb.lambda_a(static_cast<int>(c), p);
    cj["points"] = static_cast<int>(dc.points.size());
    cj["rms"] = r.at_best.curve_rms[c];
    if (rel) cj["rms_percent"] = 100.0 * r.at_best.curve_rms[c];
    Json gp = Json::array(), gv = Json::array();
    for (std::size_t q = 0; q < r.at_best.grid_pressure[c].size(); ++q) {
      gp.push_back(r.at_best.grid_pressure[c][q] / units::mmHg);
      gv.push_back(column(d, r.at_best.grid_value[c][q]));
    }
    cj["sweep_pressure_mmHg"] = gp;
    cj["sweep_" + d.value_column] = gv;
    curves.push_back(cj);
    for (std::size_t q = 0; q < dc.points.size(); ++q, ++k) {
      Json pj = Json::object();
      pj["curve"] = dc.id;
      pj["line"] = dc.points[q].line;
      pj[d.pressure_column] = dc.points[q].pressure / d.pressure_unit;
      pj["pressure_mmHg"] = dc.points[q].pressure / units::mmHg;
      pj["data"] = column(d, dc.points[q].value);
      pj["model"] = column(d, r.at_best.model[c][q]);
      pj["residual"] = r.at_best.residual[k];
      pj["weight"] = dc.points[q].weight;
      points.push_back(pj);
    }
  }
  j["curves"] = curves;
  j["points"] = points;
  j["value_column"] = d.value_column;
  Json ev = Json::object();
  ev["global"] = r.global_evaluations;
  ev["local"] = r.local_evaluations;
  ev["hessian"] = r.identifiability.evaluations;
  ev["total"] = pb.evaluations() + (std::isnan(r.global_coarse_objective) ? 0 : r.global_evaluations);
  ev["failed"] = pb.failures();
  ev["cold_restarts"] = pb.cold_restarts();
  ev["warm_sweep_points"] = pb.warm_points();
  j["evaluations"] = ev;
  Json st = Json::object();
  st["global_algorithm"] = to_string(pb.spec().optimizer.global);
  st["global"] = r.global_status;
  st["local"] = r.local_status;
  st["seed"] = static_cast<int>(pb.spec().optimizer.seed);
  j["status"] = st;
  Json sec = Json::object();
  sec["global"] = r.global_seconds;
  sec["local"] = r.local_seconds;
  sec["hessian"] = r.identifiability.seconds;
  sec["total"] = r.total_seconds;
  j["seconds"] = sec;
  j["identifiability"] = identifiability_json(pb, r.identifiability);
  return j;
}

std::string human_summary(const CalibrationProblem& pb, const CalibrationResult& r) {
  const bool rel = pb.spec().residual == CalibrationResidual::Relative;
  auto rms = [rel](double J) { return rms_text(J, rel); };
  std::string h = fmt::format("calibrate {}: {} points in {} curves, {} free parameters\n", pb.spec().path,
                              pb.data().num_points(), pb.data().curves.size(), pb.dimension());
  h += fmt::format("  RMS {} (start {}, after the global stage {})\n", rms(r.at_best.objective), rms(r.start_objective),
                   rms(r.global_objective));
  const auto& id = r.identifiability;
  for (std::size_t i = 0; i < r.best.size(); ++i) {
    const auto& f = pb.spec().parameters[i];
    h += fmt::format("  {}{} = {:.6g}  [{:.6g}, {:.6g}], start {:.6g}", f.name, f.factor ? " (factor)" : "", r.best[i],
                     f.lower, f.upper, r.start[i]);
    if (i < id.standard_error.size())
      h += fmt::format(", 1-sigma {:.2g}{}", 100.0 * id.standard_error[i], f.log_scale ? " %" : " (scaled)");
    h += "\n";
  }
  const Parameters p = pb.parameters_at(r.best);
  for (std::size_t c = 0; c < pb.data().curves.size(); ++c)
    h += fmt::format("  curve {} (lambda_a {:.4g}): RMS {}\n", pb.data().curves[c].id,
                     pb.lambda_a(static_cast<int>(c), p), rms(r.at_best.curve_rms[c] * r.at_best.curve_rms[c]));
  if (id.available) {
    h += "  Hessian condition number " +
         (std::isfinite(id.condition) ? fmt::format("{:.3g}", id.condition) : std::string("inf"));
    if (id.correlation.size() > 0) {
      double worst = 0.0;
      for (int i = 0; i < id.correlation.rows(); ++i)
        for (int jj = 0; jj < i; ++jj) worst = std::max(worst, std::abs(id.correlation(i, jj)));
      h += fmt::format(", largest |correlation| {:.3f}", worst);
    }
    h += "\n";
  } else {
    h += "  identifiability " + id.note + "\n";
  }
  h += fmt::format("  evaluations: {} global ({}), {} local ({}), {} Hessian; {} failed; {:.1f} s\n",
                   r.global_evaluations, r.global_status, r.local_evaluations, r.local_status, id.evaluations,
                   pb.failures(), r.total_seconds);
  return h;
}

// A progress line at most every 5 s of a stage, and at its end (calibrate: STAGE k/n, ...).
ProgressCallback progress_lines(const CalibrateOptions& co, bool relative) {
  auto last = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now() -
                                                                        std::chrono::hours(1));
  auto stage = std::make_shared<std::string>();
  return [co_progress = co.progress, relative, last, stage](const ProgressInfo& pi) {
    if (!co_progress) return;
    const auto now = std::chrono::steady_clock::now();
    const bool end = pi.stage_evaluation == pi.stage_budget;
    if (pi.stage == *stage && !end && now - *last < std::chrono::seconds(5)) return;
    *last = now;
    *stage = pi.stage;
    co_progress(fmt::format("calibrate: {} {}/{}, {} evaluations, best RMS {} (last {}), {:.0f} s, ETA <= {:.0f} s",
                            pi.stage, pi.stage_evaluation, pi.stage_budget, pi.evaluation,
                            rms_text(pi.best_objective, relative), rms_text(pi.last_objective, relative), pi.elapsed,
                            pi.eta));
  };
}

// Refused up front without --allow-long (the `local chem` pattern): a fit estimated at over an hour. Evaluations:
// the spec's budgets (0: 20 (n + 1) global, 30 (n + 1) local) and 2 n^2 for the Hessian, or 1 with --evaluate; each
// solves every curve, ~1 s per curve on one thread (docs/calibration.md section 7: 4 curves, 2 threads, 1.6-2.6 s).
void check_fit_size(const CalibrateOptions& co, const CalibrationSpec& spec, const CalibrationData& data) {
  const double n = static_cast<double>(spec.parameters.size()), curves = static_cast<double>(data.curves.size());
  const double g = spec.optimizer.global_evaluations > 0 ? spec.optimizer.global_evaluations : 20 * (n + 1);
  const double l = spec.optimizer.local_evaluations > 0 ? spec.optimizer.local_evaluations : 30 * (n + 1);
  const double evaluations = co.evaluate ? 1 : g + l + 2 * n * n;
  const double threads = std::max(1, std::min(spec.optimizer.threads, static_cast<int>(curves)));
  const double seconds = evaluations * std::ceil(curves / threads) * 1.0;
  if (seconds > 3600 && !co.allow_long)
    throw InputError(
        fmt::format("calibrate: {:.0f} curves ({} points), about {:.0f} evaluations: estimated {:.3g} h on "
                    "{:.0f} thread(s); give --allow-long to run it anyway",
                    curves, data.num_points(), evaluations, seconds / 3600, threads));
}

}  // namespace

CalibrateResult run_calibrate(const CalibrateOptions& co) {
  CalibrationSpec spec = read_calibration_spec(co.spec);
  apply_starts(spec, co.starts);
  const CalibrationData data = read_calibration_csv(spec.data_path);
  check_fit_size(co, spec, data);
  std::vector<std::string> sets = spec.sets;
  sets.insert(sets.end(), co.input.sets.begin(), co.input.sets.end());
  const std::string config = co.input.config.empty() ? spec.config_path : co.input.config;
  const Parameters base = load_parameters(config, sets);
  refuse_segment_arteries(base, "calibrate");
  // The folder before the fit: created, writable, locked against any other vasotone into it.
  std::unique_ptr<OutputDirectory> out;
  if (!co.out_dir.empty()) out = std::make_unique<OutputDirectory>(co.out_dir, "calibrate");
  CalibrateResult res;
  res.problem = std::make_shared<CalibrationProblem>(base, spec, data);
  CalibrationProblem& pb = *res.problem;
  res.result = co.evaluate ? evaluate_only(pb)
                           : calibrate(pb, progress_lines(co, spec.residual == CalibrationResidual::Relative));
  res.json = result_json(pb, res.result);
  res.fragment = config_fragment(pb, res.result, sets, config);
  res.json["config_fragment"] = res.fragment;
  res.out_dir = co.out_dir;
  if (!co.out_dir.empty()) write_calibration_files(co.out_dir, pb, res.result, res.json, res.fragment);
  return res;
}

Json calibrate_json(const CalibrateResult& r) { return r.json; }

std::string calibrate_text(const CalibrateResult& r) {
  return human_summary(*r.problem, r.result) + (r.out_dir.empty() ? "" : "  files in " + r.out_dir + "\n");
}

}  // namespace vasotone::offline
