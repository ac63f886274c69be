#pragma once
// Variance-based global sensitivity analysis (Sobol' indices) by Saltelli sampling:
//   - the design: a quasi-random Sobol' sequence (runtime/analysis/sobol.h) of dimension 2d, points 1..N (point 0 is
//     the corner 0, which an inverse normal CDF would send to -inf), gives the base matrices A (first d
//     columns) and B (last d), and A_B^i = A with column i from B; model runs f(A), f(B), f(A_B^i):
//     N (d + 2) runs, with the run index layout of SaltelliDesign::run_index;
//   - first-order index (Saltelli et al. 2010, Table 2 (b)):  S_i  = mean_j f(B)_j (f(A_B^i)_j - f(A)_j) / V,
//     with f(B) centred on the mean f0 of the 2N values f(A), f(B) (Sobol' 2001): the expectation is the same
//     (mean_j (f(A_B^i)_j - f(A)_j) -> 0), but an output whose mean is large against its spread (e.g. a ratio
//     near 1.3 varying by 0.05) no longer carries f0^2 Var(f(A_B^i) - f(A)) / N of noise;
//   - total index (Jansen 1999; Saltelli et al. 2010, Table 2 (f)): ST_i = mean_j (f(A)_j - f(A_B^i)_j)^2 / (2 V)
//     with V the variance of the 2N values f(A), f(B) (divisor 2N);
//   - confidence intervals: percentile bootstrap over the base rows j (resampled with replacement, the same
//     rows for every index), from a fixed-seed generator (SplitMix64), so the intervals are reproducible.
// Sobol' I.M. (2001), Math. Comput. Simul. 55:271-280; Saltelli A., Annoni P., Azzini I., Campolongo F., Ratto M., Tarantola S. (2010), Comput. Phys. Commun.
// 181:259-270; Jansen M.J.W. (1999), Comput. Phys. Commun. 117:35-43.
#include <cstdint>
#include <string>
#include <vector>

#include "common/choices.h"

namespace vasotone::sensitivity {

// A parameter's distribution; u in (0, 1) is mapped by the inverse CDF.
struct Distribution {
  using Kind = DistributionKind;  // "uniform" | "normal" | "log-uniform" (common/choices.h)
  Kind kind = Kind::Uniform;
  double a = 0, b = 1;  // uniform / log-uniform: low, high (log-uniform: 0 < low < high); normal: mean, sd > 0
  double from_unit(double u) const;
  std::string describe() const;  // "uniform(0, 1)"
};
// InputError naming `where` for bad bounds.
Distribution make_distribution(DistributionKind kind, double a, double b, const std::string& where);

// Inverse of the standard normal CDF (Acklam's rational approximation refined by one Halley step: |error|
// below 1e-15 relative), u in (0, 1).
double normal_quantile(double u);

struct SaltelliDesign {
  int d = 0;  // parameters
  int N = 0;  // base samples
  // Run r in 0..N(d+2): row j = r / (d+2), block k = r % (d+2): k = 0 A, k = 1 B, k = 2 + i A_B^i.
  // Runs are ordered row by row, so the first M rows are finished together and a row is the unit of
  // exclusion.
  int runs() const { return N * (d + 2); }
  static int run_index(int d, int row, int block) { return row * (d + 2) + block; }
  // The unit-cube point of run r (d values in (0, 1)).
  std::vector<double> unit_point(int run) const;
  std::vector<double> A, B;  // N x d, row-major, unit cube (filled by make_saltelli_design)
};
// The design for d parameters and N base samples; InputError if 2d > SobolSequence::kMaxDimension or N < 2.
SaltelliDesign make_saltelli_design(int d, int N);

struct Indices {
  std::vector<double> S1, ST;               // per parameter
  std::vector<double> S1_low, S1_high, ST_low, ST_high;  // bootstrap percentile interval
  double variance = 0;                      // V of the output
  double mean = 0;
  int rows = 0;                             // base rows used
};

struct EstimatorOptions {
  int bootstrap = 1000;          // resamples (0: no intervals, low = high = estimate)
  double confidence = 0.95;      // central interval
  std::uint64_t seed = 20100101; // bootstrap generator seed
};

// Indices from the run values y (size N(d+2), SaltelliDesign layout) over the rows with use[j] != 0 (all rows
// if use is empty). InputError if fewer than 2 rows are used or a used value is not finite; a zero output
// variance gives indices 0 (a constant output is explained by nothing).
Indices estimate(int d, int N, const std::vector<double>& y, const std::vector<char>& use, const EstimatorOptions& o);

// Point estimates on the given rows (the bootstrap's kernel): S1, ST into s1, st (size d).
void point_estimates(int d, const std::vector<double>& y, const std::vector<int>& rows, std::vector<double>& s1,
                     std::vector<double>& st, double* variance = nullptr, double* mean = nullptr);

// ---- analytic models (verification) ---------------------------------------------------------------------
// Ishigami & Homma (1990): y = sin x1 + a sin^2 x2 + b x3^4 sin x1, x_i ~ U(-pi, pi).
double ishigami(const double* x, double a = 7.0, double b = 0.1);
struct ExactIndices {
  std::vector<double> S1, ST;
};
ExactIndices ishigami_exact(double a = 7.0, double b = 0.1);
// Linear model y = sum c_i x_i with independent x_i of variances s_i^2: S1_i = ST_i = c_i^2 s_i^2 / sum.
ExactIndices linear_exact(const std::vector<double>& c, const std::vector<double>& variances);

// SplitMix64 (Steele, Lea & Flood 2014): the bootstrap's generator, identical on every platform.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next();
  int below(int n);  // uniform in 0..n-1 (exact: rejection)
};

}  // namespace vasotone::sensitivity
