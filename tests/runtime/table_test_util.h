#pragma once
// Synthetic local-model tables for the runtime tests: every tabulated quantity is a known smooth
// function of (N, p_mean), so interpolation errors can be measured against the exact value.
#include <cmath>
#include <string>

#include <unistd.h>

#include "common/config.h"
#include "common/table/table_io.h"
#include "common/units.h"

namespace vasotone::testing {

// Exact "truth" behind the synthetic table (SI). Smooth and monotone in N, mildly varying in p_mean.
struct SyntheticTruth {
  double a(double N, double p) const { return 1.8e-4 + 0.6e-4 * std::tanh(1.5 * (N - 1.0)) + 2e-10 * p; }
  double b(double N, double p) const { return 1.6 * std::exp(-0.8 * (N - 1.0)) * (1.0 + 1e-6 * p); }
  double s(double N, double p) const { return 2.2e-4 / (1.0 + 0.3 * N) * (1.0 + 2e-6 * p); }  // 1/Pa
  double d(double N, double p) const { return 0.27e-4 - 0.3e-4 * std::tanh(1.2 * (N - 1.0)) + 1e-11 * p; }
  double no_mean(double N, double p) const { return 1.0 + 0.45 * (N - 1.0) * (1.0 + 1e-6 * p); }
  double ros_mean(double N, double) const { return 1.0 - 0.2 * std::tanh(N - 1.0); }
  double lambda_mean(double N, double) const { return 0.75 + 0.2 * std::tanh(2.0 * (N - 1.0)); }
  double unloaded_area(double N, double) const { return 0.8e-4 * (1.0 + 0.1 * std::tanh(N - 1.0)); }
  // The FE sweep area at sweep pressure k of {0, 125, 250} mmHg: increasing in the sweep pressure, smooth in N, p_mean.
  double sweep_area(double N, double pm, int k) const {
    if (k == 0) return unloaded_area(N, pm);
    return unloaded_area(N, pm) + k * (0.6e-4 + 0.2e-4 * std::tanh(1.3 * (N - 1.0))) * (1.0 + 1e-6 * pm);
  }
};

// A complete table over no_ratio x mean_pressure for the given variants, with a one-element mesh and
// step-response weights at the N node closest to 1 (weights `w` on the standard rates).
inline table::TableData synthetic_table(const std::vector<double>& no_ratio, const std::vector<double>& mean_pressure,
                                        const std::vector<table::Variant>& variants, const Parameters& p,
                                        const std::vector<double>& w = {}) {
  SyntheticTruth T;
  table::TableData t;
  t.vasotone_version = "test";
  t.build_time = "2000-01-01T00:00:00Z";
  t.parameter_hash = table::parameter_hash(p);
  t.hashed_canonical = table::hashed_canonical(p);
  t.parameters_canonical = parameters_canonical(p, {});  // the hashed text is a subset of it (read_table checks)
  t.parameters_json = "{}";
  t.grid.no_ratio = no_ratio;
  t.grid.mean_pressure = mean_pressure;
  t.grid.variants = variants;
  t.mesh.nodes.resize(2, 4);
  t.mesh.nodes << 1e-3, 2e-3, 2e-3, 1e-3, 0, 0, 1e-3, 1e-3;
  t.mesh.elements.resize(4, 1);
  t.mesh.elements << 0, 1, 2, 3;
  t.mesh.tissue.assign(variants.size(), std::vector<int>{0});
  t.mesh.intima_nodes = {0, 3};
  t.mesh.n_circumferential = 1;
  t.mesh.n_radial = 1;
  t.mesh.n_radial_media = 1;
  t.n_sweep = 3;
  const int np = t.grid.num_points();
  t.points.resize(np);
  t.done.assign(np, 1);
  t.point_seconds.assign(np, 0.0);
  int j1 = 0;
  for (std::size_t j = 0; j < no_ratio.size(); ++j)
    if (std::abs(no_ratio[j] - 1) < std::abs(no_ratio[j1] - 1)) j1 = static_cast<int>(j);
  for (int i = 0; i < np; ++i) {
    const double N = t.grid.no_ratio[t.grid.no_of(i)], pm = t.grid.mean_pressure[t.grid.pressure_of(i)];
    table::PointData& P = t.points[i];
    P.c_no = P.c_ros = std::vector<double>(4, 1e-5 * N);
    P.lambda_a = P.lambda_s = {T.lambda_mean(N, pm)};
    P.sweep_pressure = {0.0, 125 * units::mmHg, 250 * units::mmHg};
    const double b = T.b(N, pm);
    P.fit = {T.a(N, pm), b, b / T.s(N, pm), T.d(N, pm)};
    P.sweep_area = {T.sweep_area(N, pm, 0), T.sweep_area(N, pm, 1), T.sweep_area(N, pm, 2)};
    P.media.no_ratio = T.no_mean(N, pm);
    P.media.ros_ratio = T.ros_mean(N, pm);
    P.media.lambda_a = T.lambda_mean(N, pm);
    P.unloaded_area = T.unloaded_area(N, pm);
    P.fit_rms = 1e-8;
    if (!w.empty() && t.grid.no_of(i) == j1) {
      P.has_transient = true;
      for (int k = 0; k < table::kTransientRates; ++k) P.transient_weights[k] = w[k];
    }
  }
  t.lines = table::coarse_surrogate_lines(t);
  return t;
}

inline std::string temp_path(const std::string& name) {
  return std::string("/tmp/vasotone_test_") + std::to_string(::getpid()) + "_" + name;
}

}  // namespace vasotone::testing
