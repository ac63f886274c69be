#pragma once
// Sobol' low-discrepancy sequence in base 2 (Bratley & Fox 1988, Algorithm 659, Gray-code order of
// Antonov & Saleev 1979) with the direction numbers of Joe & Kuo (2008), file new-joe-kuo-6.21201
// ("search criterion D(6)", good two-dimensional projections), embedded for the first kMaxDimension
// dimensions. Dimension 1 is the van der Corput sequence. Points are x_k = k-th point, k = 0, 1, 2, ...
// with x_0 = 0; 32-bit resolution (x in [0, 1 - 2^-32]).
#include <cstdint>
#include <vector>

namespace vasotone {

class SobolSequence {
 public:
  static constexpr int kMaxDimension = 128;
  static constexpr int kBits = 32;
  // InputError if dimension < 1 or > kMaxDimension.
  explicit SobolSequence(int dimension);
  int dimension() const { return dim_; }
  // Point k (0-based index in the Gray-code order, x_0 = 0) into x[0..dimension).
  void point(std::uint64_t k, double* x) const;
  // The next point of the sequence (starting at x_0) into x; returns its index.
  std::uint64_t next(double* x);

 private:
  int dim_;
  std::vector<std::uint32_t> v_;  // direction numbers v_[j * kBits + b], scaled by 2^32
  std::vector<std::uint32_t> state_;
  std::uint64_t index_ = 0;
};

}  // namespace vasotone
