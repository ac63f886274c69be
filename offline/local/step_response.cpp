// Step response of the wall chemistry and its lag fit (offline/local/step_response.h).
#include "offline/local/step_response.h"

#include <cmath>

#include <Eigen/Dense>

#include "common/errors.h"
#include "offline/chemistry/wall_chemistry.h"
#include "offline/fe/cross_section_model.h"

namespace vasotone::offline {

LagFit fit_lags(const std::vector<double>& t, const std::vector<double>& y) {
  const int K = table::kTransientRates, n = static_cast<int>(t.size());
  if (n < 2 || y.size() != t.size()) throw InputError("fit_lags: need matching t, y with >= 2 samples");
  const auto& r = table::transient_rates();
  // Rows: samples, then the constraint row sum w = 1, weighted so it holds to ~1e-6 of the data misfit
  // (the weights are renormalised at the end); a heavier row would swamp the gradient in round-off.
  const double wc = 1e3 * std::sqrt(static_cast<double>(n));
  Eigen::MatrixXd A(n + 1, K);
  Eigen::VectorXd b(n + 1);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < K; ++k) A(i, k) = 1.0 - std::exp(-r[k] * t[i]);
    b(i) = y[i];
  }
  A.row(n).setConstant(wc);
  b(n) = wc;
  // Lawson-Hanson active set.
  Eigen::VectorXd w = Eigen::VectorXd::Zero(K);
  std::vector<bool> passive(K, false);
  for (int outer = 0; outer < 3 * K; ++outer) {
    const Eigen::VectorXd g = A.transpose() * (b - A * w);
    int j = -1;
    double gmax = 1e-12 * n;  // data gradients are O(n) at most (|A_ik| <= 1, |y_i| ~ 1)
    for (int k = 0; k < K; ++k)
      if (!passive[k] && g(k) > gmax) {
        gmax = g(k);
        j = k;
      }
    if (j < 0) break;
    passive[j] = true;
    for (int inner = 0; inner < 3 * K; ++inner) {
      std::vector<int> P;
      for (int k = 0; k < K; ++k)
        if (passive[k]) P.push_back(k);
      Eigen::MatrixXd AP(n + 1, static_cast<int>(P.size()));
      for (std::size_t q = 0; q < P.size(); ++q) AP.col(static_cast<int>(q)) = A.col(P[q]);
      const Eigen::VectorXd sP = AP.colPivHouseholderQr().solve(b);
      Eigen::VectorXd s = Eigen::VectorXd::Zero(K);
      for (std::size_t q = 0; q < P.size(); ++q) s(P[q]) = sP(static_cast<int>(q));
      bool positive = true;
      for (int k : P) positive = positive && s(k) > 0;
      if (positive) {
        w = s;
        break;
      }
      double alpha = 1.0;
      for (int k : P)
        if (s(k) <= 0) alpha = std::min(alpha, w(k) / (w(k) - s(k)));
      w += alpha * (s - w);
      for (int k : P)
        if (w(k) <= 1e-15) {
          w(k) = 0;
          passive[k] = false;
        }
    }
  }
  LagFit f;
  double sse = 0;
  for (int i = 0; i < n; ++i) {
    double yi = 0;
    for (int k = 0; k < K; ++k) yi += w(k) * A(i, k);
    sse += (yi - y[i]) * (yi - y[i]);
  }
  f.rms = std::sqrt(sse / n);
  const double sum = w.sum();
  for (int k = 0; k < K; ++k) f.weights[k] = w(k) / sum;  // exact unit sum (the row held it to ~1e-10)
  return f;
}

StepResponse no_step_response(const Parameters& p, double N, double mean_pressure, double dN, double duration) {
  if (!(dN != 0) || !(duration > 0)) throw InputError("no_step_response: need dN != 0 and duration > 0");
  CrossSectionModel model(p);
  WallChemistry chem(p, model, mean_pressure);
  StepResponse R;
  // New steady state first (its media mean is the normalisation), then the start state.
  chem.reset_to_basal(0.0);
  chem.set_endothelium(endothelium_for_no_ratio(N + dN));
  chem.solve_steady();
  R.m_inf = chem.summary().media.no_ratio;
  chem.set_endothelium(endothelium_for_no_ratio(N));
  chem.solve_steady();
  R.m0 = chem.summary().media.no_ratio;
  if (!(std::abs(R.m_inf - R.m0) > 1e-9))
    throw SolverError("no_step_response: the media-mean NO does not respond to N (calcified everywhere?)");
  const Mesh& mesh = chem.mesh();
  const int rows = mesh.n_radial_media;
  // Row means of the element NO over healthy media elements (reference-area weighted).
  auto row_means = [&](const Eigen::VectorXd& el) {
    std::vector<double> sum(rows, 0.0), w(rows, 0.0);
    for (int e = 0; e < mesh.num_elements(); ++e) {
      if (mesh.tissue[e] != Tissue::Media) continue;
      const int j = mesh.element_j(e);
      if (j >= rows) continue;
      const double a = mesh.element_area(e);
      sum[j] += a * el[e];
      w[j] += a;
    }
    for (int j = 0; j < rows; ++j) sum[j] = w[j] > 0 ? sum[j] / w[j] : 1.0;
    return sum;
  };
  const std::vector<double> r0 = row_means(chem.element_no_ratio());
  const ChemFields start = chem.fields();
  // steady row means at N + dN (normalisation of the row responses)
  chem.set_endothelium(endothelium_for_no_ratio(N + dN));
  chem.solve_steady();
  const std::vector<double> r_inf = row_means(chem.element_no_ratio());
  chem.set_fields(start, 0.0);
  chem.update_mechanics();
  chem.set_endothelium(endothelium_for_no_ratio(N + dN));  // the step at t = 0
  R.row_y.assign(rows, {});
  chem.advance(duration, [&](const WallChemistry& c) {
    R.t.push_back(c.time());
    R.y.push_back((c.summary().media.no_ratio - R.m0) / (R.m_inf - R.m0));
    const std::vector<double> r = row_means(c.element_no_ratio());
    for (int j = 0; j < rows; ++j)
      R.row_y[j].push_back(std::abs(r_inf[j] - r0[j]) > 1e-12 ? (r[j] - r0[j]) / (r_inf[j] - r0[j]) : 1.0);
  });
  R.fit = fit_lags(R.t, R.y);
  for (int j = 0; j < rows; ++j)
    R.row_fit.push_back(std::abs(r_inf[j] - r0[j]) > 1e-9 * std::abs(dN) ? fit_lags(R.t, R.row_y[j]) : R.fit);
  return R;
}

}  // namespace vasotone::offline
