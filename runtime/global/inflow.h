#pragma once
// Heart inflow Q_h(t) at the network inlet: the paper's cosine ejection pulse (Eq. 31) or one period of a
// measured waveform read from a CSV file. Both are periodic with period T_h.
#include <memory>
#include <string>
#include <vector>

#include "common/parameters.h"

namespace vasotone {

class Inflow {
 public:
  virtual ~Inflow() = default;
  virtual double flow(double t) const = 0;  // m^3/s
  virtual double period() const = 0;        // s
  double mean_flow() const;                 // over one period (numerical, exact for the pulse)
};

// Eq. 31: Q_a/2 [1 - cos(4 pi f (t - t0))] during the first half beat, 0 during filling; Q_a = 4 f V_h.
class CosinePulse : public Inflow {
 public:
  CosinePulse(double rate_hz, double stroke_volume);
  double flow(double t) const override;
  double period() const override { return 1.0 / rate_; }
  double amplitude() const { return amplitude_; }

 private:
  double rate_;
  double amplitude_;  // Q_a
};

// One period from CSV (header optional; columns t_s, Q_mL_per_s), linear interpolation, periodic.
// The period is the span of the t column (the first and last rows should carry the same flow).
class TabulatedInflow : public Inflow {
 public:
  static TabulatedInflow from_csv(const std::string& path);  // InputError on any malformed line
  TabulatedInflow(std::vector<double> t, std::vector<double> q);
  double flow(double t) const override;
  double period() const override { return t_.back() - t_.front(); }

 private:
  std::vector<double> t_, q_;
};

// The inflow the parameters ask for (CSV if heart.waveform_csv is set, else Eq. 31 at heart.rate_bpm).
std::unique_ptr<Inflow> make_inflow(const Parameters& p);

}  // namespace vasotone
