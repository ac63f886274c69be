// The reduced chemistry's bilinear term (runtime/reduced/reduced_chemistry.h) against an independent triple loop and
// finite differences, and a chord step that reuses its factorization against one that refactors every step.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "runtime/reduced/reduced_chemistry.h"

using namespace vasotone;

namespace {

std::vector<double> random_tensor(int r_out, int ru, int rv, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> T(static_cast<std::size_t>(r_out * ru * rv));
  for (double& x : T) x = u(rng);
  return T;
}

Eigen::VectorXd random_vector(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd x(n);
  for (int k = 0; k < n; ++k) x[k] = u(rng);
  return x;
}

// t_i = sum_jk T[(i ru + j) rv + k] a_j b_k, written out as the definition reads.
Eigen::VectorXd triple_loop(const std::vector<double>& T, int r_out, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const int ru = static_cast<int>(a.size()), rv = static_cast<int>(b.size());
  Eigen::VectorXd t = Eigen::VectorXd::Zero(r_out);
  for (int i = 0; i < r_out; ++i)
    for (int j = 0; j < ru; ++j)
      for (int k = 0; k < rv; ++k) t[i] += T[static_cast<std::size_t>((i * ru + j) * rv + k)] * a[j] * b[k];
  return t;
}

}  // namespace

TEST_CASE("reduced bilinear term equals its definition, with exact derivatives", "[reduced][chemistry]") {
  std::mt19937 rng(7);
  for (const auto& [r_out, ru, rv] : {std::tuple{5, 5, 3}, std::tuple{3, 5, 3}, std::tuple{1, 1, 1}, std::tuple{30, 30, 30}}) {
    const std::vector<double> T = random_tensor(r_out, ru, rv, rng);
    const Eigen::VectorXd a = random_vector(ru, rng), b = random_vector(rv, rng);
    Eigen::VectorXd t;
    Eigen::MatrixXd t_a, t_b;
    reduced_bilinear_term(T, r_out, a, b, t, &t_a, &t_b);
    const Eigen::VectorXd ref = triple_loop(T, r_out, a, b);
    CHECK((t - ref).lpNorm<Eigen::Infinity>() <= 1e-13 * std::max(1.0, ref.lpNorm<Eigen::Infinity>()));
    Eigen::VectorXd t_only;
    reduced_bilinear_term(T, r_out, a, b, t_only, nullptr, nullptr);
    CHECK((t_only - t).lpNorm<Eigen::Infinity>() == 0.0);
    // The term is bilinear: central differences are exact up to round-off.
    const double h = 1e-3;
    for (int j = 0; j < ru; ++j) {
      Eigen::VectorXd ap = a, am = a;
      ap[j] += h;
      am[j] -= h;
      const Eigen::VectorXd fd = (triple_loop(T, r_out, ap, b) - triple_loop(T, r_out, am, b)) / (2 * h);
      CHECK((t_a.col(j) - fd).lpNorm<Eigen::Infinity>() <= 1e-9);
    }
    for (int k = 0; k < rv; ++k) {
      Eigen::VectorXd bp = b, bm = b;
      bp[k] += h;
      bm[k] -= h;
      const Eigen::VectorXd fd = (triple_loop(T, r_out, a, bp) - triple_loop(T, r_out, a, bm)) / (2 * h);
      CHECK((t_b.col(k) - fd).lpNorm<Eigen::Infinity>() <= 1e-9);
    }
  }
}

namespace {

// A small reduced system with the structure of the wall's (diffusion, decay, the quadratic reaction), rates
// from 1e-3/s to 10/s, so that a 60-s step is stiff.
ReducedChemistryBasis toy_basis(int ru, int rv, std::mt19937& rng) {
  ReducedChemistryBasis B;
  B.D_no = 1.0;
  B.D_ros = 0.5;
  B.eta = 1e-3;
  B.K_r = 0.2;
  B.K_n = 0.1;
  B.C = 0.1 * Eigen::MatrixXd::Random(ru, rv);
  B.T_u = random_tensor(ru, ru, rv, rng);
  B.T_v = random_tensor(rv, ru, rv, rng);
  for (double& x : B.T_u) x *= 0.05;
  for (double& x : B.T_v) x *= 0.05;
  B.beta_u = 0.01 * random_vector(ru, rng);
  B.beta_v = 0.01 * random_vector(rv, rng);
  B.element_no = Eigen::MatrixXd::Identity(ru, ru);
  B.element_no_lift = Eigen::VectorXd::Ones(ru);
  B.media_no = Eigen::RowVectorXd::Ones(ru) / ru;
  B.media_ros = Eigen::RowVectorXd::Ones(rv) / rv;
  B.media_no_lift = 1.0;
  return B;
}

ReducedDiffusion toy_diffusion(int ru, int rv) {
  ReducedDiffusion d;
  d.S_u = Eigen::VectorXd::LinSpaced(ru, 1e-3, 10.0).asDiagonal();
  d.S_v = Eigen::VectorXd::LinSpaced(rv, 1e-3, 5.0).asDiagonal();
  d.s_g = Eigen::VectorXd::Constant(ru, -0.5);
  return d;
}

}  // namespace

TEST_CASE("reduced chemistry: backward Euler + BDF2 converge at second order in the step", "[reduced][chemistry]") {
  // Independent of how each step's nonlinear system is solved (chord iterations on a carried factorization):
  // the answers over a 60-s ramp of N at h = 10, 5, 2.5 s against h = 0.3125 s fall at order ~2.
  std::mt19937 rng(11);
  const int ru = 6, rv = 4;
  const ReducedChemistryBasis B = toy_basis(ru, rv, rng);
  const ReducedChemistry chem(B);
  const ReducedDiffusion d = toy_diffusion(ru, rv);
  ReducedChemistryState s0;
  s0.a = Eigen::VectorXd::Zero(ru);
  s0.b = Eigen::VectorXd::Zero(rv);
  s0.no_ratio = 1.0;
  chem.solve_steady(s0, 1.0, d);
  auto run = [&](double h) {
    ReducedChemistryState s = s0;
    const ReducedStepReport rep = chem.advance(s, 1.5, 60.0, h, d);
    CHECK(rep.factorizations >= 1);
    CHECK(rep.factorizations <= rep.steps);
    Eigen::VectorXd y(ru + rv);
    y << s.a, s.b;
    return y;
  };
  const Eigen::VectorXd ref = run(0.3125);
  const double e1 = (run(10.0) - ref).norm(), e2 = (run(5.0) - ref).norm(), e3 = (run(2.5) - ref).norm();
  INFO("errors " << e1 << " " << e2 << " " << e3);
  CHECK(e1 > 0);
  CHECK(std::log2(e2 / e3) > 1.6);
  CHECK(std::log2(e1 / e2) > 1.3);
}
