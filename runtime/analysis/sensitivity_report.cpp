// Reports of `vasotone sensitivity`: the --json object, the text summary and results.h5.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "common/atomic_file.h"
#include <fmt/format.h>

#include "common/errors.h"
#include "common/h5.h"
#include "common/h5_image.h"
#include "runtime/analysis/sensitivity_analysis.h"

namespace vasotone::sensitivity {

namespace {

Json pair(double lo, double hi) {
  Json p = Json::array();
  p.push_back(lo);
  p.push_back(hi);
  return p;
}

Json intervals(const std::vector<double>& lo, const std::vector<double>& hi) {
  Json a = Json::array();
  for (std::size_t i = 0; i < lo.size(); ++i) a.push_back(pair(lo[i], hi[i]));
  return a;
}

// The unit a --set key carries in its name (config units), "1" without one.
std::string key_unit(const std::string& key) {
  for (const char* suffix : {"_mmHg_s_per_mL", "_mL_per_mmHg", "_nM_per_s_per_Pa", "_L_per_min", "_mL_per_s", "_mL",
                             "_mmHg", "_bpm", "_kPa", "_MPa", "_Pa", "_mm", "_cm", "_um", "_min", "_s", "_deg", "_nM_per_s",
                             "_nM", "_mPa_s"}) {
    const std::string s(suffix);
    if (key.size() > s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0) return s.substr(1);
  }
  return "1";
}

// ---- results.h5 (common/h5.h): datasets with `units` and `description`, strings ASCII ----
constexpr h5::Charset kAscii = h5::Charset::ascii;

void doubles(const h5::Group& g, const std::string& name, const std::vector<double>& v, hsize_t rows, hsize_t cols,
             const std::string& units, const std::string& description) {
  const h5::Dataset ds = g.write(name, v, cols ? std::vector<hsize_t>{rows, cols} : std::vector<hsize_t>{rows});
  ds.write_attribute("units", units, kAscii);
  ds.write_attribute("description", description, kAscii);
}
void bytes(const h5::Group& g, const std::string& name, const std::vector<char>& v, const std::string& description) {
  const h5::Dataset ds = g.write(name, std::vector<std::uint8_t>(v.begin(), v.end()), {v.size()});
  ds.write_attribute("units", "1", kAscii);
  ds.write_attribute("description", description, kAscii);
}
void strings(const h5::Group& g, const std::string& name, const std::vector<std::string>& v,
             const std::string& description) {
  const h5::Dataset ds = g.write_strings(name, v, kAscii);
  ds.write_attribute("units", "1", kAscii);
  ds.write_attribute("description", description, kAscii);
}

void write_output_group(const h5::File& file, const Analysis& a, std::size_t k) {
  const OutputSpec& o = a.spec.outputs[k];
  const Indices& I = a.indices[k];
  const int d = a.design.d, K = static_cast<int>(a.spec.outputs.size());
  const h5::Group g = file.create_group("/outputs/" + o.name);
  g.write_attribute("expression", o.expression, kAscii);
  g.write_attribute("units", o.units, kAscii);
  std::vector<double> y(static_cast<std::size_t>(a.runs()));
  for (int r = 0; r < a.runs(); ++r) y[r] = a.y[static_cast<std::size_t>(r) * K + k];
  doubles(g, "values", y, y.size(), 0, o.units, "the output of every run (NaN: failed)");
  doubles(g, "S1", I.S1, I.S1.size(), 0, "1", "first-order Sobol' index per parameter (Saltelli et al. 2010)");
  doubles(g, "ST", I.ST, I.ST.size(), 0, "1", "total Sobol' index per parameter (Jansen 1999)");
  std::vector<double> c1, ct;
  for (int i = 0; i < d; ++i) {
    c1.insert(c1.end(), {I.S1_low[i], I.S1_high[i]});
    ct.insert(ct.end(), {I.ST_low[i], I.ST_high[i]});
  }
  doubles(g, "S1_ci", c1, d, 2, "1", "bootstrap percentile interval [low, high] of S1");
  doubles(g, "ST_ci", ct, d, 2, "1", "bootstrap percentile interval [low, high] of ST");
  g.write_attribute("mean", I.mean);
  g.write_attribute("variance", I.variance);
  g.write_attribute("variance_units", o.units == "1" ? "1" : "(" + o.units + ")^2", kAscii);
}

}  // namespace

Json analysis_json(const Analysis& a) {
  Json j = Json::object();
  Json names = Json::array();
  for (const auto& p : a.spec.parameters) names.push_back(Json(p.key));
  j["parameters"] = names;
  j["runs"] = a.runs();
  Json outs = Json::array();
  for (std::size_t k = 0; k < a.spec.outputs.size(); ++k) {
    const Indices& I = a.indices[k];
    Json o = Json::object();
    o["name"] = a.spec.outputs[k].name;
    o["S1"] = Json(I.S1);
    o["ST"] = Json(I.ST);
    o["S1_ci"] = intervals(I.S1_low, I.S1_high);
    o["ST_ci"] = intervals(I.ST_low, I.ST_high);
    o["expression"] = a.spec.outputs[k].expression;
    o["units"] = a.spec.outputs[k].units;
    o["mean"] = I.mean;
    o["variance"] = I.variance;
    outs.push_back(o);
  }
  j["outputs"] = outs;
  Json dist = Json::array();
  for (const auto& p : a.spec.parameters) dist.push_back(Json(p.dist.describe()));
  j["distributions"] = dist;
  j["model"] = to_string(a.spec.model);
  if (a.spec.model == SensitivityModel::Scenario) j["scenario"] = a.spec.scenario;
  j["base_samples"] = a.spec.base_samples;
  j["runs_resumed"] = a.resumed;
  j["failed_runs"] = a.failed;
  j["excluded_rows"] = a.excluded_rows;
  j["rows_used"] = a.indices.empty() ? 0 : a.indices.front().rows;
  j["bootstrap"] = a.spec.estimator.bootstrap;
  j["confidence"] = a.spec.estimator.confidence;
  j["wall_s"] = a.wall_seconds;
  return j;
}

std::string analysis_text(const Analysis& a) {
  std::string s = fmt::format(
      "sensitivity: {}, {} parameters, N = {}, {} runs ({} resumed, {} failed, {} base rows excluded), {:.1f} s\n",
      to_string(a.spec.model), a.design.d, a.spec.base_samples, a.runs(), a.resumed, a.failed, a.excluded_rows, a.wall_seconds);
  const int ci = static_cast<int>(std::lround(a.spec.estimator.confidence * 100));
  for (std::size_t k = 0; k < a.spec.outputs.size(); ++k) {
    const Indices& I = a.indices[k];
    s += "output '" + a.spec.outputs[k].name + "' = " + a.spec.outputs[k].expression + " [" + a.spec.outputs[k].units + "]\n";
    s += fmt::format("  {:<40} {:>8} {:>19} {:>8} {:>19}\n", "parameter", "S1", "", "ST", "");
    for (int i = 0; i < a.design.d; ++i)
      s += fmt::format("  {:<40} {:8.4f} [{:7.4f}, {:7.4f}] {:8.4f} [{:7.4f}, {:7.4f}]  ({} % CI)\n",
                       a.spec.parameters[i].key, I.S1[i], I.S1_low[i], I.S1_high[i], I.ST[i], I.ST_low[i],
                       I.ST_high[i], ci);
  }
  return s;
}

namespace {

// Assembled in memory (core driver) and saved by save_h5_image with checked writes (common/h5_image.h):
// HDF5's own disk writes crash on a full disk. Failures: IoError naming `path` and the object.
h5::File create_results(const std::string& tmp, const std::string& path, const h5::Handle& fapl) {
  return h5::File::create(tmp, {h5::Report::Kind::io, "--out: writing '" + path + "' failed at ", ""},
                          "--out: cannot create '" + path + "'", fapl.get());
}

void write_results(const std::string& tmp, const std::string& path, const Analysis& a,
                   const std::string& parameters_text) {
  h5::QuietErrors quiet;
  const h5::Handle fapl = in_memory_fapl();
  h5::File f = create_results(tmp, path, fapl);
  const int d = a.design.d;
  std::vector<std::string> names, dists, units;
  for (const auto& p : a.spec.parameters) {
    names.push_back(p.key);
    dists.push_back(p.dist.describe());
    units.push_back(a.spec.model == SensitivityModel::Scenario ? key_unit(p.key) : "1");
  }
  f.write_attribute("model", std::string(to_string(a.spec.model)), kAscii);
  f.write_attribute("spec", a.spec.file, kAscii);
  f.write_attribute("scenario", a.spec.scenario, kAscii);
  f.write_attribute("parameters_canonical", parameters_text, kAscii);
  f.write_attribute("base_samples", double(a.spec.base_samples));
  f.write_attribute("runs", double(a.runs()));
  f.write_attribute("failed_runs", double(a.failed));
  f.write_attribute("excluded_rows", double(a.excluded_rows));
  f.write_attribute("bootstrap", double(a.spec.estimator.bootstrap));
  f.write_attribute("confidence", double(a.spec.estimator.confidence));
  {
    const h5::Group g = f.create_group("/parameters");
    strings(g, "names", names, "the varied --set keys, in index order");
    strings(g, "distributions", dists, "their distributions (config units)");
    strings(g, "units", units, "the unit of each parameter (the config unit its key names)");
  }
  {
    const h5::Group g = f.create_group("/samples");
    std::vector<double> unit;
    for (int r = 0; r < a.runs(); ++r) {
      const auto u = a.design.unit_point(r);
      unit.insert(unit.end(), u.begin(), u.end());
    }
    doubles(g, "unit", unit, a.runs(), d, "1", "Sobol' point of every run in the unit cube (runs x parameters)");
    doubles(
        g, "values", a.x, a.runs(), d, "per column: /parameters/units",
        "parameter values of every run (runs x parameters); run r = row r/(d+2), block r%(d+2): 0 A, 1 B, 2+i A_B^i");
    bytes(g, "status", a.status, "per run: 1 finished, 2 failed, 0 not run");
    bytes(g, "row_used", a.use_row, "per base row: 1 used in the estimates, 0 excluded (a failed run)");
  }
  f.create_group("/outputs");
  for (std::size_t k = 0; k < a.spec.outputs.size(); ++k) write_output_group(f, a, k);
  save_h5_image(f, tmp, path);
  f.close();
}

}  // namespace

std::string write_analysis_h5(const std::string& dir, const Analysis& a, const std::string& parameters_text) {
  const std::string path = dir + "/results.h5";
  AtomicFile out(path, "--out");  // a fresh temporary beside it (never a planted *.partial), renamed when whole
  write_results(out.temp_path(), path, a, parameters_text);
  out.commit();
  return path;
}

}  // namespace vasotone::sensitivity
