// The sparse-direct wrapper (common/sparse_direct.h) and a Newton run on a sparse problem through it.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "common/newton.h"
#include "common/sparse_direct.h"

using namespace vasotone::nonlinear;

namespace {
// Tridiagonal tri(-1, d, -1) of size n.
Eigen::SparseMatrix<double> tridiagonal(int n, double d) {
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, d);
    if (i > 0) t.emplace_back(i, i - 1, -1.0);
    if (i + 1 < n) t.emplace_back(i, i + 1, -1.0);
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

// -u'' + u^3 = g on (0, 1), u(0) = u(1) = 0, central differences on n interior nodes; g from u* = sin(pi x), so
// the discrete solution is within O(h^2) of u*.
struct Bratu {
  int n;
  double h;
  Eigen::SparseMatrix<double> J;
  SparseDirect<> lu;
  explicit Bratu(int n_) : n(n_), h(1.0 / (n_ + 1)), J(tridiagonal(n_, 2.0)) {}
  double exact(int i) const { return std::sin(M_PI * (i + 1) * h); }
  bool residual(const Vector& u, Vector& F) {
    F.resize(n);
    for (int i = 0; i < n; ++i) {
      const double ul = i > 0 ? u[i - 1] : 0.0, ur = i + 1 < n ? u[i + 1] : 0.0, s = exact(i);
      F[i] = (2 * u[i] - ul - ur) / (h * h) + u[i] * u[i] * u[i] - (M_PI * M_PI * s + s * s * s);
    }
    return true;
  }
  bool update_jacobian(const Vector& u) {
    for (int i = 0; i < n; ++i) J.coeffRef(i, i) = 2.0 / (h * h) + 3 * u[i] * u[i];
    for (int i = 0; i + 1 < n; ++i) J.coeffRef(i, i + 1) = J.coeffRef(i + 1, i) = -1.0 / (h * h);
    return lu.factorize(J);
  }
  void solve(const Vector& F, Vector& dx) {
    lu.solve(F, dx);
    dx = -dx;
  }
  double norm(const Vector& v) const { return v.lpNorm<Eigen::Infinity>(); }
};
}  // namespace

TEST_CASE("SparseDirect: solves, analyses the pattern once, reports singular matrices", "[newton][sparse]") {
  SparseDirect<> lu;
  const int n = 50;
  Eigen::SparseMatrix<double> A = tridiagonal(n, 4.0);
  Vector x_true = Vector::LinSpaced(n, -1.0, 2.0), x;
  REQUIRE(lu.factorize(A));
  REQUIRE(lu.solve(A * x_true, x));
  REQUIRE((x - x_true).lpNorm<Eigen::Infinity>() < 1e-13);
  A = tridiagonal(n, 3.0);  // same pattern, new values: refactorized without a new analysis
  REQUIRE(lu.factorize(A));
  REQUIRE(lu.solve(A * x_true, x));
  REQUIRE((x - x_true).lpNorm<Eigen::Infinity>() < 1e-13);
  REQUIRE(lu.analyses() == 1);
  REQUIRE(lu.factorizations() == 2);
  // A zero row: singular.
  Eigen::SparseMatrix<double> S = tridiagonal(n, 4.0);
  for (int j = 0; j < n; ++j)
    if (S.coeff(3, j) != 0.0) S.coeffRef(3, j) = 0.0;
  REQUIRE_FALSE(lu.factorize(S));
  REQUIRE_FALSE(lu.valid());
  REQUIRE_FALSE(lu.solve(x_true, x));
}

TEST_CASE("SparseDirect in Newton: a discrete -u'' + u^3 = g converges quadratically to O(h^2)", "[newton][sparse]") {
  double err_prev = 0;
  for (int n : {31, 63}) {
    Bratu P(n);
    Vector u = Vector::Zero(n);
    NewtonSolver<FullStep, EveryIteration, ResidualTest> newton({20}, {}, {}, {1e-8});
    const Result r = newton.solve(P, u);
    REQUIRE(r.converged());
    REQUIRE(r.iterations <= 6);  // quadratic from u = 0 (u^3 is a mild perturbation of the Laplacian)
    REQUIRE(P.lu.analyses() == 1);
    double err = 0;
    for (int i = 0; i < n; ++i) err = std::max(err, std::fabs(u[i] - P.exact(i)));
    if (err_prev > 0) REQUIRE(std::log2(err_prev / err) == Approx(2.0).margin(0.15));
    err_prev = err;
  }
}
