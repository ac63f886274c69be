#include "runtime/analysis/sensitivity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/errors.h"
#include "common/units.h"
#include "common/text.h"
#include "runtime/analysis/sobol.h"

namespace vasotone::sensitivity {

namespace {

// Type-7 quantile (linear between order statistics) of sorted values.
double quantile_sorted(const std::vector<double>& s, double q) {
  const double h = (static_cast<double>(s.size()) - 1) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, s.size() - 1);
  return s[lo] + (h - static_cast<double>(lo)) * (s[hi] - s[lo]);
}
}  // namespace

// ---- distributions ---------------------------------------------------------------------------------------
double normal_quantile(double u) {
  // Acklam (2003) rational approximation, then one Halley step on erfc.
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01,  -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double lo = 0.02425;
  double x;
  if (u < lo) {
    const double q = std::sqrt(-2 * std::log(u));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (u <= 1 - lo) {
    const double q = u - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    const double q = std::sqrt(-2 * std::log(1 - u));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - u;
  const double g = e * std::sqrt(2 * units::pi) * std::exp(x * x / 2);
  return x - g / (1 + x * g / 2);
}

double Distribution::from_unit(double u) const {
  switch (kind) {
    case Kind::Uniform: return a + (b - a) * u;
    case Kind::Normal: return a + b * normal_quantile(u);
    case Kind::LogUniform: return a * std::exp(std::log(b / a) * u);
  }
  return 0;
}

std::string Distribution::describe() const {
  switch (kind) {
    case Kind::Uniform: return "uniform(" + text::short_number(a) + ", " + text::short_number(b) + ")";
    case Kind::Normal: return "normal(mean " + text::short_number(a) + ", sd " + text::short_number(b) + ")";
    case Kind::LogUniform: return "log-uniform(" + text::short_number(a) + ", " + text::short_number(b) + ")";
  }
  return "";
}

Distribution make_distribution(DistributionKind kind, double a, double b, const std::string& where) {
  Distribution D;
  D.kind = kind;
  D.a = a;
  D.b = b;
  if (!std::isfinite(a) || !std::isfinite(b)) throw InputError(where + ": distribution bounds must be finite");
  switch (kind) {
    case DistributionKind::Uniform:
      if (!(b > a)) throw InputError(where + ": uniform needs low < high, got " + text::short_number(a) + ", " + text::short_number(b));
      break;
    case DistributionKind::LogUniform:
      if (!(a > 0 && b > a))
        throw InputError(where + ": log-uniform needs 0 < low < high, got " + text::short_number(a) + ", " + text::short_number(b));
      break;
    case DistributionKind::Normal:
      if (!(b > 0)) throw InputError(where + ": normal needs sd > 0, got " + text::short_number(b));
      break;
  }
  return D;
}

// ---- design ----------------------------------------------------------------------------------------------
SaltelliDesign make_saltelli_design(int d, int N) {
  if (d < 1 || 2 * d > SobolSequence::kMaxDimension)
    throw InputError("sensitivity: 1.." + std::to_string(SobolSequence::kMaxDimension / 2) +
                     " parameters supported (Sobol' dimension 2d), got " + std::to_string(d));
  if (N < 2) throw InputError("sensitivity.base_samples must be >= 2, got " + std::to_string(N));
  SaltelliDesign D;
  D.d = d;
  D.N = N;
  D.A.resize(static_cast<std::size_t>(N) * d);
  D.B.resize(static_cast<std::size_t>(N) * d);
  SobolSequence s(2 * d);
  std::vector<double> x(2 * static_cast<std::size_t>(d));
  s.next(x.data());  // skip point 0 (the corner u = 0)
  for (int j = 0; j < N; ++j) {
    s.next(x.data());
    std::copy(x.begin(), x.begin() + d, D.A.begin() + static_cast<std::ptrdiff_t>(j) * d);
    std::copy(x.begin() + d, x.end(), D.B.begin() + static_cast<std::ptrdiff_t>(j) * d);
  }
  return D;
}

std::vector<double> SaltelliDesign::unit_point(int run) const {
  const int j = run / (d + 2), k = run % (d + 2);
  const double* a = &A[static_cast<std::size_t>(j) * d];
  const double* b = &B[static_cast<std::size_t>(j) * d];
  std::vector<double> u(a, a + d);
  if (k == 1) u.assign(b, b + d);
  if (k >= 2) u[k - 2] = b[k - 2];
  return u;
}

// ---- estimators ------------------------------------------------------------------------------------------
void point_estimates(int d, const std::vector<double>& y, const std::vector<int>& rows, std::vector<double>& s1,
                     std::vector<double>& st, double* variance, double* mean) {
  const int m = d + 2;
  const double n = static_cast<double>(rows.size());
  double sum = 0;
  for (int j : rows) sum += y[static_cast<std::size_t>(j) * m] + y[static_cast<std::size_t>(j) * m + 1];
  const double mu = sum / (2 * n);
  double V = 0;
  for (int j : rows) {
    const double fa = y[static_cast<std::size_t>(j) * m] - mu, fb = y[static_cast<std::size_t>(j) * m + 1] - mu;
    V += fa * fa + fb * fb;
  }
  V /= 2 * n;
  s1.assign(d, 0.0);
  st.assign(d, 0.0);
  if (variance) *variance = V;
  if (mean) *mean = mu;
  if (!(V > 0)) return;
  for (int i = 0; i < d; ++i) {
    double a1 = 0, at = 0;
    for (int j : rows) {
      const double* r = &y[static_cast<std::size_t>(j) * m];
      a1 += (r[1] - mu) * (r[2 + i] - r[0]);  // f_B centred: same expectation, no variance from the mean
      at += (r[0] - r[2 + i]) * (r[0] - r[2 + i]);
    }
    s1[i] = a1 / n / V;
    st[i] = at / (2 * n) / V;
  }
}

Indices estimate(int d, int N, const std::vector<double>& y, const std::vector<char>& use, const EstimatorOptions& o) {
  if (y.size() != static_cast<std::size_t>(N) * (d + 2)) throw InputError("sensitivity: run values of another design");
  std::vector<int> rows;
  for (int j = 0; j < N; ++j)
    if (use.empty() || use[j]) {
      for (int k = 0; k < d + 2; ++k)
        if (!std::isfinite(y[static_cast<std::size_t>(j) * (d + 2) + k]))
          throw InputError("sensitivity: run " + std::to_string(j * (d + 2) + k) + " has a non-finite output");
      rows.push_back(j);
    }
  if (rows.size() < 2) throw InputError("sensitivity: fewer than 2 base rows left to estimate from");
  Indices I;
  I.rows = static_cast<int>(rows.size());
  point_estimates(d, y, rows, I.S1, I.ST, &I.variance, &I.mean);
  bool finite = std::isfinite(I.variance) && std::isfinite(I.mean);
  for (int i = 0; i < d; ++i) finite = finite && std::isfinite(I.S1[i]) && std::isfinite(I.ST[i]);
  if (!finite) {  // finite values whose squares (or sums) overflow: no index can be estimated from them
    double big = 0;
    for (int j : rows)
      for (int k = 0; k < d + 2; ++k) big = std::max(big, std::abs(y[static_cast<std::size_t>(j) * (d + 2) + k]));
    throw SolverError("the mean or variance overflows (values up to " + text::short_number(big) + ", variance " + text::short_number(I.variance) +
                      "): rescale the output (e.g. other units)");
  }
  I.S1_low = I.S1_high = I.S1;
  I.ST_low = I.ST_high = I.ST;
  if (o.bootstrap <= 0) return I;
  SplitMix64 rng{o.seed};
  std::vector<std::vector<double>> b1(d), bt(d);
  std::vector<int> pick(rows.size());
  std::vector<double> s1, st;
  for (int r = 0; r < o.bootstrap; ++r) {
    for (auto& p : pick) p = rows[static_cast<std::size_t>(rng.below(static_cast<int>(rows.size())))];
    point_estimates(d, y, pick, s1, st);
    for (int i = 0; i < d; ++i) {
      b1[i].push_back(s1[i]);
      bt[i].push_back(st[i]);
    }
  }
  const double lo = (1 - o.confidence) / 2, hi = 1 - lo;
  for (int i = 0; i < d; ++i) {
    std::sort(b1[i].begin(), b1[i].end());
    std::sort(bt[i].begin(), bt[i].end());
    I.S1_low[i] = quantile_sorted(b1[i], lo);
    I.S1_high[i] = quantile_sorted(b1[i], hi);
    I.ST_low[i] = quantile_sorted(bt[i], lo);
    I.ST_high[i] = quantile_sorted(bt[i], hi);
  }
  return I;
}

// ---- analytic models -------------------------------------------------------------------------------------
double ishigami(const double* x, double a, double b) {
  const double s2 = std::sin(x[1]);
  return std::sin(x[0]) + a * s2 * s2 + b * std::pow(x[2], 4) * std::sin(x[0]);
}

ExactIndices ishigami_exact(double a, double b) {
  const double pi4 = std::pow(units::pi, 4), pi8 = pi4 * pi4;
  const double V1 = 0.5 * std::pow(1 + b * pi4 / 5, 2);
  const double V2 = a * a / 8;
  const double V13 = b * b * pi8 * (1.0 / 18 - 1.0 / 50);
  const double V = V1 + V2 + V13;
  return {{V1 / V, V2 / V, 0.0}, {(V1 + V13) / V, V2 / V, V13 / V}};
}

ExactIndices linear_exact(const std::vector<double>& c, const std::vector<double>& variances) {
  double V = 0;
  for (std::size_t i = 0; i < c.size(); ++i) V += c[i] * c[i] * variances[i];
  ExactIndices e;
  for (std::size_t i = 0; i < c.size(); ++i) e.S1.push_back(c[i] * c[i] * variances[i] / V);
  e.ST = e.S1;
  return e;
}

std::uint64_t SplitMix64::next() {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

int SplitMix64::below(int n) {
  // Rejection of the top partial block: exactly uniform.
  const std::uint64_t m = static_cast<std::uint64_t>(n), threshold = (0 - m) % m;
  for (;;) {
    const std::uint64_t r = next();
    if (r >= threshold) return static_cast<int>(r % m);
  }
}

}  // namespace vasotone::sensitivity
