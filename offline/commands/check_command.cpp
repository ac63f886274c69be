#include "offline/commands/check_command.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>

#include <fmt/format.h>

#include "common/config.h"
#include "common/errors.h"
#include "common/hash.h"
#include "common/stopwatch.h"
#include "common/units.h"
#include "runtime/global/network.h"
#include "runtime/coupling/scenario_runner.h"

namespace vasotone::commands {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string percent(double x) { return std::isfinite(x) ? fmt::format("{:.3f} %", 100 * x) : std::string("inf"); }
void say(const LineSink& sink, const std::string& line) {
  if (sink) sink(line);
}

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

constexpr int kMaxPointChecks = 2000;  // full FE solves (~2 s each) of one run without --allow-long

// Refusals before anything runs: options that check nothing, runs far too long, an incomplete table.
CheckedTable checked_table(const ConsistencyOptions& co) {
  if (!co.input.config.empty()) throw InputError("check consistency: give scenarios with --scenario, not --config");
  if (!co.full_factory) throw InputError("check consistency: this vasotone was built without the FE model");
  if (co.points_only && co.points == 0)
    throw InputError("check consistency: --points-only with --points 0 would check nothing (give --points N)");
  if (co.points > kMaxPointChecks && !co.allow_long)
    throw InputError(fmt::format("check consistency: --points {} means as many full FE solves, about {} CPU hours at "
                                 "~2 s each (more than {} points): give --allow-long to run it anyway",
                                 co.points, co.points / 1800, kMaxPointChecks));
  CheckedTable c;
  c.path = co.table_file.empty() ? default_table_path() : co.table_file;
  c.t = table::read_table(c.path, false);  // InputError naming the file if unusable
  if (!c.t.complete())
    throw InputError(fmt::format("check consistency: table {} is incomplete ({} of {} points)", c.path,
                                 c.t.points_done(), c.t.grid.num_points()));
  c.sha = hash::sha256_file(c.path);
  return c;
}

// Counts of the table path's run: coupling iterations, slow steps with a segment on the full model.
void count_steps(const ScenarioResult& rt, const ScenarioResult& rf, ScenarioReport& rep) {
  for (const auto& s : rt.steps) {
    rep.iterations_table += s.iterations;
    bool on_full = false;  // any active segment's local model
    for (const auto& seg : s.segments) on_full = on_full || seg.local_source == LocalSource::Full;
    if (on_full) ++rep.table_steps_on_full;
  }
  for (const auto& s : rf.steps) rep.iterations_full += s.iterations;
  rep.steps = rf.steps.size();
}

// One scenario on the table path and on the full FE path, compared.
ScenarioReport check_scenario(const ConsistencyOptions& co, const CheckedTable& ct, const std::string& file,
                              const Parameters& p, const std::string& tag) {
  const Network net(p);
  ScenarioReport rep;
  rep.file = file;
  LocalModelOptions lo;
  lo.table_path = ct.path;
  lo.fallback = co.fallback;
  lo.full_factory = co.full_factory;
  lo.notify = [&rep, &co](const std::string& s) {
    rep.notes.push_back(s);
    say(co.log, "vasotone: note: " + s);
  };
  auto progress = [&co](const std::string& line) { say(co.progress, "  " + line); };
  say(co.log, tag + ": table path...");
  auto t0 = Clock::now();
  const ScenarioResult rt = run_scenario(
      p, [&] { return make_table_local_model(p, lo); }, progress);
  rep.seconds_table = seconds_since(t0);
  say(co.log, fmt::format("{}: table path {:.1f} s, {} slow steps; full FE path...", tag, rep.seconds_table,
                          rt.steps.size()));
  t0 = Clock::now();
  const ScenarioResult rf = run_scenario(
      p, [&] { return co.full_factory(p); }, progress);
  rep.seconds_full = seconds_since(t0);
  count_steps(rt, rf, rep);
  rep.cmp = consistency::compare_runs(consistency::record_run(rt, net), consistency::record_run(rf, net));
  std::string verdict = rep.cmp.pass ? "pass" : "FAIL";
  if (!rep.cmp.failure.empty()) verdict += " (" + rep.cmp.failure + ")";
  if (const auto* w = rep.cmp.worst())
    verdict += "; worst " + w->key + " " + percent(w->max_rel) + " (threshold " + percent(w->threshold) + ")";
  say(co.log, fmt::format("{}: full path {:.1f} s; {}", tag, rep.seconds_full, verdict));
  return rep;
}

// Point checks: the table against full FE solves at random off-grid (N, p_mean, variant).
std::vector<PointReport> check_points(const ConsistencyOptions& co, const CheckedTable& ct, const Parameters& p0,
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
      models[var.regulation] = {make_table_local_model(pv[var.regulation], lo), co.full_factory(pv[var.regulation])};
    }
    auto& m = models[var.regulation];
    const LocalQuery lq{q.no_ratio, q.mean_pressure, var.pathology};
    PointReport pr;
    pr.q = q;
    pr.variant = var.name();
    pr.table = m.first->steady(lq);
    pr.full = m.second->steady(lq);
    pr.r = consistency::compare_point(pr.table, pr.full, pressures, pth);
    say(co.log, fmt::format("check consistency: point {}/{} {} N = {:.5f}, p_mean = {:.2f} mmHg: A(p) {}, unloaded "
                            "radius {}, NO mean {}: {}",
                            i + 1, queries.size(), pr.variant, q.no_ratio, q.mean_pressure / units::mmHg,
                            percent(pr.r.area_max_rel), percent(pr.r.unloaded_radius_rel), percent(pr.r.no_rel),
                            pr.r.pass ? "pass" : "FAIL"));
    prs.push_back(std::move(pr));
  }
  return prs;
}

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

}  // namespace

ConsistencyResult run_consistency(const ConsistencyOptions& co) {
  ConsistencyResult R;
  R.ct = checked_table(co);
  R.points = co.points;
  R.seed = co.seed;
  const CheckedTable& ct = R.ct;
  const std::vector<std::string> files =
      co.points_only ? std::vector<std::string>{} : (co.scenarios.empty() ? default_scenarios() : co.scenarios);

  // Refuse before running anything if a scenario's parameters (or the points') are not the table's: the table path
  // would silently be the full model, and nothing would be compared.
  std::vector<Parameters> params;
  for (const auto& f : files) {
    params.push_back(load_parameters(f, co.input.sets));
    Network net(params.back());  // topology errors now
    const std::string why = hash_refusal(params.back(), ct.path, ct.t);
    if (!why.empty()) throw InputError("check consistency: scenario " + f + ": " + why);
  }
  const Parameters p0 = load_parameters("", co.input.sets);
  if (co.points > 0) {
    const std::string why = hash_refusal(p0, ct.path, ct.t);
    if (!why.empty()) throw InputError("check consistency: point checks: " + why);
  }
  say(co.log, fmt::format("check consistency: table {} (sha256 {}, parameter hash {}), {} scenario(s), {} point "
                          "check(s)",
                          ct.path, ct.sha, ct.t.parameter_hash, files.size(), co.points));
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string tag = fmt::format("check consistency: [{}/{}] '{}'", i + 1, files.size(), params[i].scenario.name);
    R.reports.push_back(check_scenario(co, ct, files[i], params[i], tag));
    R.all_pass = R.all_pass && R.reports.back().cmp.pass;
  }
  if (co.points > 0) R.prs = check_points(co, ct, p0, R.pth);
  for (const auto& pr : R.prs) R.points_pass = R.points_pass && pr.r.pass;
  R.all_pass = R.all_pass && R.points_pass;
  R.worst = worst_over(R.prs);
  return R;
}

namespace {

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
  pj["count"] = R.points;
  pj["seed"] = static_cast<double>(R.seed);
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

// One scenario's quantities: a fixed-width table, or Markdown.
std::string scenario_table(const ScenarioReport& s, bool markdown) {
  std::string h;
  if (markdown)
    h = "| quantity | segment | kind | max rel. difference | threshold | pass | at t [min] | table | full |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  else
    h = fmt::format("  {:<22} {:<10} {:<8} {:>12} {:>10}  {:<4} {:>9} {:>13} {:>13}\n", "quantity", "segment", "kind",
                    "max rel diff", "threshold", "", "at t[min]", "table", "full");
  for (const auto& q : s.cmp.quantities) {
    if (markdown)
      h += fmt::format("| {} | {} | {} | {} | {} | {} | {:.1f}{} | {:.6g} | {:.6g} |\n", q.key, q.segment, q.kind,
                       percent(q.max_rel), percent(q.threshold), q.pass ? "pass" : "**FAIL**", q.at_t_min,
                       q.kind == "waveform" ? fmt::format(" (t_s {:.3f})", q.at_t_s) : std::string(), q.table_value,
                       q.full_value);
    else
      h += fmt::format("  {:<22} {:<10} {:<8} {:>12} {:>10}  {:<4} {:9.1f} {:13.6g} {:13.6g}\n", q.key, q.segment,
                       q.kind, percent(q.max_rel), percent(q.threshold), q.pass ? "pass" : "FAIL", q.at_t_min,
                       q.table_value, q.full_value);
  }
  return h;
}

const char* verdict(bool pass, bool markdown) { return pass ? "pass" : (markdown ? "**FAIL**" : "FAIL"); }

// The scenarios part of the text or Markdown report.
std::string scenarios_text(const ConsistencyResult& R, bool markdown) {
  std::string h;
  if (markdown && !R.reports.empty()) {
    h += "| scenario | slow steps | result | worst quantity (max rel. difference / threshold) | table path [s] | "
         "full path [s] | coupling iterations table / full | table path: steps on the full model |\n"
         "|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : R.reports) {
      const auto* w = r.cmp.worst();
      h += fmt::format("| {} | {} | {} | {} | {:.1f} | {:.1f} | {} / {} | {} |\n", r.cmp.scenario, r.steps,
                       verdict(r.cmp.pass, true),
                       w ? w->key + " " + percent(w->max_rel) + " / " + percent(w->threshold) : r.cmp.failure,
                       r.seconds_table, r.seconds_full, r.iterations_table, r.iterations_full, r.table_steps_on_full);
    }
    h += "\n";
  }
  for (const auto& r : R.reports) {
    h += fmt::format("{}'{}' ({}, {} slow step(s){}): {}; table path {:.1f} s ({} of {} slow steps on the full "
                     "model), full path {:.1f} s\n",
                     markdown ? "### " : "scenario ", r.cmp.scenario, r.file, r.steps,
                     r.cmp.steady ? ", steady equilibrium" : "", verdict(r.cmp.pass, markdown), r.seconds_table,
                     r.table_steps_on_full, r.steps, r.seconds_full);
    if (markdown) h += "\n";
    if (!r.cmp.failure.empty()) h += "  not compared: " + r.cmp.failure + "\n";
    for (const auto& n : r.notes) h += "  table path note: " + n + "\n";
    if (!r.notes.empty() && markdown) h += "\n";
    h += scenario_table(r, markdown) + "\n";
  }
  return h;
}

// One point check's line of the text or Markdown report.
std::string point_line(const PointReport& pr, bool markdown) {
  const consistency::PointResult& r = pr.r;
  if (markdown)
    return fmt::format("| {} | {:.5f} | {:.2f} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", pr.variant,
                       pr.q.no_ratio, pr.q.mean_pressure / units::mmHg, percent(r.area_max_rel),
                       percent(r.unloaded_radius_rel), percent(r.no_rel), percent(r.ros_rel), percent(r.lambda_rel),
                       percent(r.a_rel), percent(r.s_rel), percent(r.d_rel), verdict(r.pass, true));
  return fmt::format("  {} N = {:.5f} p_mean = {:.2f} mmHg: A(p) {}, unloaded radius {}, NO {}, ROS {}, lambda_a {}; "
                     "a {}, b/c {}, d {}: {}\n",
                     pr.variant, pr.q.no_ratio, pr.q.mean_pressure / units::mmHg, percent(r.area_max_rel),
                     percent(r.unloaded_radius_rel), percent(r.no_rel), percent(r.ros_rel), percent(r.lambda_rel),
                     percent(r.a_rel), percent(r.s_rel), percent(r.d_rel), verdict(r.pass, false));
}

// The point-checks part of the text or Markdown report (nothing without point checks).
std::string points_text(const ConsistencyResult& R, bool markdown) {
  const auto& pth = R.pth;
  const auto& worst = R.worst;
  if (R.prs.empty()) return "";
  std::string h = fmt::format("{}point checks: {} off-grid queries (seed {}): {}\n", markdown ? "### " : "",
                              R.prs.size(), R.seed, verdict(R.points_pass, markdown));
  if (markdown)
    h += fmt::format("\n| variant | N | p_mean [mmHg] | A(p) max (≤ {}) | unloaded radius (≤ {}) | NO mean (≤ {}) | "
                     "ROS mean | lambda_a mean | a | b/c | d | pass |\n"
                     "|---|---|---|---|---|---|---|---|---|---|---|---|\n",
                     percent(pth.area), percent(pth.unloaded_radius), percent(pth.media_mean));
  for (const auto& pr : R.prs) h += point_line(pr, markdown);
  h += fmt::format("{}max over the points: A(p) {}, unloaded radius {}, NO {}, ROS {}, lambda_a {}\n\n",
                   markdown ? "\n" : "", percent(worst.area_max_rel), percent(worst.unloaded_radius_rel),
                   percent(worst.no_rel), percent(worst.ros_rel), percent(worst.lambda_rel));
  return h;
}

std::string report(const ConsistencyResult& R, bool markdown) {
  const table::TableData& t = R.ct.t;
  std::string h = fmt::format("{}table `{}`, sha256 `{}`, parameter hash `{}`, built {} by vasotone {}\n\n",
                              markdown ? "" : "check consistency: ", R.ct.path, R.ct.sha, t.parameter_hash,
                              t.build_time, t.vasotone_version);
  h += scenarios_text(R, markdown);
  h += points_text(R, markdown);
  h += fmt::format("{}{}{}", markdown ? "**Result: " : "result: ", R.all_pass ? "PASS" : "FAIL", markdown ? "**\n" : "\n");
  return h;
}

}  // namespace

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

std::string consistency_text(const ConsistencyResult& R) { return report(R, false); }
std::string consistency_markdown(const ConsistencyResult& R) { return report(R, true); }

}  // namespace vasotone::commands
