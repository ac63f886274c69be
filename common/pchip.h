#pragma once
// Shape-preserving piecewise cubic Hermite interpolation (PCHIP), shared by the table builder's surrogate-line
// refinement (offline/tables) and the runtime's table interpolation (runtime/local/table_interpolator.h).

namespace vasotone {

// PCHIP slopes d[k] of data y[k] at strictly increasing x[k], k = 0..n-1 (Fritsch-Butland interior
// harmonic mean, three-point shape-preserving end slopes as in Moler's pchip). n = 1: 0; n = 2: secant.
void pchip_slopes(const double* x, const double* y, int n, double* d);

// Cubic Hermite on [x0, x1] with values y0, y1 and slopes d0, d1.
inline double hermite(double x0, double x1, double y0, double y1, double d0, double d1, double x) {
  const double h = x1 - x0, t = (x - x0) / h, t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * h * d0 + (-2 * t3 + 3 * t2) * y1 + (t3 - t2) * h * d1;
}

}  // namespace vasotone
