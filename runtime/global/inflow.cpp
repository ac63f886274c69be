#include "runtime/global/inflow.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "common/input_file.h"
#include "common/units.h"

namespace vasotone {

double Inflow::mean_flow() const {
  const int n = 20000;
  const double T = period();
  double s = 0;
  for (int i = 0; i < n; ++i) s += flow((i + 0.5) * T / n);
  return s / n;
}

CosinePulse::CosinePulse(double rate_hz, double stroke_volume)
    : rate_(rate_hz), amplitude_(4.0 * rate_hz * stroke_volume) {}

double CosinePulse::flow(double t) const {
  const double T = 1.0 / rate_;
  double tau = std::fmod(t, T);
  if (tau < 0) tau += T;
  if (tau >= 0.5 * T) return 0.0;
  return 0.5 * amplitude_ * (1.0 - std::cos(4.0 * units::pi * rate_ * tau));
}

TabulatedInflow::TabulatedInflow(std::vector<double> t, std::vector<double> q) : t_(std::move(t)), q_(std::move(q)) {}

double TabulatedInflow::flow(double t) const {
  const double T = period();
  double tau = std::fmod(t - t_.front(), T);
  if (tau < 0) tau += T;
  tau += t_.front();
  std::size_t lo = 0, hi = t_.size() - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (t_[mid] <= tau ? lo : hi) = mid;
  }
  const double w = (tau - t_[lo]) / (t_[hi] - t_[lo]);
  return (1 - w) * q_[lo] + w * q_[hi];
}

TabulatedInflow TabulatedInflow::from_csv(const std::string& path) {
  std::istringstream in(read_bounded_file(path, "heart.waveform_csv", kMaxCsvBytes));
  std::vector<double> t, q;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string a, b, extra;
    if (!std::getline(ss, a, ',') || !std::getline(ss, b, ',')) {
      throw InputError(path + ":" + std::to_string(lineno) + ": expected two comma-separated columns t_s, Q_mL_per_s");
    }
    double tv, qv;
    try {
      std::size_t ia, ib;
      tv = std::stod(a, &ia);
      qv = std::stod(b, &ib);
      if (a.find_first_not_of(" \t", ia) != std::string::npos || b.find_first_not_of(" \t", ib) != std::string::npos)
        throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      if (t.empty() && lineno == 1) continue;  // header line
      throw InputError(path + ":" + std::to_string(lineno) + ": not a number in '" + sanitised_excerpt(line) + "'");
    }
    if (!std::isfinite(tv) || !std::isfinite(qv))
      throw InputError(path + ":" + std::to_string(lineno) + ": non-finite value");
    if (!t.empty() && !(tv > t.back()))
      throw InputError(path + ":" + std::to_string(lineno) + ": time must increase strictly");
    t.push_back(tv);
    q.push_back(qv * units::mL_per_s);
  }
  if (t.size() < 2) throw InputError(path + ": need at least two data rows (t_s, Q_mL_per_s)");
  double volume = 0;  // trapezoid over the period
  for (std::size_t k = 1; k < t.size(); ++k) volume += 0.5 * (q[k] + q[k - 1]) * (t[k] - t[k - 1]);
  if (!(volume > 0))
    throw InputError(path + ": the flow's cycle mean is " + std::to_string(volume / (t.back() - t.front()) / units::mL_per_s) +
                     " mL/s: the heart must pump forward (backflow in part of the cycle is fine)");
  return TabulatedInflow(std::move(t), std::move(q));
}

std::unique_ptr<Inflow> make_inflow(const Parameters& p) {
  if (!p.heart.waveform_csv.empty())
    return std::make_unique<TabulatedInflow>(TabulatedInflow::from_csv(p.heart.waveform_csv));
  return std::make_unique<CosinePulse>(p.heart.rate, p.heart.stroke_volume);
}

}  // namespace vasotone
