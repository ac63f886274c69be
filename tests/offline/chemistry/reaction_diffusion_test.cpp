// Unit tests of the NO/ROS reaction-diffusion operator (offline/chemistry/reaction_diffusion.h):
// Eq. 28 constants, the Newton matrix against central differences of the residual, the pulled-back
// diffusion tensor J C^-1 (Eq. 22) against the push-forward identity, element averages, lumped mass,
// and steady solves from arbitrary initial states.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "chem_test_mesh.h"
#include "common/errors.h"
#include "common/parameters.h"
#include "offline/chemistry/reaction_diffusion.h"

using namespace vasotone;
using namespace vasotone::offline;

namespace {

// A smooth non-trivial deformation (inflation, shear waves, rotation) used as "current configuration".
Eigen::Vector2d deform(const Eigen::Vector2d& X) {
  const double k = 1.0 / 1.0e-3, A = 0.25e-3;
  const double c = std::cos(0.2), s = std::sin(0.2);
  const Eigen::Vector2d y(1.1 * X.x() + A * std::sin(k * X.y() + 0.3), 1.1 * X.y() + A * std::sin(k * X.x() - 0.7));
  return {c * y.x() - s * y.y(), s * y.x() + c * y.y()};
}

Eigen::Matrix2Xd deformed_nodes(const Mesh& m) {
  Eigen::Matrix2Xd x(2, m.num_nodes());
  for (int a = 0; a < m.num_nodes(); ++a) x.col(a) = deform(m.nodes.col(a));
  return x;
}

ChemFields random_fields(int n, unsigned seed, double amp) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> d(-amp, amp);
  ChemFields y = ChemFields::basal(n);
  for (int a = 0; a < n; ++a) {
    y.u[a] = d(gen);
    y.v[a] = d(gen);
  }
  return y;
}

}  // namespace

TEST_CASE("chemistry constants: Eq. 28 with eta_NO = 0.01/s gives C_ROS^b = 1.9975 nM, P_ROS^b = 79.9 nM/s",
          "[chemistry]") {
  Parameters p;
  const ChemistryConstants c = ChemistryConstants::from(p);
  // By hand: C_ROS^b = (P_NO^b / C_NO^b - eta) / K = (8 - 0.01) / 4 nM; P_ROS^b = K C_ROS^b C_NO^b.
  CHECK(c.c_ros_b / units::nM == Approx(1.9975).epsilon(1e-12));
  CHECK(c.p_ros_b / units::nM_per_s == Approx(79.9).epsilon(1e-12));
  CHECK(c.D_no == Approx(848e-12).epsilon(1e-14));
  CHECK(c.lambda_z == 1.3);
}

TEST_CASE("chemistry: Newton matrix equals central differences of the residual (deformed, calcified mesh)",
          "[chemistry]") {
  const Mesh mesh = chem_test::annulus(12, 2, 2, true);
  Parameters p;
  WallReactionDiffusion rd(mesh, ChemistryConstants::from(p));
  rd.use_current_configuration(deformed_nodes(mesh));
  const int n = mesh.num_nodes();
  const ChemFields y = random_fields(n, 7, 0.5);
  const Eigen::MatrixXd J = rd.steady_jacobian_dense(y);
  double max_err = 0, max_ref = 0;
  const double h = 1e-6;
  for (int col = 0; col < 2 * n; ++col) {
    if (rd.is_dirichlet(col / 2)) continue;
    ChemFields yp = y, ym = y;
    (col % 2 ? yp.v : yp.u)[col / 2] += h;
    (col % 2 ? ym.v : ym.u)[col / 2] -= h;
    const Eigen::VectorXd fd = (rd.steady_residual(yp) - rd.steady_residual(ym)) / (2 * h);
    max_err = std::max(max_err, (fd - J.col(col)).cwiseAbs().maxCoeff());
    max_ref = std::max(max_ref, fd.cwiseAbs().maxCoeff());
  }
  INFO("max |J - FD| = " << max_err << ", max |FD| = " << max_ref);
  CHECK(max_ref > 0.1);
  CHECK(max_err < 1e-7 * max_ref);
}

TEST_CASE("chemistry: J C^-1 pull-back equals the diffusion matrix assembled on the current mesh",
          "[chemistry]") {
  // int_Omega0 Grad N_a . J C^-1 Grad N_b dV0 = int_Omega grad N_a . grad N_b dv holds exactly for the
  // isoparametric interpolation of any current node set (F_h = dx/dxi (dX/dxi)^-1 at each Gauss point),
  // so the current-configuration operator must match a reference-configuration operator built on the
  // deformed node coordinates, times lambda_z (J includes the axial stretch). Off-diagonal u-u entries
  // of the Newton matrix are D S_ab (the reactions are nodal).
  const Mesh mesh = chem_test::annulus(16, 3, 2);
  Parameters p;
  ChemistryConstants c = ChemistryConstants::from(p);
  const Eigen::Matrix2Xd x = deformed_nodes(mesh);
  Mesh moved = mesh;
  moved.nodes = x;
  WallReactionDiffusion cur(mesh, c), ref_moved(moved, c);
  cur.use_current_configuration(x);
  const ChemFields y = ChemFields::basal(mesh.num_nodes());
  const Eigen::MatrixXd Jc = cur.steady_jacobian_dense(y), Jr = ref_moved.steady_jacobian_dense(y);
  const double rho = c.eta + c.K * (c.c_no_b + c.c_ros_b);
  double max_err = 0, max_ref = 0;
  for (int a = 0; a < mesh.num_nodes(); ++a)
    for (int b = 0; b < mesh.num_nodes(); ++b) {
      if (a == b || cur.is_dirichlet(a) || cur.is_dirichlet(b)) continue;
      const double Sc = Jc(2 * a, 2 * b) * cur.lumped_mass()[a] * rho / c.D_no;
      const double Sr = Jr(2 * a, 2 * b) * ref_moved.lumped_mass()[a] * rho / c.D_no;
      max_err = std::max(max_err, std::abs(Sc - c.lambda_z * Sr));
      max_ref = std::max(max_ref, std::abs(Sr));
    }
  INFO("max |S_current - lambda_z S_moved| = " << max_err << " of " << max_ref);
  CHECK(max_ref > 0.1);
  CHECK(max_err < 1e-12 * max_ref);
}

TEST_CASE("chemistry: a rigid motion with dilation leaves the operator unchanged (lambda_z = 1)", "[chemistry]") {
  const Mesh mesh = chem_test::annulus(16, 3, 2);
  Parameters p;
  ChemistryConstants c = ChemistryConstants::from(p);
  c.lambda_z = 1.0;
  // F = s R: J C^-1 = s^2 (s^2 I)^-1 = I.
  Eigen::Matrix2Xd x(2, mesh.num_nodes());
  const double sc = 1.37, th = 0.8;
  Eigen::Matrix2d R;
  R << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
  for (int a = 0; a < mesh.num_nodes(); ++a) x.col(a) = sc * R * mesh.nodes.col(a) + Eigen::Vector2d(1e-3, -2e-3);
  WallReactionDiffusion ref(mesh, c), cur(mesh, c);
  cur.use_current_configuration(x);
  const ChemFields y = random_fields(mesh.num_nodes(), 3, 0.4);
  const Eigen::VectorXd rr = ref.steady_residual(y), rc = cur.steady_residual(y);
  CHECK(rr.cwiseAbs().maxCoeff() > 1e-3);
  CHECK((rr - rc).cwiseAbs().maxCoeff() < 1e-12 * rr.cwiseAbs().maxCoeff());
}

TEST_CASE("chemistry: element averages of a linear field are its centroid values, lumped mass sums to the area",
          "[chemistry]") {
  chem_test::AnnulusSpec s;
  s.n_circ = 10;
  s.n_media = 2;
  s.n_adv = 1;
  s.grading = 1.7;  // distorted (trapezoidal) elements
  const Mesh mesh = chem_test::annulus(s);
  Parameters p;
  WallReactionDiffusion rd(mesh, ChemistryConstants::from(p));
  Eigen::VectorXd f(mesh.num_nodes());
  for (int a = 0; a < mesh.num_nodes(); ++a) f[a] = 2.0 + 300.0 * mesh.nodes(0, a) - 500.0 * mesh.nodes(1, a);
  const Eigen::VectorXd avg = rd.element_average(f);
  double total_area = 0;
  for (int e = 0; e < mesh.num_elements(); ++e) {
    // Polygon centroid (shoelace): the mean of a linear field over a quadrilateral is its centroid value.
    double A = 0, cx = 0, cy = 0;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d P = mesh.nodes.col(mesh.elements(k, e)), Q = mesh.nodes.col(mesh.elements((k + 1) % 4, e));
      const double cr = P.x() * Q.y() - Q.x() * P.y();
      A += cr;
      cx += (P.x() + Q.x()) * cr;
      cy += (P.y() + Q.y()) * cr;
    }
    A *= 0.5;
    cx /= 6 * A;
    cy /= 6 * A;
    total_area += A;
    CHECK(avg[e] == Approx(2.0 + 300.0 * cx - 500.0 * cy).epsilon(1e-13));
  }
  CHECK(rd.lumped_mass().sum() == Approx(total_area).epsilon(1e-13));
}

TEST_CASE("chemistry: steady solves from basal and from a random state reach the same, physical root",
          "[chemistry]") {
  const Mesh mesh = chem_test::annulus(24, 6, 3, true);
  Parameters p;
  WallReactionDiffusion rd(mesh, ChemistryConstants::from(p));
  rd.use_current_configuration(deformed_nodes(mesh));
  // Non-uniform endothelial values around the lumen.
  rd.set_dirichlet([&mesh](int a, double) {
    const double th = std::atan2(mesh.nodes(1, a), mesh.nodes(0, a));
    return Eigen::Vector2d(0.6 + 0.3 * std::cos(th), 0.0);
  });
  ChemFields y1 = ChemFields::basal(mesh.num_nodes());
  const ChemSolveReport r1 = rd.solve_steady(y1);
  ChemFields y2 = random_fields(mesh.num_nodes(), 11, 0.9);
  const ChemSolveReport r2 = rd.solve_steady(y2);
  INFO("iterations from basal " << r1.iterations << ", from random " << r2.iterations << " (+"
                                << r2.pseudo_transient_steps << " continuation steps)");
  CHECK(r1.residual < 1e-11);
  CHECK(r2.residual < 1e-11);
  // ROS inside the calcified sector is held only by eps D diffusion (rate ~1e-6/s against the 48/s
  // reaction scale): the linear solves' round-off there is cond ~ 4e7 times 1e-16, hence 1e-7 for v.
  INFO("y1 u [" << y1.u.minCoeff() << "," << y1.u.maxCoeff() << "] v [" << y1.v.minCoeff() << "," << y1.v.maxCoeff() << "]  y2 u [" << y2.u.minCoeff() << "," << y2.u.maxCoeff() << "] v [" << y2.v.minCoeff() << "," << y2.v.maxCoeff() << "]");
  CHECK((y1.u - y2.u).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((y1.v - y2.v).cwiseAbs().maxCoeff() < 1e-7);
  CHECK(r1.pseudo_transient_steps == 0);  // from basal, damped Newton alone gets there
  CHECK(y1.u.minCoeff() > -1.0 - 1e-3);  // the physical root (concentrations >= 0 up to Q1 undershoot)
  CHECK(y1.v.minCoeff() > -1.0 - 1e-3);
}

TEST_CASE("chemistry: a long transient from an arbitrary state ends at the steady solution", "[chemistry]") {
  // Healthy wall: the slowest mode decays at >= ~0.008/s (the reaction's slow eigenvalue), so after 4 h
  // the transient must sit on the steady state to solver precision. (A calcified sector relaxes on
  // (Delta)^2 / (eps D), days; it is left out here.)
  const Mesh mesh = chem_test::annulus(24, 6, 3);
  Parameters p;
  WallReactionDiffusion rd(mesh, ChemistryConstants::from(p));
  rd.use_current_configuration(deformed_nodes(mesh));
  rd.set_dirichlet([&mesh](int a, double) {
    const double th = std::atan2(mesh.nodes(1, a), mesh.nodes(0, a));
    return Eigen::Vector2d(-0.5 + 0.2 * std::sin(th), 0.0);
  });
  ChemFields ys = ChemFields::basal(mesh.num_nodes());
  rd.solve_steady(ys);
  ChemTransient tr;
  tr.y = random_fields(mesh.num_nodes(), 5, 0.5);
  rd.advance(tr, 4 * 3600.0, 60.0);
  const double du = (tr.y.u - ys.u).cwiseAbs().maxCoeff(), dv = (tr.y.v - ys.v).cwiseAbs().maxCoeff();
  INFO("max |u(4 h) - u_steady| = " << du << ", |v(4 h) - v_steady| = " << dv);
  CHECK(tr.t == 4 * 3600.0);
  CHECK(du < 1e-9);
  CHECK(dv < 1e-9);
}

TEST_CASE("chemistry: inverted current elements and bad meshes are reported", "[chemistry]") {
  Mesh mesh = chem_test::annulus(8, 1, 1);
  Parameters p;
  WallReactionDiffusion rd(mesh, ChemistryConstants::from(p));
  Eigen::Matrix2Xd x = mesh.nodes;
  x.row(0) *= -1.0;  // mirror: every element inverted
  CHECK_THROWS_AS(rd.use_current_configuration(x), SolverError);
  Mesh bad = mesh;
  bad.intima_nodes.clear();
  CHECK_THROWS_AS(WallReactionDiffusion(bad, ChemistryConstants::from(p)), InputError);
}
