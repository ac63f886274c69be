// Independent check of the 2D FE chemistry against a 1D radial boundary-value solver written here from
// its own derivation: circular wall, reference configuration, steady state of Eq. 22 for TAWSS raised and
// lowered by 50 % (endothelial values from Eq. 24a-b with tau_b = 1.74 Pa, the paper's value: Eq. 24b
// uses tau - tau_b in Pa, so the endothelial ratio depends on tau_b and not only on tau / tau_b).
//
// 1D problem (axisymmetric, r in [r_i, r_o], same scaled unknowns u, v as the solver):
//   -D_NO  (1/r) (r u')' + eta u + K r_b (u + v + u v) + i_u = 0
//   -D_ROS (1/r) (r v')'        + K n_b (u + v + u v) + i_v = 0
//   u(r_i) = u_e, v(r_i) = v_e (Eq. 23a);  u'(r_o) = v'(r_o) = 0 (Eq. 23b)
// with the basal imbalances i_u = eta + K r_b - P_NO/n_b, i_v = K n_b - P_ROS/r_b (zero in healthy tissue by
// Eq. 28). Discretisation: vertex-centred finite volumes on a graded grid (control volume
// int r dr = (r_{k+1/2}^2 - r_{k-1/2}^2) / 2, fluxes r_{k+1/2} (y_{k+1} - y_k) / (r_{k+1} - r_k)), 0.02 um
// cells at the intima growing by 3 % to 1 um: the ~4 um layer of the fast NO-ROS mode is resolved.
// Newton with a block-tridiagonal (2x2) Thomas solve. The reference checks its own grid convergence.
// The 2D side is the production path (WallChemistry with the default intima sub-layers, see
// offline/chemistry/chemistry_mesh.h); without the sub-layers the media means miss by 1-3 %.
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>
#include <vector>

#include "common/parameters.h"
#include "offline/chemistry/reaction_diffusion.h"
#include "offline/chemistry/wall_chemistry.h"
#include "offline/mesh/mesh.h"

using namespace vasotone;
using namespace vasotone::offline;

namespace {

struct Radial1D {
  std::vector<double> r, u, v;
  double media_mean_no = 0, media_mean_ros = 0;  // area-weighted means of C/C^b over [r_i, r_m]
};

Radial1D solve_radial(const ChemistryConstants& c, double r_i, double r_m, double r_o, double u_e, double v_e,
                      double refine) {
  // Graded grid, r_m a grid node.
  std::vector<double> r = {r_i};
  double h = 0.02e-6 / refine;
  const double h_max = 1e-6 / refine;
  auto fill_to = [&](double end) {
    while (r.back() < end - 1e-15) {
      double step = std::min(h, h_max);
      const double rest = end - r.back();
      if (rest < 1.5 * step) step = rest;  // land on `end`
      r.push_back(r.back() + step);
      h *= std::pow(1.03, 1.0 / refine);
    }
    r.back() = end;
  };
  fill_to(r_m);
  fill_to(r_o);
  const int N = static_cast<int>(r.size()) - 1;
  std::vector<double> flux_w(N), vol(N + 1);  // flux weights r_{k+1/2} / (r_{k+1} - r_k), control volumes
  for (int k = 0; k < N; ++k) flux_w[k] = 0.5 * (r[k] + r[k + 1]) / (r[k + 1] - r[k]);
  for (int k = 0; k <= N; ++k) {
    const double lo = k > 0 ? 0.5 * (r[k - 1] + r[k]) : r[0];
    const double hi = k < N ? 0.5 * (r[k] + r[k + 1]) : r[N];
    vol[k] = 0.5 * (hi * hi - lo * lo);
  }
  const double Kr = c.K * c.c_ros_b, Kn = c.K * c.c_no_b;
  const double iu = c.eta + Kr - c.p_no_b / c.c_no_b, iv = Kn - c.p_ros_b / c.c_ros_b;
  std::vector<double> u(N + 1, 0.0), v(N + 1, 0.0);
  u[0] = u_e;
  v[0] = v_e;
  using M2 = Eigen::Matrix2d;
  using V2 = Eigen::Vector2d;
  const M2 Dm = V2(c.D_no, c.D_ros).asDiagonal();
  for (int it = 0; it < 50; ++it) {
    // Residual and block-tridiagonal Jacobian of rows k = 1..N.
    std::vector<V2> R(N + 1);
    std::vector<M2> A(N + 1), B(N + 1), C(N + 1);
    double rmax = 0;
    for (int k = 1; k <= N; ++k) {
      const V2 yk(u[k], v[k]), ym(u[k - 1], v[k - 1]);
      V2 flux = flux_w[k - 1] * (yk - ym);
      B[k] = flux_w[k - 1] * Dm;
      A[k] = -flux_w[k - 1] * Dm;
      C[k].setZero();
      if (k < N) {
        const V2 yp(u[k + 1], v[k + 1]);
        flux -= flux_w[k] * (yp - yk);
        B[k] += flux_w[k] * Dm;
        C[k] = -flux_w[k] * Dm;
      }
      const double w = u[k] + v[k] + u[k] * v[k];
      R[k] = Dm * flux + vol[k] * V2(c.eta * u[k] + Kr * w + iu, Kn * w + iv);
      M2 df;
      df << c.eta + Kr * (1 + v[k]), Kr * (1 + u[k]), Kn * (1 + v[k]), Kn * (1 + u[k]);
      B[k] += vol[k] * df;
      rmax = std::max(rmax, R[k].cwiseAbs().maxCoeff() / vol[k]);
    }
    // Thomas algorithm with 2x2 blocks: A_k y_{k-1} + B_k y_k + C_k y_{k+1} = -R_k, y_0 fixed (delta 0).
    std::vector<M2> Cp(N + 1);
    std::vector<V2> dp(N + 1);
    for (int k = 1; k <= N; ++k) {
      const M2 den = k > 1 ? M2(B[k] - A[k] * Cp[k - 1]) : B[k];
      const M2 inv = den.inverse();
      Cp[k] = inv * C[k];
      dp[k] = inv * (-R[k] - (k > 1 ? V2(A[k] * dp[k - 1]) : V2::Zero()));
    }
    std::vector<V2> d(N + 2, V2::Zero());
    double dmax = 0;
    for (int k = N; k >= 1; --k) {
      d[k] = dp[k] - (k < N ? V2(Cp[k] * d[k + 1]) : V2::Zero());
      dmax = std::max(dmax, d[k].cwiseAbs().maxCoeff());
    }
    for (int k = 1; k <= N; ++k) {
      u[k] += d[k][0];
      v[k] += d[k][1];
    }
    if (dmax < 1e-13) break;
    REQUIRE(it < 49);
    (void)rmax;
  }
  Radial1D out{r, u, v};
  // Media means: trapezoid rule of C/C^b r dr over [r_i, r_m].
  double sn = 0, sr = 0, area = 0;
  for (int k = 0; k < N && r[k] < r_m - 1e-15; ++k) {
    const double dr = r[k + 1] - r[k];
    sn += 0.5 * dr * ((1 + u[k]) * r[k] + (1 + u[k + 1]) * r[k + 1]);
    sr += 0.5 * dr * ((1 + v[k]) * r[k] + (1 + v[k + 1]) * r[k + 1]);
    area += 0.5 * dr * (r[k] + r[k + 1]);
  }
  out.media_mean_no = sn / area;
  out.media_mean_ros = sr / area;
  return out;
}

double interpolate(const std::vector<double>& r, const std::vector<double>& f, double x) {
  std::size_t k = std::upper_bound(r.begin(), r.end(), x) - r.begin();
  if (k == 0) return f.front();
  if (k >= r.size()) return f.back();
  const double t = (x - r[k - 1]) / (r[k] - r[k - 1]);
  return (1 - t) * f[k - 1] + t * f[k];
}

}  // namespace

TEST_CASE("chemistry vs 1D radial BVP: circular wall, reference configuration, steady +-50 % TAWSS",
          "[chemistry][reference]") {
  Parameters p;
  p.geometry.shape = SectionShape::Circular;
  p.chemistry.diffusion_configuration = DiffusionConfiguration::Reference;
  const Mesh mesh = build_mesh(p.geometry, p.calcification);  // default counts: 96 x (10 + 6)
  const ChemistryConstants c = ChemistryConstants::from(p);
  const double r_i = p.geometry.inner_radius, r_m = r_i + p.geometry.intima_media_thickness,
               r_o = r_m + p.geometry.adventitia_thickness;
  const double tau_b = 1.74;  // Pa, paper Table 2 (documented in docs/verification-chemistry.md)
  for (double ratio : {1.5, 0.5}) {
    const EndothelialState e = endothelium_for_tawss(p, ratio * tau_b, tau_b);
    const double u_e = e.no_ratio - 1, v_e = e.ros_ratio - 1;
    CAPTURE(ratio, u_e, v_e);
    CHECK(std::abs(v_e) < 1e-12);  // Eq. 24a with P_ROS,e proportional to P_NO,e: C_ROS,e = C_ROS^b
    // Eq. 24b by hand: P_NO,e = 80 + 75 * 90 / 95.5 * (ratio - 1) * 1.74 nM/s, C_NO,e = P_NO,e (1 - 79.9/80) / 0.01.
    const double P_hand = 80.0 + 75.0 * 90.0 / 95.5 * (ratio - 1) * tau_b;
    CHECK(e.no_ratio == Approx(P_hand * (1 - 79.9 / 80.0) / 0.01 / 10.0).epsilon(1e-12));

    const Radial1D ref = solve_radial(c, r_i, r_m, r_o, u_e, v_e, 1.0);
    const Radial1D ref2 = solve_radial(c, r_i, r_m, r_o, u_e, v_e, 2.0);
    CHECK(std::abs(ref2.media_mean_no - ref.media_mean_no) < 1e-5 * ref.media_mean_no);  // reference converged
    CHECK(std::abs(ref2.media_mean_ros - ref.media_mean_ros) < 1e-5 * ref.media_mean_ros);

    // The production path: WallChemistry with the default intima sub-layers, and without them.
    double err_no[2], err_ros[2];
    for (int sub : {p.chemistry.intima_sublayers, 1}) {
      Parameters q = p;
      q.chemistry.intima_sublayers = sub;
      WallChemistry wc(q, mesh);
      wc.set_endothelium(e);
      wc.solve_steady();
      const WallSummary sm = wc.summary();
      const int k = sub == 1 ? 1 : 0;
      err_no[k] = sm.media.no_ratio / ref.media_mean_no - 1;
      err_ros[k] = sm.media.ros_ratio / ref.media_mean_ros - 1;
      std::cout << "tau/tau_b = " << ratio << ", intima sub-layers " << sub << ": endothelial NO ratio "
                << e.no_ratio << "; media mean NO ratio FE " << sm.media.no_ratio << ", 1D " << ref.media_mean_no
                << " (rel diff " << err_no[k] << "); ROS FE " << sm.media.ros_ratio << ", 1D "
                << ref.media_mean_ros << " (rel diff " << err_ros[k] << ")\n";
      if (sub == 1) continue;
      CHECK(std::abs(err_no[k]) < 0.01);
      CHECK(std::abs(err_ros[k]) < 0.01);
      // Radial profile along theta = 0, every node of the chemistry mesh.
      const RadialProfile pr = wc.profile(0.0);
      REQUIRE(std::abs(pr.theta) < 1e-12);
      double max_no = 0, max_ros = 0;
      for (std::size_t j = 0; j < pr.depth_mm.size(); ++j) {
        const double rr = r_i + pr.depth_mm[j] * 1e-3;
        max_no = std::max(max_no, std::abs(pr.no_ratio[j] / (1 + interpolate(ref.r, ref.u, rr)) - 1));
        max_ros = std::max(max_ros, std::abs(pr.ros_ratio[j] / (1 + interpolate(ref.r, ref.v, rr)) - 1));
      }
      std::cout << "  profile along theta = 0 (" << pr.depth_mm.size() << " nodes): max relative difference NO "
                << max_no << ", ROS " << max_ros << "\n";
      CHECK(max_no < 0.01);
      CHECK(max_ros < 0.01);
      CHECK(pr.depth_fraction.back() == Approx(1.0));
      CHECK(pr.depth_mm.back() == Approx((r_o - r_i) / 1e-3).epsilon(1e-12));
      // Axisymmetry: every ring of the chemistry mesh carries one value (circular mesh, uniform data).
      const Mesh& cmsh = wc.chemistry_mesh().mesh;
      for (int j = 0; j <= cmsh.n_radial; ++j)
        for (int i = 1; i < cmsh.n_circumferential; ++i)
          REQUIRE(std::abs(wc.fields().u[cmsh.node_index(i, j)] - wc.fields().u[cmsh.node_index(0, j)]) < 1e-9);
    }
    // Without the sub-layers the unresolved ~4 um intima layer spoils the first element row's averages.
    CHECK(std::abs(err_ros[1]) > 3 * std::abs(err_ros[0]));
  }
}
