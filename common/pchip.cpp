#include "common/pchip.h"

#include <cmath>

namespace vasotone {

void pchip_slopes(const double* x, const double* y, int n, double* d) {
  if (n == 1) {
    d[0] = 0.0;
    return;
  }
  auto delta = [&](int k) { return (y[k + 1] - y[k]) / (x[k + 1] - x[k]); };
  if (n == 2) {
    d[0] = d[1] = delta(0);
    return;
  }
  for (int k = 1; k < n - 1; ++k) {
    const double hl = x[k] - x[k - 1], hr = x[k + 1] - x[k], dl = delta(k - 1), dr = delta(k);
    if (dl * dr <= 0.0) {
      d[k] = 0.0;  // local extremum (or flat): zero slope keeps the interpolant inside the data
    } else {
      const double w1 = 2 * hr + hl, w2 = hr + 2 * hl;
      d[k] = (w1 + w2) / (w1 / dl + w2 / dr);
    }
  }
  // Three-point end slopes, limited so the end intervals stay shape-preserving.
  auto end = [](double h0, double h1, double d0, double d1) {
    double s = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (s * d0 <= 0.0)
      s = 0.0;
    else if (d0 * d1 < 0.0 && std::abs(s) > std::abs(3 * d0))
      s = 3 * d0;
    return s;
  };
  d[0] = end(x[1] - x[0], x[2] - x[1], delta(0), delta(1));
  d[n - 1] = end(x[n - 1] - x[n - 2], x[n - 2] - x[n - 3], delta(n - 2), delta(n - 3));
}

}  // namespace vasotone
