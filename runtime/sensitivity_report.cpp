// Reports of `vasotone sensitivity`: the --json object, the text summary and results.h5.
#include <hdf5.h>

#include <cstdio>
#include <filesystem>

#include "common/errors.h"
#include "runtime/sensitivity_analysis.h"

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

// ---- a small RAII-free HDF5 writer (every handle closed in the function that opens it) ----
void string_attr(hid_t obj, const char* name, const std::string& value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.empty() ? 1 : value.size());
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t attr = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, type, value.empty() ? "" : value.c_str());
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}
void double_attr(hid_t obj, const char* name, double v) {
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t attr = H5Acreate2(obj, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(attr);
  H5Sclose(space);
}
void doubles(hid_t loc, const std::string& name, const std::vector<double>& v, hsize_t rows, hsize_t cols,
             const std::string& units, const std::string& description) {
  const hsize_t dims[2] = {rows, cols};
  hid_t space = H5Screate_simple(cols ? 2 : 1, dims, nullptr);
  hid_t ds = H5Dcreate2(loc, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (ds < 0) throw SolverError("HDF5: cannot create dataset " + name);
  if (!v.empty()) H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  string_attr(ds, "units", units);
  string_attr(ds, "description", description);
  H5Dclose(ds);
  H5Sclose(space);
}
void bytes(hid_t loc, const std::string& name, const std::vector<char>& v, const std::string& description) {
  const hsize_t n = v.size();
  hid_t space = H5Screate_simple(1, &n, nullptr);
  hid_t ds = H5Dcreate2(loc, name.c_str(), H5T_NATIVE_UINT8, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (ds < 0) throw SolverError("HDF5: cannot create dataset " + name);
  if (n) H5Dwrite(ds, H5T_NATIVE_CHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  string_attr(ds, "units", "1");
  string_attr(ds, "description", description);
  H5Dclose(ds);
  H5Sclose(space);
}
void strings(hid_t loc, const std::string& name, const std::vector<std::string>& v, const std::string& description) {
  std::vector<const char*> p;
  for (const auto& s : v) p.push_back(s.c_str());
  const hsize_t n = v.size();
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  hid_t space = H5Screate_simple(1, &n, nullptr);
  hid_t ds = H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (ds < 0) throw SolverError("HDF5: cannot create dataset " + name);
  if (n) H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data());
  string_attr(ds, "units", "1");
  string_attr(ds, "description", description);
  H5Dclose(ds);
  H5Sclose(space);
  H5Tclose(type);
}

void write_output_group(hid_t file, const Analysis& a, std::size_t k) {
  const OutputSpec& o = a.spec.outputs[k];
  const Indices& I = a.indices[k];
  const int d = a.design.d, K = static_cast<int>(a.spec.outputs.size());
  hid_t g = H5Gcreate2(file, ("/outputs/" + o.name).c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) throw SolverError("HDF5: cannot create group /outputs/" + o.name);
  string_attr(g, "expression", o.expression);
  string_attr(g, "units", o.units);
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
  double_attr(g, "mean", I.mean);
  double_attr(g, "variance", I.variance);
  string_attr(g, "variance_units", o.units == "1" ? "1" : "(" + o.units + ")^2");
  H5Gclose(g);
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
  j["model"] = a.spec.model;
  if (a.spec.model == "scenario") j["scenario"] = a.spec.scenario;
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
  std::string s;
  char b[256];
  std::snprintf(b, sizeof b, "sensitivity: %s, %d parameters, N = %d, %d runs (%d resumed, %d failed, %d base rows excluded), %.1f s\n",
                a.spec.model.c_str(), a.design.d, a.spec.base_samples, a.runs(), a.resumed, a.failed, a.excluded_rows,
                a.wall_seconds);
  s += b;
  const int ci = static_cast<int>(a.spec.estimator.confidence * 100 + 0.5);
  for (std::size_t k = 0; k < a.spec.outputs.size(); ++k) {
    const Indices& I = a.indices[k];
    s += "output '" + a.spec.outputs[k].name + "' = " + a.spec.outputs[k].expression + " [" + a.spec.outputs[k].units + "]\n";
    std::snprintf(b, sizeof b, "  %-40s %8s %19s %8s %19s\n", "parameter", "S1", "", "ST", "");
    s += b;
    for (int i = 0; i < a.design.d; ++i) {
      std::snprintf(b, sizeof b, "  %-40s %8.4f [%7.4f, %7.4f] %8.4f [%7.4f, %7.4f]  (%d %% CI)\n",
                    a.spec.parameters[i].key.c_str(), I.S1[i], I.S1_low[i], I.S1_high[i], I.ST[i], I.ST_low[i],
                    I.ST_high[i], ci);
      s += b;
    }
  }
  return s;
}

std::string write_analysis_h5(const std::string& dir, const Analysis& a, const std::string& parameters_text) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("--out: cannot create directory '" + dir + "': " + ec.message());
  const std::string path = dir + "/results.h5", tmp = path + ".partial";
  hid_t f = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw InputError("--out: cannot create '" + tmp + "'");
  const int d = a.design.d;
  std::vector<std::string> names, dists, units;
  for (const auto& p : a.spec.parameters) {
    names.push_back(p.key);
    dists.push_back(p.dist.describe());
    units.push_back(a.spec.model == "scenario" ? key_unit(p.key) : "1");
  }
  string_attr(f, "model", a.spec.model);
  string_attr(f, "spec", a.spec.file);
  string_attr(f, "scenario", a.spec.scenario);
  string_attr(f, "parameters_canonical", parameters_text);
  double_attr(f, "base_samples", a.spec.base_samples);
  double_attr(f, "runs", a.runs());
  double_attr(f, "failed_runs", a.failed);
  double_attr(f, "excluded_rows", a.excluded_rows);
  double_attr(f, "bootstrap", a.spec.estimator.bootstrap);
  double_attr(f, "confidence", a.spec.estimator.confidence);
  hid_t g = H5Gcreate2(f, "/parameters", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  strings(g, "names", names, "the varied --set keys, in index order");
  strings(g, "distributions", dists, "their distributions (config units)");
  strings(g, "units", units, "the unit of each parameter (the config unit its key names)");
  H5Gclose(g);
  g = H5Gcreate2(f, "/samples", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  std::vector<double> unit;
  for (int r = 0; r < a.runs(); ++r) {
    const auto u = a.design.unit_point(r);
    unit.insert(unit.end(), u.begin(), u.end());
  }
  doubles(g, "unit", unit, a.runs(), d, "1", "Sobol' point of every run in the unit cube (runs x parameters)");
  doubles(g, "values", a.x, a.runs(), d, "per column: /parameters/units",
          "parameter values of every run (runs x parameters); run r = row r/(d+2), block r%(d+2): 0 A, 1 B, 2+i A_B^i");
  bytes(g, "status", a.status, "per run: 1 finished, 2 failed, 0 not run");
  bytes(g, "row_used", a.use_row, "per base row: 1 used in the estimates, 0 excluded (a failed run)");
  H5Gclose(g);
  g = H5Gcreate2(f, "/outputs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Gclose(g);
  for (std::size_t k = 0; k < a.spec.outputs.size(); ++k) write_output_group(f, a, k);
  H5Fclose(f);
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError("--out: cannot rename '" + tmp + "': " + ec.message());
  return path;
}

}  // namespace vasotone::sensitivity
