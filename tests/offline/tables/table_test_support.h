#pragma once
// Helpers for the table builder tests: a cheap deterministic stand-in point solver, a coarse-mesh
// parameter set for real (FE) points, and dataset comparison.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <unistd.h>

#include "common/config.h"
#include "common/surrogate.h"
#include "common/table/table_io.h"
#include "offline/mesh/mesh.h"
#include "offline/tables/builder.h"

namespace vasotone::testing {

// Coarse mesh and a short sweep: real FE points in ~0.2 s.
inline Parameters coarse_parameters() {
  return load_parameters("", {"geometry.mesh_circumferential=32", "geometry.mesh_radial_media=4",
                              "geometry.mesh_radial_adventitia=2", "sweep.steps=6"});
}

// A pure function of (variant, N, p_mean): what a real point solver must be (deterministic, no state).
inline table::PointData stand_in_point(const Parameters& vp, const offline::PointSpec& s) {
  const offline::Mesh m = offline::build_mesh(vp.geometry, vp.calcification);
  table::PointData d;
  const double N = s.no_ratio, P = s.mean_pressure, cal = vp.calcification.enabled ? 0.8 : 1.0;
  for (int a = 0; a < m.num_nodes(); ++a) {
    d.c_no.push_back(1e-5 * (1 + (N - 1) * std::exp(-a * 0.01)) * cal);
    d.c_ros.push_back(2e-6 * (1 - 0.1 * (N - 1) * std::exp(-a * 0.01)));
  }
  for (int e = 0; e < m.num_elements(); ++e) {
    d.lambda_a.push_back(0.75 + 0.3 * std::tanh(N - 1) * cal);
    d.lambda_s.push_back(1 + 0.15 * (d.lambda_a.back() - 1));
  }
  // Sweep areas exactly on an Eq. 27 curve whose coefficients vary smoothly with N (no kink).
  const Surrogate S = Surrogate::eq27((1.5 + 0.3 * std::tanh(N - 1)) * 1e-4 * (1 + 1e-7 * P),
                                      1.0 + 0.5 * std::tanh(N - 1), 60 * units::mmHg, 0.3e-4 * cal);
  for (int k = 0; k <= vp.sweep.steps; ++k) {
    const double p = vp.sweep.max_pressure * k / vp.sweep.steps;
    d.sweep_pressure.push_back(p);
    d.sweep_area.push_back(S.area(p));
  }
  d.fit = S.coefficients;
  d.fit_rms = 1e-7 * N;
  d.media.no_ratio = 1 + 0.5 * (N - 1);
  d.media.ros_ratio = 1 - 0.1 * (N - 1);
  d.media.lambda_a = d.lambda_a[0];
  d.unloaded_area = d.sweep_area[0];
  d.stats = {1, 2, 3, 4};
  if (s.transient) {
    d.has_transient = true;
    d.transient_weights[3] = 0.4;
    d.transient_weights[6] = 0.6;
  }
  return d;
}

inline std::string temp_dir(const std::string& name) {
  const std::string dir = "/tmp/vasotone_tables_test_" + std::to_string(::getpid()) + "_" + name;
  std::string cmd = "rm -rf '" + dir + "' && mkdir -p '" + dir + "'";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("cannot create " + dir);
  return dir;
}

// Every reproducible dataset of two tables equal bit for bit (all but /build and the build time).
inline std::string tables_differ(const table::TableData& a, const table::TableData& b) {
  if (a.parameter_hash != b.parameter_hash) return "parameter_hash";
  if (a.grid.canonical() != b.grid.canonical()) return "grid";
  if (a.mesh.nodes != b.mesh.nodes || a.mesh.elements != b.mesh.elements || a.mesh.tissue != b.mesh.tissue)
    return "mesh";
  if (a.done != b.done) return "done";
  if (a.n_sweep != b.n_sweep) return "n_sweep";
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const auto &p = a.points[i], &q = b.points[i];
    if (p.c_no != q.c_no || p.c_ros != q.c_ros) return "concentration fields at point " + std::to_string(i);
    if (p.lambda_a != q.lambda_a || p.lambda_s != q.lambda_s) return "lambda fields at point " + std::to_string(i);
    if (p.sweep_pressure != q.sweep_pressure || p.sweep_area != q.sweep_area) return "sweep at point " + std::to_string(i);
    if (p.fit.to_array() != q.fit.to_array()) return "fit at point " + std::to_string(i);
    if (p.fit_rms != q.fit_rms || p.media.no_ratio != q.media.no_ratio || p.media.ros_ratio != q.media.ros_ratio ||
        p.media.lambda_a != q.media.lambda_a || p.unloaded_area != q.unloaded_area)
      return "scalars at point " + std::to_string(i);
    if (p.stats.tone_iterations != q.stats.tone_iterations || p.stats.fe_iterations != q.stats.fe_iterations ||
        p.stats.chem_iterations != q.stats.chem_iterations || p.stats.fit_evaluations != q.stats.fit_evaluations)
      return "iterations at point " + std::to_string(i);
    if (p.has_transient != q.has_transient || p.transient_rms != q.transient_rms) return "transient at point " + std::to_string(i);
    for (int k = 0; k < table::kTransientRates; ++k)
      if (p.transient_weights[k] != q.transient_weights[k]) return "transient weights at point " + std::to_string(i);
    if (p.transient_rows != q.transient_rows ||
        !std::equal(&p.transient_row_weights[0][0], &p.transient_row_weights[0][0] + table::kMaxTransientRows * table::kTransientRates,
                    &q.transient_row_weights[0][0]))
      return "transient row weights at point " + std::to_string(i);
  }
  if (a.lines.size() != b.lines.size()) return "surrogate line count";
  for (std::size_t l = 0; l < a.lines.size(); ++l)
    if (a.lines[l].no_ratio != b.lines[l].no_ratio || a.lines[l].coef != b.lines[l].coef ||
        a.lines[l].kinks != b.lines[l].kinks || a.lines[l].refit != b.lines[l].refit)
      return "surrogate line " + std::to_string(l);
  return "";
}

inline bool exists(const std::string& path) { return std::ifstream(path).good(); }

}  // namespace vasotone::testing
