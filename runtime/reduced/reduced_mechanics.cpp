#include "runtime/reduced/reduced_mechanics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/dense_svd.h"
#include "common/errors.h"

namespace vasotone {

namespace {
double tps(double r) { return r > 0 ? r * r * std::log(r) : 0.0; }

Eigen::VectorXd gather(const std::vector<int>& elements, const std::vector<double>& field) {
  Eigen::VectorXd x(static_cast<int>(elements.size()));
  for (std::size_t i = 0; i < elements.size(); ++i) {
    if (elements[i] < 0 || static_cast<std::size_t>(elements[i]) >= field.size())
      throw InputError("reduced mechanics: lambda_a field has " + std::to_string(field.size()) +
                       " values, the map needs element " + std::to_string(elements[i]));
    x[static_cast<int>(i)] = field[static_cast<std::size_t>(elements[i])];
  }
  return x;
}

double nearest(const Eigen::MatrixXd& C, const Eigen::VectorXd& xi, int skip) {
  double d = std::numeric_limits<double>::infinity();
  for (int c = 0; c < C.rows(); ++c)
    if (c != skip) d = std::min(d, (C.row(c).transpose() - xi).norm());
  return d;
}
}  // namespace

LambdaAreaMap::Answer LambdaAreaMap::evaluate(const std::vector<double>& field) const {
  const Eigen::VectorXd z = gather(elements, field) - mean;
  const Eigen::VectorXd xi_raw = modes.transpose() * z;
  Answer a;
  a.residual = (z - modes * xi_raw).lpNorm<Eigen::Infinity>();
  const Eigen::VectorXd xi = xi_raw / length_scale;
  a.values = poly_weights.row(0).transpose();
  a.values += poly_weights.bottomRows(xi.size()).transpose() * xi;
  for (int c = 0; c < centers.rows(); ++c)
    a.values += tps((centers.row(c).transpose() - xi).norm()) * rbf_weights.row(c).transpose();
  a.center_distance = nearest(centers, xi, -1);
  a.inside = a.residual <= residual_factor * max_training_residual + 1e-12 &&
             a.center_distance <= distance_factor * max_center_spacing + 1e-12;
  return a;
}

LambdaAreaMap fit_lambda_area_map(const std::vector<int>& elements, const std::vector<std::vector<double>>& fields,
                                  const std::vector<Eigen::VectorXd>& outputs, const LambdaAreaFitOptions& o) {
  if (fields.size() != outputs.size() || fields.empty()) throw InputError("reduced mechanics: no training pairs");
  // Distinct training fields.
  std::vector<Eigen::VectorXd> X;
  std::vector<int> keep;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    Eigen::VectorXd x = gather(elements, fields[k]);
    bool dup = false;
    for (const auto& y : X) dup = dup || (x - y).lpNorm<Eigen::Infinity>() <= o.duplicate_tolerance;
    if (dup) continue;
    X.push_back(std::move(x));
    keep.push_back(static_cast<int>(k));
  }
  const int n = static_cast<int>(X.size()), ne = static_cast<int>(elements.size()), m = o.modes;
  if (n < m + 2) throw InputError("reduced mechanics: " + std::to_string(n) + " distinct training fields for " +
                                  std::to_string(m) + " modes");
  LambdaAreaMap map;
  map.elements = elements;
  Eigen::MatrixXd Z(ne, n);
  for (int k = 0; k < n; ++k) Z.col(k) = X[k];
  map.mean = Z.rowwise().mean();
  Z.colwise() -= map.mean;
  map.modes = thin_left_svd(Z).u.leftCols(m);
  const Eigen::MatrixXd xi_raw = map.modes.transpose() * Z;  // m x n
  for (int k = 0; k < n; ++k)
    map.max_training_residual =
        std::max(map.max_training_residual, (Z.col(k) - map.modes * xi_raw.col(k)).lpNorm<Eigen::Infinity>());
  map.length_scale = std::max(1e-12, xi_raw.cwiseAbs().maxCoeff());
  map.centers = (xi_raw / map.length_scale).transpose();  // n x m
  const int n_out = static_cast<int>(outputs[keep[0]].size());
  Eigen::MatrixXd A(n + m + 1, n + m + 1), rhs = Eigen::MatrixXd::Zero(n + m + 1, n_out);
  A.setZero();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) A(i, j) = tps((map.centers.row(i) - map.centers.row(j)).norm());
    A(i, i) += o.smoothing;
    A(i, n) = A(n, i) = 1.0;
    for (int d = 0; d < m; ++d) A(i, n + 1 + d) = A(n + 1 + d, i) = map.centers(i, d);
    if (outputs[keep[i]].size() != n_out) throw InputError("reduced mechanics: outputs of different sizes");
    rhs.row(i) = outputs[keep[i]].transpose();
  }
  const Eigen::MatrixXd sol = A.fullPivLu().solve(rhs);
  map.rbf_weights = sol.topRows(n);
  map.poly_weights = sol.bottomRows(m + 1);
  for (int k = 0; k < n; ++k)
    map.max_center_spacing = std::max(map.max_center_spacing, nearest(map.centers, map.centers.row(k).transpose(), k));
  return map;
}

}  // namespace vasotone
