#include "offline/calibration/calibration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <thread>

#include <nlopt.hpp>

#include "common/errors.h"
#include "common/pchip.h"
#include "common/stopwatch.h"
#include "common/units.h"
#include "common/worker_threads.h"
#include "offline/fe/cross_section_model.h"
#include "offline/sweep/pressure_sweep.h"

namespace vasotone::offline {

namespace {
using Clock = std::chrono::steady_clock;

// PCHIP of (x, y) at xq (x strictly increasing, xq within [x0, x_last]).
double pchip_at(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& d, double xq) {
  const int n = static_cast<int>(x.size());
  int k = static_cast<int>(std::upper_bound(x.begin(), x.end(), xq) - x.begin()) - 1;
  k = std::clamp(k, 0, n - 2);
  return hermite(x[k], x[k + 1], y[k], y[k + 1], d[k], d[k + 1], xq);
}
}  // namespace

// One curve's model and the warm starts of its last sweep.
struct CalibrationProblem::Slot {
  std::unique_ptr<CrossSectionModel> model;
  SweepWarmStarts warm;
  int cold_restarts = 0;
};

CalibrationProblem::CalibrationProblem(const Parameters& base, const CalibrationSpec& spec, const CalibrationData& data)
    : base_(base), spec_(spec), data_(data) {
  const int n = dimension();
  const int N = data_.num_points();
  if (N < n)
    throw InputError(data_.path + ":" + std::to_string(data_.last_line) + ": " + std::to_string(N) +
                     " data points for " + std::to_string(n) + " free parameters (need at least as many points)");
  for (const auto& f : spec_.parameters) {
    const std::string where = spec_.path + ": parameter '" + f.name + "'";
    std::vector<double> bv;
    for (const auto& k : f.keys) {
      bv.push_back(key_value(base_, k, where));
      if (f.factor && bv.back() == 0.0) throw InputError(where + ": factor of '" + k + "', whose base value is 0");
    }
    base_values_.push_back(bv);
    for (double v : {f.lower, f.upper}) {  // the bounds must be values the keys accept
      Parameters p = base_;
      for (std::size_t j = 0; j < f.keys.size(); ++j) {
        try {
          set_key_value(p, f.keys[j], f.factor ? v * bv[j] : v);
        } catch (const InputError& e) {
          throw InputError(where + ": bound " + std::to_string(v) + " is outside the key's range (" + e.what() + ")");
        }
      }
    }
  }
  for (const auto& [id, tone] : spec_.curves) {
    (void)tone;
    bool found = false;
    for (const auto& c : data_.curves) found = found || c.id == id;
    if (!found) throw InputError(spec_.path + ": [curves." + id + "]: no curve '" + id + "' in " + data_.path);
  }
  for (std::size_t c = 0; c < data_.curves.size(); ++c) {
    const DataCurve& dc = data_.curves[c];
    const bool in_spec = spec_.curves.count(dc.id) > 0;
    if (!std::isnan(dc.lambda_a) && in_spec)
      throw InputError(spec_.path + ": [curves." + dc.id + "]: the data gives this curve's lambda_a already");
    if (std::isnan(dc.lambda_a) && !in_spec)
      throw InputError(data_.path + ":" + std::to_string(dc.points.front().line) + ": curve '" + dc.id +
                       "' has no tone state: add a lambda_a column or [curves." + dc.id + "] to " + spec_.path);
    if (!(dc.points.back().pressure > 0))
      throw InputError(data_.path + ":" + std::to_string(dc.points.back().line) + ": curve '" + dc.id +
                       "' needs a point at a pressure > 0");
    slots_.push_back(std::make_unique<Slot>());
  }
  double sum = 0.0;
  for (const auto& c : data_.curves)
    for (const auto& pt : c.points) sum += pt.value * pt.value;
  scale_ = std::sqrt(sum / N);
  (void)start();  // start values inside the bounds
}

CalibrationProblem::~CalibrationProblem() = default;

std::vector<double> CalibrationProblem::start() const {
  std::vector<double> v;
  for (std::size_t i = 0; i < spec_.parameters.size(); ++i) {
    const FreeParameter& f = spec_.parameters[i];
    double s = f.start;
    if (std::isnan(s)) s = f.factor ? 1.0 : base_values_[i].front();
    if (s < f.lower || s > f.upper)
      throw InputError(spec_.path + ": parameter '" + f.name + "': start " + std::to_string(s) +
                       " (the base value) is outside [lower, upper]: give start");
    v.push_back(s);
  }
  return v;
}

std::vector<std::pair<std::string, double>> CalibrationProblem::key_values(const std::vector<double>& v) const {
  // In the order of first appearance; a key of several factors takes the product of them all.
  std::vector<std::pair<std::string, double>> out;
  for (std::size_t i = 0; i < spec_.parameters.size(); ++i) {
    const FreeParameter& f = spec_.parameters[i];
    for (std::size_t j = 0; j < f.keys.size(); ++j) {
      auto it = std::find_if(out.begin(), out.end(), [&](const auto& kv) { return kv.first == f.keys[j]; });
      if (it == out.end()) {
        out.emplace_back(f.keys[j], f.factor ? v[i] * base_values_[i][j] : v[i]);
      } else {
        it->second *= v[i];  // only factors share keys (checked by the spec)
      }
    }
  }
  return out;
}

Parameters CalibrationProblem::parameters_at(const std::vector<double>& v) const {
  Parameters p = base_;
  for (const auto& [k, x] : key_values(v)) set_key_value(p, k, x);
  return p;
}

double CalibrationProblem::lambda_a(int curve, const Parameters& p) const {
  const DataCurve& c = data_.curves[static_cast<std::size_t>(curve)];
  if (!std::isnan(c.lambda_a)) return c.lambda_a;
  const CurveTone& t = spec_.curves.at(c.id);
  if (!std::isnan(t.lambda_a)) return t.lambda_a;
  return t.tone == CurveToneState::Min   ? p.tone.lambda_min
         : t.tone == CurveToneState::Max ? p.tone.lambda_max
                                         : p.tone.lambda_basal;
}

double CalibrationProblem::to_unit(int i, double v) const {
  const FreeParameter& f = spec_.parameters[static_cast<std::size_t>(i)];
  if (f.log_scale) return std::log(v / f.lower) / std::log(f.upper / f.lower);
  return (v - f.lower) / (f.upper - f.lower);
}
double CalibrationProblem::from_unit(int i, double x) const {
  const FreeParameter& f = spec_.parameters[static_cast<std::size_t>(i)];
  x = std::clamp(x, 0.0, 1.0);
  if (f.log_scale) return f.lower * std::pow(f.upper / f.lower, x);
  return f.lower + x * (f.upper - f.lower);
}
double CalibrationProblem::to_theta(int i, double v) const {
  const FreeParameter& f = spec_.parameters[static_cast<std::size_t>(i)];
  return f.log_scale ? std::log(v) : v / (f.upper - f.lower);
}
double CalibrationProblem::from_theta(int i, double t) const {
  const FreeParameter& f = spec_.parameters[static_cast<std::size_t>(i)];
  return f.log_scale ? std::exp(t) : t * (f.upper - f.lower);
}

int CalibrationProblem::cold_restarts() const {
  int n = 0;
  for (const auto& s : slots_) n += s->cold_restarts;
  return n;
}
int CalibrationProblem::warm_points() const {
  int n = 0;
  for (const auto& s : slots_) n += s->warm.warm_points;
  return n;
}

// The sweep of curve c at p (warm, then cold on a fresh model) and the model at the data pressures.
void CalibrationProblem::solve_curve(int c, const Parameters& p, Evaluation& e) {
  Slot& s = *slots_[static_cast<std::size_t>(c)];
  const DataCurve& dc = data_.curves[static_cast<std::size_t>(c)];
  SweepParams sweep = p.sweep;
  sweep.max_pressure = dc.points.back().pressure;
  bool warm = false;
  if (s.model) {
    try {
      s.model->set_parameters(p);
      warm = true;
    } catch (const InputError&) {  // another mesh (a geometry key is free): a new model
      s.model.reset();
    }
  }
  auto fresh = [&] {
    s.model = std::make_unique<CrossSectionModel>(p);
    SweepWarmStarts counts;  // keep the counts, drop the warm starts of the old model
    counts.add_counts(s.warm);
    s.warm = std::move(counts);
  };
  if (!s.model) fresh();
  SweepResult r;
  try {
    r = pressure_sweep(*s.model, uniform_active_state(p, s.model->mesh(), lambda_a(c, p)), sweep, s.warm);
  } catch (const SolverError&) {
    if (!warm) {
      s.model.reset();
      throw;
    }
    ++s.cold_restarts;
    fresh();
    try {
      r = pressure_sweep(*s.model, uniform_active_state(p, s.model->mesh(), lambda_a(c, p)), sweep, s.warm);
    } catch (const SolverError&) {
      s.model.reset();
      throw;
    }
  }
  std::vector<double> y = r.area;
  if (data_.observable == Observable::Radius)
    for (double& a : y) a = std::sqrt(a / units::pi);  // Sect. 2.2.1: r = (A / pi)^(1/2)
  std::vector<double> d(y.size());
  pchip_slopes(r.pressure.data(), y.data(), static_cast<int>(y.size()), d.data());
  std::vector<double>& m = e.model[static_cast<std::size_t>(c)];
  m.clear();
  for (const auto& pt : dc.points) m.push_back(pchip_at(r.pressure, y, d, pt.pressure));
  e.grid_pressure[static_cast<std::size_t>(c)] = r.pressure;
  e.grid_value[static_cast<std::size_t>(c)] = y;
}

Evaluation CalibrationProblem::evaluate(const std::vector<double>& v) {
  const auto t0 = Clock::now();
  const Parameters p = parameters_at(v);
  const int nc = static_cast<int>(data_.curves.size());
  Evaluation e;
  e.model.resize(nc);
  e.grid_pressure.resize(nc);
  e.grid_value.resize(nc);
  std::vector<std::string> failure(nc);
  const int threads = std::max(1, std::min(spec_.optimizer.threads, nc));
  auto run = [&](int t) {
    for (int c = t; c < nc; c += threads) {
      try {
        solve_curve(c, p, e);
      } catch (const SolverError& ex) {  // a curve the model cannot follow: a failed evaluation, not an error
        failure[c] = "curve '" + data_.curves[c].id + "': " + ex.what();
      }
    }
  };
  // Any other exception ends its share and is rethrown here once every share has stopped (run_on_threads); a
  // share whose thread cannot be made runs on this thread.
  run_on_threads(threads, run, {});
  ++evaluations_;
  for (const auto& f : failure)
    if (!f.empty() && !e.failed) {
      e.failed = true;
      e.failure = f;
    }
  if (e.failed) {
    ++failures_;
    e.objective = failure_objective;
    e.seconds = seconds_since(t0);
    return e;
  }
  double sw = 0.0, swr = 0.0;
  for (int c = 0; c < nc; ++c) {
    double cw = 0.0, cwr = 0.0;
    const auto& pts = data_.curves[c].points;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const double den = spec_.residual == CalibrationResidual::Relative ? pts[k].value : scale_;
      const double r = (e.model[c][k] - pts[k].value) / den;
      e.residual.push_back(r);
      cw += pts[k].weight;
      cwr += pts[k].weight * r * r;
    }
    e.curve_rms.push_back(std::sqrt(cwr / cw));
    sw += cw;
    swr += cwr;
  }
  e.objective = swr / sw;
  if (!std::isfinite(sw) || !(sw > 0) || std::isnan(e.objective))
    throw SolverError("calibrate: the weighted objective overflowed (sum of weights " + std::to_string(sw) +
                      ", weighted sum of squares " + std::to_string(swr) + "): scale the weights down");
  e.seconds = seconds_since(t0);
  return e;
}

}  // namespace vasotone::offline
