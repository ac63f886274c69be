#pragma once
// Manufactured solutions for the NO/ROS reaction-diffusion solver on a deformed annulus.
//
// Exact fields (polar coordinates of the reference position X, s = (r - r_i) / (r_o - r_i)):
//   u*(X, t) = g(t) [0.3 sin(2 theta + 0.5) cos(1.5 s) + 0.2 s^2 - 0.1]
//   v*(X, t) = g(t) [-0.25 cos(theta - 0.3) (1 + 0.5 s) + 0.15 sin(2 s)]
// with g = 1 (steady) or g(t) = 1 + 0.5 sin(2 pi t / T0). Current configuration: the smooth map
//   x = R(0.2) [1.1 X + A (sin(k X_2 + 0.3), sin(k X_1 - 0.7))],  A k = 0.25,
// with analytic F; K = lambda_z det F (F^T F)^{-1} (Eq. 22). The source that makes (u*, v*) exact is
//   q_u = du*/dt - D_NO Div(K Grad u*) + eta u* + K_RNS r (u* + v* + u* v*) + imbalance_u
//   q_v = dv*/dt - D_ROS Div(K Grad v*) + K_RNS n (u* + v* + u* v*) + imbalance_v
// (Div by a central difference of the analytic flux, h = 1e-7 m: truncation ~1e-8 relative), the outer
// boundary gets the exact flux D K Grad u* . N, the intima the exact Dirichlet values.
#include <cmath>
#include <functional>

#include <Eigen/Dense>

#include "offline/chemistry/reaction_diffusion.h"

namespace mms {

constexpr double kPi = 3.14159265358979323846;

struct Deformation {
  double A = 0.25e-3, k = 1.0 / 1.0e-3, dilation = 1.1, rotation = 0.2;
  Eigen::Vector2d x(const Eigen::Vector2d& X) const {
    const Eigen::Vector2d y(dilation * X.x() + A * std::sin(k * X.y() + 0.3), dilation * X.y() + A * std::sin(k * X.x() - 0.7));
    return R() * y;
  }
  Eigen::Matrix2d F(const Eigen::Vector2d& X) const {
    Eigen::Matrix2d G;
    G << dilation, A * k * std::cos(k * X.y() + 0.3), A * k * std::cos(k * X.x() - 0.7), dilation;
    return R() * G;
  }
  Eigen::Matrix2d R() const {
    Eigen::Matrix2d r;
    r << std::cos(rotation), -std::sin(rotation), std::sin(rotation), std::cos(rotation);
    return r;
  }
};

struct Exact {
  double r_i, r_o;
  double T0 = 0;  // 0: steady (g = 1)
  double g(double t) const { return T0 > 0 ? 1.0 + 0.5 * std::sin(2 * kPi * t / T0) : 1.0; }
  double dg(double t) const { return T0 > 0 ? 0.5 * (2 * kPi / T0) * std::cos(2 * kPi * t / T0) : 0.0; }
  // Spatial parts and their gradients (reference coordinates).
  void spatial(const Eigen::Vector2d& X, double& u, double& v, Eigen::Vector2d& gu, Eigen::Vector2d& gv) const {
    const double r = X.norm(), th = std::atan2(X.y(), X.x()), L = r_o - r_i, s = (r - r_i) / L;
    const Eigen::Vector2d er(std::cos(th), std::sin(th)), et(-std::sin(th), std::cos(th));
    u = 0.3 * std::sin(2 * th + 0.5) * std::cos(1.5 * s) + 0.2 * s * s - 0.1;
    const double u_th = 0.6 * std::cos(2 * th + 0.5) * std::cos(1.5 * s);
    const double u_s = -0.45 * std::sin(2 * th + 0.5) * std::sin(1.5 * s) + 0.4 * s;
    v = -0.25 * std::cos(th - 0.3) * (1 + 0.5 * s) + 0.15 * std::sin(2 * s);
    const double v_th = 0.25 * std::sin(th - 0.3) * (1 + 0.5 * s);
    const double v_s = -0.125 * std::cos(th - 0.3) + 0.3 * std::cos(2 * s);
    gu = (u_s / L) * er + (u_th / r) * et;
    gv = (v_s / L) * er + (v_th / r) * et;
  }
  Eigen::Vector2d value(const Eigen::Vector2d& X, double t) const {
    double u, v;
    Eigen::Vector2d gu, gv;
    spatial(X, u, v, gu, gv);
    return g(t) * Eigen::Vector2d(u, v);
  }
};

struct Problem {
  vasotone::offline::ChemistryConstants c;
  Exact ex;
  Deformation def;
  bool current = true;  // diffusion in the deformed configuration

  Eigen::Matrix2d K(const Eigen::Vector2d& X) const {
    if (!current) return Eigen::Matrix2d::Identity();
    const Eigen::Matrix2d F = def.F(X);
    return (c.lambda_z * F.determinant()) * (F.transpose() * F).inverse();
  }
  // (K Grad u*, K Grad v*) at X, time t.
  void fluxes(const Eigen::Vector2d& X, double t, Eigen::Vector2d& qu, Eigen::Vector2d& qv) const {
    double u, v;
    Eigen::Vector2d gu, gv;
    ex.spatial(X, u, v, gu, gv);
    const Eigen::Matrix2d k = K(X);
    qu = ex.g(t) * (k * gu);
    qv = ex.g(t) * (k * gv);
  }
  Eigen::Vector2d source(const Eigen::Vector2d& X, double t) const {
    const double h = 1e-7;
    double div_u = 0, div_v = 0;
    for (int d = 0; d < 2; ++d) {
      Eigen::Vector2d e = Eigen::Vector2d::Zero();
      e[d] = h;
      Eigen::Vector2d qup, qvp, qum, qvm;
      fluxes(X + e, t, qup, qvp);
      fluxes(X - e, t, qum, qvm);
      div_u += (qup[d] - qum[d]) / (2 * h);
      div_v += (qvp[d] - qvm[d]) / (2 * h);
    }
    double u, v;
    Eigen::Vector2d gu, gv;
    ex.spatial(X, u, v, gu, gv);
    const double dudt = ex.dg(t) * u, dvdt = ex.dg(t) * v;
    u *= ex.g(t);
    v *= ex.g(t);
    const double w = u + v + u * v;
    const double imb_u = c.eta + c.K * c.c_ros_b - c.p_no_b / c.c_no_b;
    const double imb_v = c.K * c.c_no_b - c.p_ros_b / c.c_ros_b;
    return {dudt - c.D_no * div_u + c.eta * u + c.K * c.c_ros_b * w + imb_u,
            dvdt - c.D_ros * div_v + c.K * c.c_no_b * w + imb_v};
  }
  Eigen::Vector2d outer_flux(const Eigen::Vector2d& X, const Eigen::Vector2d& N, double t) const {
    Eigen::Vector2d qu, qv;
    fluxes(X, t, qu, qv);
    return {c.D_no * qu.dot(N), c.D_ros * qv.dot(N)};
  }

  // Configure the solver: current configuration from the map, forcing and Dirichlet data.
  void setup(vasotone::offline::WallReactionDiffusion& rd) const {
    const auto& mesh = rd.mesh();
    if (current) {
      Eigen::Matrix2Xd x(2, mesh.num_nodes());
      for (int a = 0; a < mesh.num_nodes(); ++a) x.col(a) = def.x(mesh.nodes.col(a));
      rd.use_current_configuration(x);
    } else {
      rd.use_reference_configuration();
    }
    const Problem self = *this;
    vasotone::offline::ChemForcing f;
    f.source = [self](const Eigen::Vector2d& X, double t) { return self.source(X, t); };
    f.outer_flux = [self](const Eigen::Vector2d& X, const Eigen::Vector2d& N, double t) {
      return self.outer_flux(X, N, t);
    };
    rd.set_forcing(f);
    rd.set_dirichlet([self, &mesh](int a, double t) { return self.ex.value(mesh.nodes.col(a), t); });
  }
};

// L2 norms over the reference domain (3x3 Gauss per element) of (u_h - u*, v_h - v*) and of (u*, v*).
struct L2 {
  double err_u = 0, err_v = 0, norm_u = 0, norm_v = 0;
};
inline L2 l2_error(const vasotone::offline::Mesh& mesh, const vasotone::offline::ChemFields& y, const Exact& ex, double t) {
  const double gp[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, gw[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  const double xi_a[4] = {-1, 1, 1, -1}, eta_a[4] = {-1, -1, 1, 1};
  L2 out;
  for (int e = 0; e < mesh.num_elements(); ++e) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        Eigen::Vector2d X = Eigen::Vector2d::Zero();
        Eigen::Matrix2d Jac = Eigen::Matrix2d::Zero();
        double uh = 0, vh = 0;
        for (int a = 0; a < 4; ++a) {
          const int A = mesh.elements(a, e);
          const double N = 0.25 * (1 + xi_a[a] * gp[i]) * (1 + eta_a[a] * gp[j]);
          const Eigen::Vector2d dN(0.25 * xi_a[a] * (1 + eta_a[a] * gp[j]), 0.25 * eta_a[a] * (1 + xi_a[a] * gp[i]));
          X += N * mesh.nodes.col(A);
          Jac += mesh.nodes.col(A) * dN.transpose();
          uh += N * y.u[A];
          vh += N * y.v[A];
        }
        const double w = gw[i] * gw[j] * Jac.determinant();
        const Eigen::Vector2d ue = ex.value(X, t);
        out.err_u += w * (uh - ue[0]) * (uh - ue[0]);
        out.err_v += w * (vh - ue[1]) * (vh - ue[1]);
        out.norm_u += w * ue[0] * ue[0];
        out.norm_v += w * ue[1] * ue[1];
      }
  }
  out.err_u = std::sqrt(out.err_u);
  out.err_v = std::sqrt(out.err_v);
  out.norm_u = std::sqrt(out.norm_u);
  out.norm_v = std::sqrt(out.norm_v);
  return out;
}

}  // namespace mms
