// small_lu_solve_negated (runtime/global/small_lu_solve.h) against Eigen's PartialPivLU::solve, bit for bit.
#include <catch2/catch.hpp>

#include <random>

#include "runtime/global/small_lu_solve.h"

using namespace vasotone;

TEST_CASE("small LU solve: bit for bit Eigen's lu.solve(-F) for n = 1..20, pivoting and zero entries included") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 1; n <= 20; ++n)
    for (int trial = 0; trial < 50; ++trial) {
      Eigen::MatrixXd A(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) A(i, j) = u(rng) * (trial % 3 == 0 ? 1e3 : 1.0);
      A.diagonal().array() += (trial % 2 == 0) ? 0.0 : 1.0 + n;  // odd trials diagonally dominant, even ones pivot
      Eigen::VectorXd F(n);
      for (int i = 0; i < n; ++i) F[i] = (trial % 5 == 0 && i % 2 == 0) ? 0.0 : u(rng);  // zeros: the skipped columns
      const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A);
      const Eigen::VectorXd ref = lu.solve(-F);
      Eigen::VectorXd x;
      small_lu_solve_negated(lu, F, x);
      REQUIRE(x.size() == n);
      for (int i = 0; i < n; ++i) REQUIRE(x[i] == ref[i]);  // exact equality: the same operations in the same order
      CHECK((A * x + F).lpNorm<Eigen::Infinity>() <=
            1e-8 * (1.0 + A.lpNorm<Eigen::Infinity>() * x.lpNorm<Eigen::Infinity>()));
    }
}
