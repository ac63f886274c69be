#pragma once
// A scalar problem F(x) = f(x), J = f'(x), in the interface of common/newton.h's NewtonSolver: the Newton layer's
// tests (tests/common/newton_test.cpp) and the FE policies' tests (tests/offline/fe/newton_policies_test.cpp).
#include <cmath>

#include <Eigen/Dense>

namespace vasotone_test {

using ScalarVector = Eigen::VectorXd;

template <class Fn, class Dfn>
struct Scalar {
  Fn f;
  Dfn df;
  double J = 0;
  bool finite_only = true;
  bool residual(const ScalarVector& x, ScalarVector& F) {
    F.resize(1);
    F[0] = f(x[0]);
    return std::isfinite(F[0]);
  }
  bool update_jacobian(const ScalarVector& x) {
    J = df(x[0]);
    return J != 0.0;
  }
  void solve(const ScalarVector& F, ScalarVector& dx) {
    dx.resize(1);
    dx[0] = -F[0] / J;
  }
  double norm(const ScalarVector& v) const { return v.lpNorm<Eigen::Infinity>(); }
};
template <class Fn, class Dfn>
Scalar<Fn, Dfn> scalar(Fn f, Dfn df) {
  return {f, df};
}
inline ScalarVector vec(double a) { return ScalarVector::Constant(1, a); }

}  // namespace vasotone_test
