// Q1P0 element and follower load: residual = gradient of the condensed element energy, tangent =
// Jacobian of the residual (central differences, relative error < 1e-6), the pressure load as the
// gradient of lambda_z p * enclosed area, its non-symmetric edge tangent; the test law's own check.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "common/units.h"
#include "offline/fe/element.h"
#include "tests/offline/fe/test_law.h"

using namespace vasotone;
using namespace vasotone::offline;
using vasotone::offline::testing::TestLaw;

namespace {
constexpr double kFdTol = 1e-6;

// A distorted quadrilateral of arterial-wall size (about 80 um x 360 um) at polar angle ~0.6 rad.
Mat24 sample_element(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  const double r0 = 5.8e-3, dr = 80e-6, t0 = 0.6, dt = 0.0654;
  Mat24 X;
  const double rr[4] = {r0, r0 + dr, r0 + dr, r0};
  const double tt[4] = {t0, t0, t0 + dt, t0 + dt};
  for (int a = 0; a < 4; ++a) {
    X.col(a) << rr[a] * std::cos(tt[a]), rr[a] * std::sin(tt[a]);
    X.col(a) += 15e-6 * Eigen::Vector2d(u(rng), u(rng));
  }
  return X;
}

// Element dofs of a homogeneous F0 (with rotation) plus a random perturbation of the size `noise`.
Vec8 sample_displacement(std::mt19937& rng, const Mat24& X, double noise) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Matrix2d F0;
  const double c = std::cos(0.3), s = std::sin(0.3);
  Eigen::Matrix2d Q;
  Q << c, -s, s, c;
  F0 << 1.15, 0.05, -0.03, 0.72;
  F0 = Q * F0;
  Vec8 ue;
  for (int a = 0; a < 4; ++a) ue.segment<2>(2 * a) = (F0 - Eigen::Matrix2d::Identity()) * X.col(a);
  for (int i = 0; i < 8; ++i) ue[i] += noise * u(rng);
  return ue;
}

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }
}  // namespace

TEST_CASE("test law: stress and tangent are derivatives of its energy", "[fe][element]") {
  // The element checks below rely on the test law being consistent; check it once on its own.
  const TestLaw law(10e3, 20e3);
  LocalBasis b;
  b.e_theta = Vec3(-std::sin(0.4), std::cos(0.4), 0);
  b.e_r = Vec3(std::cos(0.4), std::sin(0.4), 0);
  const InelasticState s{0.8, 0.97};
  Mat3 F;
  F << 1.1, 0.2, 0, -0.1, 0.8, 0, 0, 0, 1.3;
  const auto r = law.evaluate(F, b, s);
  const double h = 1e-5;
  Mat3 P_fd;
  Tangent A_fd;
  for (int i = 0; i < 3; ++i)
    for (int J = 0; J < 3; ++J) {
      Mat3 Fp = F, Fm = F;
      Fp(i, J) += h;
      Fm(i, J) -= h;
      P_fd(i, J) = (law.evaluate(Fp, b, s).W - law.evaluate(Fm, b, s).W) / (2 * h);
      const Mat3 dP = (law.evaluate(Fp, b, s).P - law.evaluate(Fm, b, s).P) / (2 * h);
      for (int k = 0; k < 3; ++k)
        for (int L = 0; L < 3; ++L) A_fd(3 * k + L, 3 * i + J) = dP(k, L);
    }
  CHECK(rel(r.P, P_fd) < kFdTol);
  CHECK(rel(r.A, A_fd) < kFdTol);
}

TEST_CASE("Q1P0 element: residual = d(energy)/du, tangent = d(residual)/du", "[fe][element]") {
  std::mt19937 rng(7);
  const TestLaw law(10e3, 20e3);
  for (double kappa : {1e6, 100e6}) {      // moderate and the paper's kappa = 100 MPa
    for (double lambda_z : {1.0, 1.3}) {
      for (int trial = 0; trial < 3; ++trial) {
        const Mat24 X = sample_element(rng);
        const ElementGeometry g = element_geometry(X);
        const Vec8 ue = sample_displacement(rng, X, 5e-6);
        const InelasticState s{0.75, 0.9625};
        ElementOutput out;
        REQUIRE(q1p0_element(g, law, s, kappa, lambda_z, ue, true, out));
        // 4th-order central differences; h = 1e-4 of the element size.
        const double h = 1e-8;
        Vec8 r_fd;
        Mat8 K_fd;
        for (int d = 0; d < 8; ++d) {
          ElementOutput o[4];
          const double off[4] = {-2, -1, 1, 2};
          for (int m = 0; m < 4; ++m) {
            Vec8 v = ue;
            v[d] += off[m] * h;
            REQUIRE(q1p0_element(g, law, s, kappa, lambda_z, v, false, o[m]));
          }
          r_fd[d] = (o[0].energy - 8 * o[1].energy + 8 * o[2].energy - o[3].energy) / (12 * h);
          K_fd.col(d) = (o[0].residual - 8 * o[1].residual + 8 * o[2].residual - o[3].residual) / (12 * h);
        }
        INFO("kappa " << kappa << " lambda_z " << lambda_z << " Jbar " << out.Jbar);
        CHECK(rel(out.residual, r_fd) < kFdTol);
        CHECK(rel(out.tangent, K_fd) < kFdTol);
        CHECK(rel(out.tangent, out.tangent.transpose()) < 1e-12);  // hyperelastic: symmetric
        CHECK(out.p == Approx(kappa * (out.Jbar - 1.0)).epsilon(1e-14));
      }
    }
  }
}

TEST_CASE("Q1P0 element: rigid motion gives zero residual, stress-free at F = I", "[fe][element]") {
  std::mt19937 rng(3);
  const TestLaw law(10e3, 20e3);
  const Mat24 X = sample_element(rng);
  const ElementGeometry g = element_geometry(X);
  Eigen::Matrix2d Q;
  Q << std::cos(1.1), -std::sin(1.1), std::sin(1.1), std::cos(1.1);
  Vec8 ue;
  for (int a = 0; a < 4; ++a) ue.segment<2>(2 * a) = (Q - Eigen::Matrix2d::Identity()) * X.col(a) + Eigen::Vector2d(1e-3, -2e-3);
  ElementOutput out;
  // Rotation of the body rotates the fibres' current direction but not the reference basis: W is
  // objective, so the residual vanishes (test law at lambda_a = 1 is stress-free at F = I).
  REQUIRE(q1p0_element(g, law, InelasticState{}, 100e6, 1.0, ue, false, out));
  // Scale: a nodal force of the shear modulus on the element, mu * sqrt(V).
  INFO("residual " << out.residual.norm());
  // (kappa / mu = 1e4 amplifies the round-off of J - 1 ~ 1e-16, hence 1e-10 rather than 1e-14.)
  CHECK(out.residual.norm() < 1e-10 * 10e3 * std::sqrt(g.volume));
  CHECK(out.p == Approx(0.0).margin(1e-6));
}

TEST_CASE("follower edge: force = d(lambda_z p * area)/dx, tangent = d(-force)/dx", "[fe][follower]") {
  const double p = 120 * units::mmHg, lz = 1.3;
  Eigen::Vector2d xa(4.1e-3, 1.0e-3), xb(3.9e-3, 1.5e-3);
  Eigen::Vector4d f;
  Eigen::Matrix4d K;
  follower_edge(xa, xb, p, lz, f, K);
  Eigen::Vector4d x0;
  x0 << xa, xb;
  const double h = 1e-9;
  Eigen::Matrix4d K_fd;
  for (int d = 0; d < 4; ++d) {
    Eigen::Vector4d xp = x0, xm = x0;
    xp[d] += h;
    xm[d] -= h;
    Eigen::Vector4d fp, fm;
    Eigen::Matrix4d dummy;
    follower_edge(xp.head<2>(), xp.tail<2>(), p, lz, fp, dummy);
    follower_edge(xm.head<2>(), xm.tail<2>(), p, lz, fm, dummy);
    K_fd.col(d) = -(fp - fm) / (2 * h);
  }
  // (The potential check is on a closed loop below: per edge, the equal split differs from the gradient
  // of the edge's shoelace share by terms that cancel around the loop.)
  CHECK(rel(K, K_fd) < kFdTol);
  CHECK((K - K.transpose()).norm() > 0.1 * K.norm());  // genuinely non-symmetric per edge
  // Total force = lambda_z p |edge| along the normal pointing to the right of a -> b (out of the lumen).
  const Eigen::Vector2d d = xb - xa, n(d.y(), -d.x());
  CHECK((f.head<2>() + f.tail<2>() - lz * p * n).norm() < 1e-12 * lz * p * d.norm());
}

TEST_CASE("follower load on a closed polygon: forces = gradient of lambda_z p * enclosed area", "[fe][follower]") {
  // Irregular hexagon, counter-clockwise.
  std::vector<Eigen::Vector2d> x = {{5e-3, 0}, {3e-3, 4e-3}, {-2e-3, 5e-3}, {-5.5e-3, 0.5e-3}, {-2e-3, -4e-3}, {3e-3, -4.5e-3}};
  const int n = static_cast<int>(x.size());
  const double p = 80 * units::mmHg, lz = 1.3;
  auto area = [&](const std::vector<Eigen::Vector2d>& y) {
    double a = 0;
    for (int k = 0; k < n; ++k) a += 0.5 * (y[k].x() * y[(k + 1) % n].y() - y[(k + 1) % n].x() * y[k].y());
    return a;
  };
  Eigen::VectorXd f = Eigen::VectorXd::Zero(2 * n);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  for (int k = 0; k < n; ++k) {
    const int a = k, b = (k + 1) % n;
    Eigen::Vector4d fe;
    Eigen::Matrix4d Ke;
    follower_edge(x[a], x[b], p, lz, fe, Ke);
    f.segment<2>(2 * a) += fe.head<2>();
    f.segment<2>(2 * b) += fe.tail<2>();
    const int idx[4] = {2 * a, 2 * a + 1, 2 * b, 2 * b + 1};
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) K(idx[i], idx[j]) += Ke(i, j);
  }
  const double h = 1e-9;
  Eigen::VectorXd f_fd(2 * n);
  for (int d = 0; d < 2 * n; ++d) {
    auto xp = x, xm = x;
    xp[d / 2][d % 2] += h;
    xm[d / 2][d % 2] -= h;
    f_fd[d] = lz * p * (area(xp) - area(xm)) / (2 * h);
  }
  CHECK(rel(f, f_fd) < kFdTol);
  // Conservative on a closed loop: the assembled tangent (-d f/dx = -lz p d2A/dx2) is symmetric.
  CHECK((K - K.transpose()).norm() < 1e-12 * K.norm());
  // Self-equilibrated: no net force, no net moment.
  Eigen::Vector2d F = Eigen::Vector2d::Zero();
  double M = 0;
  for (int k = 0; k < n; ++k) {
    F += f.segment<2>(2 * k);
    M += x[k].x() * f[2 * k + 1] - x[k].y() * f[2 * k];
  }
  CHECK(F.norm() < 1e-12 * f.norm());
  CHECK(std::abs(M) < 1e-12 * f.norm() * 5e-3);
}
