// `vasotone check consistency [--table FILE] [--scenario FILE ...] [--points K] [--seed S] [--json]` (issue 7): runs
// each scenario on the table path and on the full FE path (the scenario runner with the two LocalModel
// implementations, as `vasotone run` and `vasotone run --full` do), compares the runs (runtime/consistency.h) and,
// with --points, the table against full FE solves at random off-grid points. Exit 0 when every comparison passes, 1
// otherwise, 2 when it refuses (a table built with other parameters, an unreadable or incomplete table, bad input). FE
// builds only, like the local commands.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include "common/config.h"
#include "common/errors.h"
#include "common/table_io.h"
#include "common/units.h"
#include "app/commands.h"
#include "runtime/consistency.h"
#include "runtime/local_model.h"
#include "runtime/network.h"
#include "runtime/scenario_runner.h"

namespace vasotone::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}
std::string percent(double x) { return std::isfinite(x) ? fmt("%.3f %%", 100 * x) : std::string("inf"); }
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The shipped scenarios: pipelines/scenarios/*.toml of the source tree, found like the default table (up to four
// levels above the executable, then the working directory).
std::vector<std::string> default_scenarios() {
  std::vector<std::string> dirs;
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n > 0) {
    fs::path up = fs::path(std::string(buf, static_cast<std::size_t>(n))).parent_path();
    for (int level = 0; level < 4 && !up.empty(); ++level, up = up.parent_path())
      dirs.push_back((up / "pipelines/scenarios").string());
  }
  dirs.push_back("pipelines/scenarios");
  for (const auto& d : dirs) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) continue;
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(d, ec))
      if (e.path().extension() == ".toml") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    for (auto& f : files) {  // relative to the working directory when below it (shorter reports)
      const fs::path r = fs::path(f).lexically_relative(fs::current_path(ec));
      if (!ec && !r.empty() && *r.begin() != "..") f = r.string();
    }
    if (!files.empty()) return files;
  }
  throw InputError("check consistency: no --scenario given and no pipelines/scenarios/*.toml found");
}

// The reason a table is not used for parameters p, "" if it is (the table model's own note).
std::string hash_refusal(const Parameters& p, const std::string& path, const table::TableData& t) {
  if (table::parameter_hash(p) == t.parameter_hash) return "";
  std::string reason;
  LocalModelOptions lo;
  lo.table_path = path;
  lo.fallback = Fallback::Full;
  lo.full_factory = [](const Parameters&) -> std::unique_ptr<LocalModel> { return nullptr; };  // never called here
  lo.notify = [&](const std::string& s) {
    if (reason.empty()) reason = s;
  };
  make_table_local_model(p, lo);
  const auto cut = reason.find(": using the full FE model");
  if (cut != std::string::npos) reason.resize(cut);
  if (reason.empty()) reason = "table " + path + " was built with other parameters (hash " + t.parameter_hash + ")";
  return reason;
}

Json quantity_json(const consistency::QuantityResult& q) {
  Json j = Json::object();
  j["key"] = q.key;
  j["segment"] = q.segment;
  j["kind"] = q.kind;
  j["max_relative_difference"] = q.max_rel;
  j["threshold"] = q.threshold;
  j["pass"] = q.pass;
  j["at_t_min"] = q.at_t_min;
  if (q.kind == "waveform") j["at_t_s"] = q.at_t_s;
  j["table_value"] = q.table_value;
  j["full_value"] = q.full_value;
  return j;
}

struct ScenarioReport {
  std::string file;
  consistency::RunComparison cmp;
  std::size_t steps = 0;
  double seconds_table = 0, seconds_full = 0;
  int iterations_table = 0, iterations_full = 0;
  int table_steps_on_full = 0;     // slow steps in which the table path handed a segment to the full model
  std::vector<std::string> notes;  // the table path's fallback notes
};

struct PointReport {
  consistency::PointQuery q;
  std::string variant;
  consistency::PointResult r;
  LocalResponse table, full;
};

std::string scenario_table(const ScenarioReport& s, bool markdown) {
  std::ostringstream h;
  const auto& c = s.cmp;
  if (markdown) {
    h << "| quantity | segment | kind | max rel. difference | threshold | pass | at t [min] | table | full |\n";
    h << "|---|---|---|---|---|---|---|---|---|\n";
  } else {
    char line[200];
    std::snprintf(line, sizeof line, "  %-22s %-10s %-8s %12s %10s  %-4s %9s %13s %13s\n", "quantity", "segment",
                  "kind", "max rel diff", "threshold", "", "at t[min]", "table", "full");
    h << line;
  }
  for (const auto& q : c.quantities) {
    if (markdown) {
      h << "| " << q.key << " | " << q.segment << " | " << q.kind << " | " << percent(q.max_rel) << " | "
        << percent(q.threshold) << " | " << (q.pass ? "pass" : "**FAIL**") << " | " << fmt("%.1f", q.at_t_min)
        << (q.kind == "waveform" ? " (t_s " + fmt("%.3f", q.at_t_s) + ")" : std::string()) << " | "
        << fmt("%.6g", q.table_value) << " | " << fmt("%.6g", q.full_value) << " |\n";
    } else {
      char line[240];
      std::snprintf(line, sizeof line, "  %-22s %-10s %-8s %12s %10s  %-4s %9.1f %13.6g %13.6g\n", q.key.c_str(),
                    q.segment.c_str(), q.kind.c_str(), percent(q.max_rel).c_str(), percent(q.threshold).c_str(),
                    q.pass ? "pass" : "FAIL", q.at_t_min, q.table_value, q.full_value);
      h << line;
    }
  }
  return h.str();
}

constexpr int kMaxPointChecks = 2000;  // full FE solves (~2 s each) of one run without --allow-long

struct ConsistencyOptions {
  CommonOptions common;
  std::string table_file, fallback = "full";
  std::vector<std::string> scenarios;
  int points = 0;
  std::uint64_t seed = 1;
  bool markdown = false, points_only = false, allow_long = false;
};

// The table of a check, as the report names it.
struct CheckedTable {
  std::string path, sha;
  table::TableData t;
};

// Refusals before anything runs: options that check nothing, runs far too long, an incomplete table.
CheckedTable checked_table(const ConsistencyOptions& co, const LocalModelFactory& full_factory) {
  if (!co.common.config.empty()) throw InputError("check consistency: give scenarios with --scenario, not --config");
  if (!full_factory) throw InputError("check consistency: this vasotone was built without the FE model");
  if (co.points_only && co.points == 0)
    throw InputError("check consistency: --points-only with --points 0 would check nothing (give --points N)");
  if (co.points > kMaxPointChecks && !co.allow_long)
    throw InputError("check consistency: --points " + std::to_string(co.points) + " means as many full FE solves, about " +
                     std::to_string(co.points / 1800) + " CPU hours at ~2 s each (more than " +
                     std::to_string(kMaxPointChecks) + " points): give --allow-long to run it anyway");
  CheckedTable c;
  c.path = co.table_file.empty() ? default_table_path() : co.table_file;
  c.t = table::read_table(c.path, false);  // InputError naming the file if unusable
  if (!c.t.complete())
    throw InputError("check consistency: table " + c.path + " is incomplete (" + std::to_string(c.t.points_done()) +
                     " of " + std::to_string(c.t.grid.num_points()) + " points)");
  c.sha = consistency::sha256_file(c.path);
  return c;
}

// One scenario on the table path and on the full FE path, compared.
ScenarioReport check_scenario(const ConsistencyOptions& co, const CheckedTable& ct, const LocalModelFactory& full_factory,
                              const std::string& file, const Parameters& p, const std::string& tag) {
  const bool verbose = std::getenv("VASOTONE_VERBOSE") != nullptr;
  const Network net(p);
  ScenarioReport rep;
  rep.file = file;
  LocalModelOptions lo;
  lo.table_path = ct.path;
  lo.fallback = co.fallback == "error" ? Fallback::Error : Fallback::Full;
  lo.full_factory = full_factory;
  lo.notify = [&rep](const std::string& s) {
    rep.notes.push_back(s);
    std::cerr << "vasotone: note: " << s << std::endl;
  };
  auto progress = [verbose](const std::string& line) {
    if (verbose) std::cerr << "  " << line << std::endl;
  };
  std::cerr << tag << ": table path..." << std::endl;
  auto t0 = Clock::now();
  const ScenarioResult rt = run_scenario(
      p, [&] { return make_table_local_model(p, lo); }, progress);
  rep.seconds_table = seconds_since(t0);
  std::cerr << tag << ": table path " << fmt("%.1f", rep.seconds_table) << " s, " << rt.steps.size()
            << " slow steps; full FE path..." << std::endl;
  t0 = Clock::now();
  const ScenarioResult rf = run_scenario(
      p, [&] { return full_factory(p); }, progress);
  rep.seconds_full = seconds_since(t0);
  for (const auto& s : rt.steps) {
    rep.iterations_table += s.iterations;
    bool on_full = false;  // any active segment's local model
    for (const auto& seg : s.segments) on_full = on_full || seg.local_source == LocalSource::Full;
    if (on_full) ++rep.table_steps_on_full;
  }
  for (const auto& s : rf.steps) rep.iterations_full += s.iterations;
  rep.steps = rf.steps.size();
  rep.cmp = consistency::compare_runs(consistency::record_run(rt, net), consistency::record_run(rf, net));
  std::string verdict = rep.cmp.pass ? "pass" : "FAIL";
  if (!rep.cmp.failure.empty()) verdict += " (" + rep.cmp.failure + ")";
  if (const auto* w = rep.cmp.worst())
    verdict += "; worst " + w->key + " " + percent(w->max_rel) + " (threshold " + percent(w->threshold) + ")";
  std::cerr << tag << ": full path " << fmt("%.1f", rep.seconds_full) << " s; " << verdict << std::endl;
  return rep;
}

// Point checks: the table against full FE solves at random off-grid (N, p_mean, variant).
std::vector<PointReport> check_points(const ConsistencyOptions& co, const CheckedTable& ct,
                                      const LocalModelFactory& full_factory, const Parameters& p0,
                                      const consistency::PointThresholds& pth) {
  std::vector<PointReport> prs;
  const table::TableData& t = ct.t;
  const auto queries = consistency::draw_points(t.grid.no_ratio, t.grid.mean_pressure,
                                                static_cast<int>(t.grid.variants.size()), co.points, co.seed);
  std::vector<double> pressures;
  for (int k = 0; k <= p0.sweep.steps; ++k) pressures.push_back(p0.sweep.pressure(k));
  std::map<bool, std::pair<std::unique_ptr<LocalModel>,
                           std::unique_ptr<LocalModel>>> models;  // by regulation
  std::map<bool, Parameters> pv;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const auto& q = queries[i];
    const table::Variant& var = t.grid.variants[q.variant];
    if (!models.count(var.regulation)) {
      Parameters p = p0;
      p.tone.regulation = var.regulation;
      pv[var.regulation] = p;
      LocalModelOptions lo;
      lo.table_path = ct.path;
      lo.fallback = Fallback::Error;  // a point check never answers from the full model on the table side
      models[var.regulation] = {make_table_local_model(pv[var.regulation], lo), full_factory(pv[var.regulation])};
    }
    auto& m = models[var.regulation];
    const LocalQuery lq{q.no_ratio, q.mean_pressure, parse_pathology(var.pathology)};
    PointReport pr;
    pr.q = q;
    pr.variant = var.name();
    pr.table = m.first->steady(lq);
    pr.full = m.second->steady(lq);
    pr.r = consistency::compare_point(pr.table, pr.full, pressures, pth);
    std::cerr << "check consistency: point " << i + 1 << "/" << queries.size() << " " << pr.variant
              << " N = " << fmt("%.5f", q.no_ratio) << ", p_mean = " << fmt("%.2f", q.mean_pressure / units::mmHg)
              << " mmHg: A(p) " << percent(pr.r.area_max_rel) << ", unloaded radius "
              << percent(pr.r.unloaded_radius_rel) << ", NO mean " << percent(pr.r.no_rel) << ": "
              << (pr.r.pass ? "pass" : "FAIL") << std::endl;
    prs.push_back(std::move(pr));
  }
  return prs;
}

// What a consistency check found, for the formatters.
struct ConsistencyResult {
  const ConsistencyOptions& co;
  const CheckedTable& ct;
  std::vector<ScenarioReport> reports;
  std::vector<PointReport> prs;
  consistency::PointThresholds pth;
  consistency::PointResult worst;  // the largest differences over the points
  bool points_pass = true, all_pass = true;
};

consistency::PointResult worst_over(const std::vector<PointReport>& prs) {
  consistency::PointResult worst;
  for (const auto& pr : prs) {
    worst.area_max_rel = std::max(worst.area_max_rel, pr.r.area_max_rel);
    worst.unloaded_radius_rel = std::max(worst.unloaded_radius_rel, pr.r.unloaded_radius_rel);
    worst.no_rel = std::max(worst.no_rel, pr.r.no_rel);
    worst.ros_rel = std::max(worst.ros_rel, pr.r.ros_rel);
    worst.lambda_rel = std::max(worst.lambda_rel, pr.r.lambda_rel);
    worst.a_rel = std::max(worst.a_rel, pr.r.a_rel);
    worst.s_rel = std::max(worst.s_rel, pr.r.s_rel);
    worst.d_rel = std::max(worst.d_rel, pr.r.d_rel);
  }
  return worst;
}

Json scenario_json(const ScenarioReport& r) {
  Json e = Json::object();
  e["scenario"] = r.cmp.scenario;
  e["file"] = r.file;
  e["steady"] = r.cmp.steady;
  e["slow_steps"] = r.steps;
  e["pass"] = r.cmp.pass;
  e["failure"] = r.cmp.failure;
  e["seconds_table"] = r.seconds_table;
  e["seconds_full"] = r.seconds_full;
  e["iterations_table"] = r.iterations_table;
  e["iterations_full"] = r.iterations_full;
  e["table_steps_on_full"] = r.table_steps_on_full;
  Json notes = Json::array();
  for (const auto& n : r.notes) notes.push_back(n);
  e["table_notes"] = notes;
  Json qs = Json::array();
  for (const auto& q : r.cmp.quantities) qs.push_back(quantity_json(q));
  e["quantities"] = qs;
  return e;
}

Json point_json(const PointReport& pr) {
  Json e = Json::object();
  e["variant"] = pr.variant;
  e["no_ratio"] = pr.q.no_ratio;
  e["mean_pressure_mmHg"] = pr.q.mean_pressure / units::mmHg;
  e["source_table"] = local_source_name(pr.table.source);
  e["area_max_relative_difference"] = pr.r.area_max_rel;
  e["area_at_pressure_mmHg"] = pr.r.area_at_p / units::mmHg;
  e["unloaded_radius_relative_difference"] = pr.r.unloaded_radius_rel;
  e["no_media_mean_relative_difference"] = pr.r.no_rel;
  e["ros_media_mean_relative_difference"] = pr.r.ros_rel;
  e["lambda_a_media_mean_relative_difference"] = pr.r.lambda_rel;
  Json cf = Json::object();
  cf["a_relative_difference"] = pr.r.a_rel;
  cf["b_absolute_difference"] = pr.r.b_abs;
  cf["c_relative_difference"] = pr.r.c_rel;
  cf["slope_b_over_c_relative_difference"] = pr.r.s_rel;
  cf["d_relative_difference"] = pr.r.d_rel;
  e["coefficients"] = cf;
  e["pass"] = pr.r.pass;
  return e;
}

Json points_json(const ConsistencyResult& R) {
  Json pj = Json::object();
  pj["count"] = R.co.points;
  pj["seed"] = static_cast<double>(R.co.seed);
  pj["pass"] = R.points_pass;
  Json pt = Json::object();
  pt["area"] = R.pth.area;
  pt["unloaded_radius"] = R.pth.unloaded_radius;
  pt["media_mean"] = R.pth.media_mean;
  pj["thresholds"] = pt;
  Json plist = Json::array();
  for (const auto& pr : R.prs) plist.push_back(point_json(pr));
  pj["results"] = plist;
  const consistency::PointResult& worst = R.worst;
  Json pm = Json::object();
  pm["area"] = worst.area_max_rel;
  pm["unloaded_radius"] = worst.unloaded_radius_rel;
  pm["no_media_mean"] = worst.no_rel;
  pm["ros_media_mean"] = worst.ros_rel;
  pm["lambda_a_media_mean"] = worst.lambda_rel;
  pm["a"] = worst.a_rel;
  pm["slope_b_over_c"] = worst.s_rel;
  pm["d"] = worst.d_rel;
  pj["max"] = pm;
  return pj;
}

Json consistency_json(const ConsistencyResult& R) {
  const table::TableData& t = R.ct.t;
  Json j = Json::object();
  j["pass"] = R.all_pass;
  Json tj = Json::object();
  tj["path"] = R.ct.path;
  tj["sha256"] = R.ct.sha;
  tj["parameter_hash"] = t.parameter_hash;
  tj["build_time"] = t.build_time;
  tj["vasotone_version"] = t.vasotone_version;
  tj["points"] = t.grid.num_points();
  j["table"] = tj;
  Json th = Json::object();
  for (const auto* list : {&consistency::slow_quantities(), &consistency::waveform_quantities()})
    for (const auto& q : *list) {
      Json e = Json::object();
      e["threshold"] = q.threshold;
      e["steady_threshold"] = q.steady_threshold;
      e["group"] = q.group;
      th[q.key] = e;
    }
  j["thresholds"] = th;
  Json sj = Json::array();
  for (const auto& r : R.reports) sj.push_back(scenario_json(r));
  j["scenarios"] = sj;
  j["points"] = points_json(R);
  return j;
}

// The scenarios part of the text or Markdown report.
void scenarios_text(const ConsistencyResult& R, std::ostringstream& h) {
  const bool markdown = R.co.markdown;
  if (markdown && !R.reports.empty()) {
    h << "| scenario | slow steps | result | worst quantity (max rel. difference / threshold) | table path [s] | "
         "full path [s] | coupling iterations table / full | table path: steps on the full model |\n"
         "|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : R.reports) {
      const auto* w = r.cmp.worst();
      h << "| " << r.cmp.scenario << " | " << r.steps << " | " << (r.cmp.pass ? "pass" : "**FAIL**") << " | "
        << (w ? w->key + " " + percent(w->max_rel) + " / " + percent(w->threshold) : r.cmp.failure) << " | "
        << fmt("%.1f", r.seconds_table) << " | " << fmt("%.1f", r.seconds_full) << " | " << r.iterations_table
        << " / " << r.iterations_full << " | " << r.table_steps_on_full << " |\n";
    }
    h << "\n";
  }
  for (const auto& r : R.reports) {
    h << (markdown ? "### " : "scenario ") << "'" << r.cmp.scenario << "' (" << r.file << ", " << r.steps
      << " slow step(s)" << (r.cmp.steady ? ", steady equilibrium" : "")
      << "): " << (r.cmp.pass ? "pass" : (markdown ? "**FAIL**" : "FAIL")) << "; table path "
      << fmt("%.1f", r.seconds_table) << " s (" << r.table_steps_on_full << " of " << r.steps
      << " slow steps on the full model), full path " << fmt("%.1f", r.seconds_full) << " s\n";
    if (markdown) h << "\n";
    if (!r.cmp.failure.empty()) h << "  not compared: " << r.cmp.failure << "\n";
    for (const auto& n : r.notes) h << "  table path note: " << n << "\n";
    if (!r.notes.empty() && markdown) h << "\n";
    h << scenario_table(r, markdown) << "\n";
  }
}

// The point-checks part of the text or Markdown report (nothing without point checks).
void points_text(const ConsistencyResult& R, std::ostringstream& h) {
  const bool markdown = R.co.markdown;
  const auto& pth = R.pth;
  const auto& worst = R.worst;
  if (R.prs.empty()) return;
  h << (markdown ? "### " : "") << "point checks: " << R.prs.size() << " off-grid queries (seed " << R.co.seed
    << "): " << (R.points_pass ? "pass" : (markdown ? "**FAIL**" : "FAIL")) << "\n";
  if (markdown) {
    h << "\n| variant | N | p_mean [mmHg] | A(p) max (≤ " << percent(pth.area) << ") | unloaded radius (≤ "
      << percent(pth.unloaded_radius) << ") | NO mean (≤ " << percent(pth.media_mean)
      << ") | ROS mean | lambda_a mean | a | b/c | d | pass |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  }
  for (const auto& pr : R.prs) {
    if (markdown)
      h << "| " << pr.variant << " | " << fmt("%.5f", pr.q.no_ratio) << " | "
        << fmt("%.2f", pr.q.mean_pressure / units::mmHg) << " | " << percent(pr.r.area_max_rel) << " | "
        << percent(pr.r.unloaded_radius_rel) << " | " << percent(pr.r.no_rel) << " | " << percent(pr.r.ros_rel)
        << " | " << percent(pr.r.lambda_rel) << " | " << percent(pr.r.a_rel) << " | " << percent(pr.r.s_rel)
        << " | " << percent(pr.r.d_rel) << " | " << (pr.r.pass ? "pass" : "**FAIL**") << " |\n";
    else
      h << "  " << pr.variant << " N = " << fmt("%.5f", pr.q.no_ratio)
        << " p_mean = " << fmt("%.2f", pr.q.mean_pressure / units::mmHg) << " mmHg: A(p) "
        << percent(pr.r.area_max_rel) << ", unloaded radius " << percent(pr.r.unloaded_radius_rel) << ", NO "
        << percent(pr.r.no_rel) << ", ROS " << percent(pr.r.ros_rel) << ", lambda_a " << percent(pr.r.lambda_rel)
        << "; a " << percent(pr.r.a_rel) << ", b/c " << percent(pr.r.s_rel) << ", d " << percent(pr.r.d_rel) << ": "
        << (pr.r.pass ? "pass" : "FAIL") << "\n";
  }
  h << (markdown ? "\n" : "") << "max over the points: A(p) " << percent(worst.area_max_rel) << ", unloaded radius "
    << percent(worst.unloaded_radius_rel) << ", NO " << percent(worst.no_rel) << ", ROS " << percent(worst.ros_rel)
    << ", lambda_a " << percent(worst.lambda_rel) << "\n\n";
}

std::string consistency_text(const ConsistencyResult& R) {
  const bool markdown = R.co.markdown;
  const table::TableData& t = R.ct.t;
  std::ostringstream h;
  h << (markdown ? "" : "check consistency: ") << "table `" << R.ct.path << "`, sha256 `" << R.ct.sha
    << "`, parameter hash `" << t.parameter_hash << "`, built " << t.build_time << " by vasotone "
    << t.vasotone_version << "\n\n";
  scenarios_text(R, h);
  points_text(R, h);
  h << (markdown ? "**Result: " : "result: ") << (R.all_pass ? "PASS" : "FAIL") << (markdown ? "**\n" : "\n");
  return h.str();
}

void run_consistency(const ConsistencyOptions& co) {
  const LocalModelFactory full_factory = full_model_factory();
  const CheckedTable ct = checked_table(co, full_factory);
  const std::vector<std::string> files =
      co.points_only ? std::vector<std::string>{} : (co.scenarios.empty() ? default_scenarios() : co.scenarios);

  // Refuse before running anything if a scenario's parameters (or the points') are not the table's: the table path
  // would silently be the full model, and nothing would be compared.
  std::vector<Parameters> params;
  for (const auto& f : files) {
    params.push_back(load_parameters(f, co.common.sets));
    Network net(params.back());  // topology errors now
    const std::string why = hash_refusal(params.back(), ct.path, ct.t);
    if (!why.empty()) throw InputError("check consistency: scenario " + f + ": " + why);
  }
  const Parameters p0 = load_parameters("", co.common.sets);
  if (co.points > 0) {
    const std::string why = hash_refusal(p0, ct.path, ct.t);
    if (!why.empty()) throw InputError("check consistency: point checks: " + why);
  }
  std::cerr << "check consistency: table " << ct.path << " (sha256 " << ct.sha << ", parameter hash "
            << ct.t.parameter_hash << "), " << files.size() << " scenario(s), " << co.points << " point check(s)"
            << std::endl;

  ConsistencyResult R{co, ct, {}, {}, {}, {}, true, true};
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string tag = "check consistency: [" + std::to_string(i + 1) + "/" + std::to_string(files.size()) +
                            "] '" + params[i].scenario.name + "'";
    R.reports.push_back(check_scenario(co, ct, full_factory, files[i], params[i], tag));
    R.all_pass = R.all_pass && R.reports.back().cmp.pass;
  }
  if (co.points > 0) R.prs = check_points(co, ct, full_factory, p0, R.pth);
  for (const auto& pr : R.prs) R.points_pass = R.points_pass && pr.r.pass;
  R.all_pass = R.all_pass && R.points_pass;
  R.worst = worst_over(R.prs);

  emit(co.common, consistency_json(R), consistency_text(R));
  std::cerr << "check consistency: " << (R.all_pass ? "PASS" : "FAIL") << std::endl;
  if (!R.all_pass) set_exit_code(1);
}

void register_consistency(CLI::App* check) {
  auto* sub = check->add_subcommand(
      "consistency", "run scenarios on the table and on the full FE model and compare (docs/consistency.md)");
  static ConsistencyOptions co;
  add_common_options(sub, co.common);
  sub->add_option("--table", co.table_file, "local-model table (default: the shipped tables/default.h5)");
  sub->add_option("--scenario", co.scenarios, "scenario file (repeatable; default: every pipelines/scenarios/*.toml)")
      ->take_all();
  sub->add_option("--points", co.points, "random off-grid point checks of the table against full FE solves (default 0)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--seed", co.seed, "seed of the point checks (default 1)");
  sub->add_flag("--points-only", co.points_only, "run the point checks only (no scenarios)");
  sub->add_flag("--allow-long", co.allow_long, "run more than 2000 point checks (over an hour) anyway");
  sub->add_option("--fallback", co.fallback,
                  "table path: full (solve uncovered queries with the FE model, noted) or error")
      ->check(CLI::IsMember({"full", "error"}));
  sub->add_flag("--markdown", co.markdown, "print the report as Markdown tables (docs/consistency.md)");
  sub->callback([] { run_consistency(co); });
}

}  // namespace

void register_check(CLI::App& app) {
  auto* check = app.add_subcommand("check", "checks of the tables against the full model: consistency");
  check->require_subcommand(1);
  register_consistency(check);
}

}  // namespace vasotone::cli
