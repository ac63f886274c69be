#include "common/surrogate.h"

#include <algorithm>
#include <string>

#include "common/errors.h"
#include "common/pchip.h"

namespace vasotone {

std::shared_ptr<const PchipArea> PchipArea::make(const std::vector<double>& p, const std::vector<double>& A,
                                                 const char* what) {
  const std::string w = what;
  if (p.size() != A.size() || p.size() < 2)
    throw InputError(w + ": the pressure-area law needs >= 2 (p, A) points of equal count, got " +
                     std::to_string(p.size()) + " pressures and " + std::to_string(A.size()) + " areas");
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!std::isfinite(p[k]) || !std::isfinite(A[k]))
      throw InputError(w + ": non-finite sweep point " + std::to_string(k));
    if (k > 0 && !(p[k] > p[k - 1]))
      throw InputError(w + ": sweep pressures not strictly increasing at point " + std::to_string(k));
    if (k > 0 && A[k] < A[k - 1])
      throw InputError(w + ": lumen area decreases with pressure at sweep point " + std::to_string(k) +
                       " (the pressure-area law must be monotone)");
  }
  auto law = std::make_shared<PchipArea>(Token{});
  const int n = static_cast<int>(p.size());
  law->n_ = n;
  law->v_.resize(3 * p.size());
  std::copy(p.begin(), p.end(), law->v_.begin());
  std::copy(A.begin(), A.end(), law->v_.begin() + n);
  pchip_slopes(law->v_.data(), law->v_.data() + n, n, law->v_.data() + 2 * n);
  return law;
}

void PchipArea::evaluate(double x, double& A, double& dA, double& d2A) const {
  const double *P = v_.data(), *Y = P + n_, *D = Y + n_;
  if (x <= P[0] || x >= P[n_ - 1]) {  // linear continuation: C^1 at the ends
    const int k = x <= P[0] ? 0 : n_ - 1;
    A = Y[k] + D[k] * (x - P[k]);
    dA = D[k];
    d2A = 0.0;
    return;
  }
  int j = hint_.load(std::memory_order_relaxed);
  if (!(j >= 0 && j + 1 < n_ && P[j] <= x && x < P[j + 1])) {
    j = static_cast<int>(std::upper_bound(P, P + n_, x) - P) - 1;  // the last P[j] <= x (x < P[n_ - 1] here)
    hint_.store(j, std::memory_order_relaxed);
  }
  const double h = P[j + 1] - P[j], t = (x - P[j]) / h, t2 = t * t, t3 = t2 * t;
  const double y0 = Y[j], y1 = Y[j + 1], m0 = h * D[j], m1 = h * D[j + 1];
  A = (2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * y1 + (t3 - t2) * m1;
  dA = ((6 * t2 - 6 * t) * y0 + (3 * t2 - 4 * t + 1) * m0 + (-6 * t2 + 6 * t) * y1 + (3 * t2 - 2 * t) * m1) / h;
  d2A = ((12 * t - 6) * y0 + (6 * t - 4) * m0 + (-12 * t + 6) * y1 + (6 * t - 2) * m1) / (h * h);
}

Surrogate make_area_law(const Surrogate& fit, const std::vector<double>& p, const std::vector<double>& A,
                        SurrogateLaw law, const char* what) {
  Surrogate s = fit;
  s.pchip.reset();
  if (!p.empty()) {
    s.p_lo = p.front();
    s.p_hi = p.back();
  }
  switch (law) {
    case SurrogateLaw::Pchip: s.pchip = PchipArea::make(p, A, what); break;
    case SurrogateLaw::Eq27: break;
  }
  return s;
}

}  // namespace vasotone
