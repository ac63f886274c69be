// Table-versus-full-model comparison (runtime/analysis/consistency.h, docs/consistency.md).
#include "runtime/analysis/consistency.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include "common/errors.h"
#include "common/units.h"
#include "runtime/output/columns.h"

namespace vasotone::consistency {

namespace {

// The slow-time columns of a run are the output's (runtime/output/columns.h kSlowColumns: the `vasotone run --json`
// step keys); tests/verification/consistency checks that the keys are the run's.
constexpr std::size_t kNumSlowColumns = std::size(kSlowColumns);

// Thresholds (docs/consistency.md; the reasons in runtime/analysis/consistency.h).
constexpr double kPressure = 0.005, kRadius = 0.005, kTawss = 0.01, kTawssSteady = 0.002, kChemistry = 0.01,
                 kTone = 0.01, kFlow = 0.01, kResistance = 0.02, kCompliance = 0.02;

}  // namespace

const std::vector<QuantitySpec>& slow_quantities() {
  static const std::vector<QuantitySpec> q = {
      {"p_mean_mmHg", kPressure, kPressure, "pressure"},
      {"pulse_pressure_mmHg", kPressure, kPressure, "pressure"},
      {"tawss_Pa", kTawss, kTawssSteady, "tawss"},
      {"r_mean_mm", kRadius, kRadius, "radius"},
      {"r_unloaded_mm", kRadius, kRadius, "radius"},
      {"no_endothelial_ratio", kChemistry, kChemistry, "chemistry"},
      {"no_media_mean_ratio", kChemistry, kChemistry, "chemistry"},
      {"ros_media_mean_ratio", kChemistry, kChemistry, "chemistry"},
      {"lambda_a_media_mean", kTone, kTone, "tone"},
      {"R_mmHg_s_per_mL", kResistance, kResistance, "hemodynamics"},
      {"C_mL_per_mmHg", kCompliance, kCompliance, "hemodynamics"},
      {"tau_b_Pa", kTawss, kTawssSteady, "tawss"},
  };
  return q;
}

const std::vector<QuantitySpec>& waveform_quantities() {
  static const std::vector<QuantitySpec> q = {
      {"p_mmHg", kPressure, kPressure, "pressure"},
      {"q_mL_per_s", kFlow, kFlow, "hemodynamics"},
      {"r_mm", kRadius, kRadius, "radius"},
      {"tau_Pa", kTawss, kTawss, "tawss"},
  };
  return q;
}

RunRecord record_run(const ScenarioResult& r, Network net) {
  RunRecord rec;
  rec.scenario = r.name;
  rec.complete = r.complete;
  rec.failure = r.failure;
  rec.tau_b = r.tau_b;
  rec.segments = r.active;
  const std::size_t ns = r.active.size();
  rec.slow.assign(ns, std::vector<std::vector<double>>(kNumSlowColumns));
  std::vector<int> index(ns, -1);
  for (std::size_t s = 0; s < ns; ++s)
    for (std::size_t j = 0; j < net.segment_names().size(); ++j)
      if (net.segment_names()[j] == r.active[s]) index[s] = static_cast<int>(j);
  for (const SlowStep& step : r.steps) {
    // A failed step is kept in the result with its partial data; it is not compared.
    if (step.segments.size() != ns) continue;
    rec.t_min.push_back(step.t / units::minute);
    for (std::size_t s = 0; s < ns; ++s)
      for (std::size_t q = 0; q < kNumSlowColumns; ++q)
        rec.slow[s][q].push_back(kSlowColumns[q].value(step.segments[s]) * kSlowColumns[q].scale);
    const PeriodicSolution& sol = step.global;
    std::vector<std::array<std::vector<double>, 4>> seg(ns);
    for (std::size_t s = 0; s < ns; ++s) {
      if (index[s] < 0) throw InputError("consistency: active segment '" + r.active[s] + "' is not in the network");
      net.set_surrogate(index[s],
                        step.segments[s].surrogate);  // the law this step's waveforms were solved with
      // The waveforms compared are the first four output columns (kWaveColumns: p, q, r, tau).
      WaveColumns w = waveform_columns(net, sol, index[s]);
      for (std::size_t c = 0; c < seg[s].size(); ++c) seg[s][c] = std::move(w[c]);
    }
    rec.fast.push_back(std::move(seg));
    rec.t_s.push_back(sol.t);
  }
  return rec;
}

double series_difference(const std::vector<double>& a, const std::vector<double>& b, std::size_t* at) {
  double scale = 0;
  for (double x : b) scale = std::max(scale, std::abs(x));
  const double floor = kSlowScaleFloor * scale;
  double worst = 0;
  std::size_t where = 0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    const double den = std::max(std::abs(b[k]), floor);
    const double e = den > 0 ? std::abs(a[k] - b[k]) / den : (a[k] == b[k] ? 0.0 : INFINITY);
    if (!(e <= worst)) {  // also catches NaN
      worst = std::isnan(e) ? INFINITY : e;
      where = k;
    }
  }
  if (at) *at = where;
  return worst;
}

double waveform_difference(const std::vector<double>& a, const std::vector<double>& b, std::size_t* at) {
  double scale = 0;
  for (double x : b) scale = std::max(scale, std::abs(x));
  double worst = 0;
  std::size_t where = 0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    const double d = std::abs(a[k] - b[k]);
    if (!(d <= worst)) {
      worst = std::isnan(d) ? INFINITY : d;
      where = k;
    }
  }
  if (at) *at = where;
  if (worst == 0) return 0;
  return scale > 0 ? worst / scale : INFINITY;
}

const QuantityResult* RunComparison::worst() const {
  const QuantityResult* w = nullptr;
  for (const auto& q : quantities)
    if (!w || q.max_rel / q.threshold > w->max_rel / w->threshold) w = &q;
  return w;
}

RunComparison compare_runs(const RunRecord& a, const RunRecord& b) {
  RunComparison c;
  c.scenario = b.scenario;
  auto fail = [&](const std::string& why) {
    c.failure = why;
    c.pass = false;
    return c;
  };
  if (!a.complete) return fail("the table run is incomplete: " + a.failure);
  if (!b.complete) return fail("the full run is incomplete: " + b.failure);
  if (a.segments != b.segments) return fail("the runs have different active segments");
  if (a.t_min != b.t_min)
    return fail("the runs have different slow steps (" + std::to_string(a.t_min.size()) + " vs " +
                std::to_string(b.t_min.size()) + ")");
  c.steady = b.t_min.size() == 1;
  const auto& slow = slow_quantities();
  const auto& wave = waveform_quantities();
  c.pass = true;
  auto add = [&](QuantityResult q) {
    q.pass = q.max_rel <= q.threshold;
    c.pass = c.pass && q.pass;
    c.quantities.push_back(std::move(q));
  };
  for (std::size_t s = 0; s < b.segments.size(); ++s) {
    for (std::size_t q = 0; q + 1 < slow.size(); ++q) {  // the last one, tau_b, is per run
      QuantityResult r;
      r.key = slow[q].key;
      r.segment = b.segments[s];
      r.kind = "slow";
      r.threshold = c.steady ? slow[q].steady_threshold : slow[q].threshold;
      std::size_t k = 0;
      r.max_rel = series_difference(a.slow[s][q], b.slow[s][q], &k);
      r.at_t_min = b.t_min[k];
      r.table_value = a.slow[s][q][k];
      r.full_value = b.slow[s][q][k];
      add(r);
    }
    for (std::size_t w = 0; w < wave.size(); ++w) {
      QuantityResult r;
      r.key = wave[w].key;
      r.segment = b.segments[s];
      r.kind = "waveform";
      r.threshold = c.steady ? wave[w].steady_threshold : wave[w].threshold;
      for (std::size_t k = 0; k < b.fast.size(); ++k) {
        const auto& xa = a.fast[k][s][w];
        const auto& xb = b.fast[k][s][w];
        if (xa.size() != xb.size() || a.t_s[k] != b.t_s[k])
          return fail("the runs sample the beats of step " + std::to_string(k) + " at different times");
        std::size_t n = 0;
        const double e = waveform_difference(xa, xb, &n);
        if (k == 0 || !(e <= r.max_rel)) {
          r.max_rel = e;
          r.at_t_min = b.t_min[k];
          r.at_t_s = xb.empty() ? 0.0 : b.t_s[k][n];
          r.table_value = xa.empty() ? 0.0 : xa[n];
          r.full_value = xb.empty() ? 0.0 : xb[n];
        }
      }
      add(r);
    }
  }
  QuantityResult tb;
  tb.key = slow.back().key;
  tb.kind = "slow";
  tb.threshold = c.steady ? slow.back().steady_threshold : slow.back().threshold;
  tb.max_rel = series_difference({a.tau_b}, {b.tau_b});
  tb.table_value = a.tau_b;
  tb.full_value = b.tau_b;
  add(tb);
  return c;
}

// ---- point checks -----------------------------------------------------------------------------------
namespace {
struct SplitMix64 {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
};
double off_grid(SplitMix64& g, const std::vector<double>& axis) {
  if (axis.size() < 2) return axis.empty() ? 0.0 : axis.front();
  const int j = g.below(static_cast<int>(axis.size()) - 1);
  const double u = 0.1 + 0.8 * g.uniform();
  return axis[j] + u * (axis[j + 1] - axis[j]);
}
}  // namespace

std::vector<PointQuery> draw_points(const std::vector<double>& no_axis, const std::vector<double>& pressure_axis,
                                    int n_variants, int K, std::uint64_t seed) {
  SplitMix64 g{seed};
  std::vector<PointQuery> out;
  for (int i = 0; i < K; ++i) {
    PointQuery q;
    q.variant = n_variants > 1 ? g.below(n_variants) : 0;
    q.no_ratio = off_grid(g, no_axis);
    q.mean_pressure = off_grid(g, pressure_axis);
    out.push_back(q);
  }
  return out;
}

PointResult compare_point(const LocalResponse& t, const LocalResponse& f, const std::vector<double>& pressures,
                          const PointThresholds& th) {
  PointResult r;
  for (double p : pressures) {
    const double e = std::abs(t.surrogate.area(p) / f.surrogate.area(p) - 1);
    if (!(e <= r.area_max_rel)) {
      r.area_max_rel = std::isnan(e) ? INFINITY : e;
      r.area_at_p = p;
    }
  }
  auto rel = [](double x, double ref) { return ref != 0 ? std::abs(x / ref - 1) : (x == 0 ? 0.0 : INFINITY); };
  r.unloaded_radius_rel = rel(t.unloaded_radius, f.unloaded_radius);
  r.no_rel = rel(t.media.no_ratio, f.media.no_ratio);
  r.ros_rel = rel(t.media.ros_ratio, f.media.ros_ratio);
  r.lambda_rel = rel(t.media.lambda_a, f.media.lambda_a);
  r.a_rel = rel(t.surrogate.coefficients.a, f.surrogate.coefficients.a);
  r.d_rel = rel(t.surrogate.coefficients.d, f.surrogate.coefficients.d);
  r.s_rel = rel(t.surrogate.coefficients.b / t.surrogate.coefficients.c, f.surrogate.coefficients.b / f.surrogate.coefficients.c);
  r.c_rel = rel(t.surrogate.coefficients.c, f.surrogate.coefficients.c);
  r.b_abs = std::abs(t.surrogate.coefficients.b - f.surrogate.coefficients.b);
  r.pass = r.area_max_rel <= th.area && r.unloaded_radius_rel <= th.unloaded_radius && r.no_rel <= th.media_mean &&
           r.ros_rel <= th.media_mean && r.lambda_rel <= th.media_mean;
  return r;
}

}  // namespace vasotone::consistency
