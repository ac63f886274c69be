// The intima-refined chemistry mesh (offline/chemistry/chemistry_mesh.h) and the element-level tone map of
// WallChemistry: sub-elements reproduce the parent's isoparametric deformation exactly, partition it, and
// the parent averages / Eq. 25 use the right element means.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "chem_test_mesh.h"
#include "common/errors.h"
#include "common/parameters.h"
#include "common/tone_maps.h"
#include "offline/chemistry/chemistry_mesh.h"
#include "offline/chemistry/wall_chemistry.h"

using namespace vasotone;
using namespace vasotone::offline;

namespace {
// Bilinear map of element e of mesh m with node positions x at local (xi, eta): position and d/d(xi, eta).
void bilinear(const Mesh& m, const Eigen::Matrix2Xd& x, int e, double xi, double eta, Eigen::Vector2d& pos,
              Eigen::Matrix2d& jac) {
  const double xa[4] = {-1, 1, 1, -1}, ea[4] = {-1, -1, 1, 1};
  pos.setZero();
  jac.setZero();
  for (int a = 0; a < 4; ++a) {
    const Eigen::Vector2d xn = x.col(m.elements(a, e));
    pos += 0.25 * (1 + xa[a] * xi) * (1 + ea[a] * eta) * xn;
    jac.col(0) += 0.25 * xa[a] * (1 + ea[a] * eta) * xn;
    jac.col(1) += 0.25 * ea[a] * (1 + xa[a] * xi) * xn;
  }
}
Eigen::Vector2d centroid(const Mesh& m, int e) {
  double A = 0, cx = 0, cy = 0;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d P = m.nodes.col(m.elements(k, e)), Q = m.nodes.col(m.elements((k + 1) % 4, e));
    const double cr = P.x() * Q.y() - Q.x() * P.y();
    A += cr;
    cx += (P.x() + Q.x()) * cr;
    cy += (P.y() + Q.y()) * cr;
  }
  return {cx / (3 * A), cy / (3 * A)};
}
}  // namespace

TEST_CASE("chemistry mesh: one sub-layer is the mechanics mesh", "[chemistry][mesh]") {
  const Mesh m = chem_test::annulus(12, 3, 2);
  const ChemistryMesh cm = refine_intima(m, 1, 1.4);
  CHECK(cm.mesh.num_nodes() == m.num_nodes());
  CHECK((cm.mesh.nodes - m.nodes).cwiseAbs().maxCoeff() == 0.0);
  CHECK((cm.mesh.elements - m.elements).cwiseAbs().maxCoeff() == 0);
}

TEST_CASE("chemistry mesh: graded intima sub-layers partition the parents and carry their deformation",
          "[chemistry][mesh]") {
  const Mesh m = chem_test::annulus(12, 3, 2, true);
  const int sub = 5;
  const double q = 1.5;
  const ChemistryMesh cm = refine_intima(m, sub, q);
  const Mesh& c = cm.mesh;
  REQUIRE(c.n_radial == m.n_radial + sub - 1);
  REQUIRE(c.n_radial_media == m.n_radial_media + sub - 1);
  REQUIRE(c.num_elements() == m.num_elements() + (sub - 1) * m.n_circumferential);
  // Geometric fractions: thickness ratio q between consecutive sub-layers.
  for (int k = 1; k < sub; ++k) CHECK((cm.s[k + 1] - cm.s[k]) / (cm.s[k] - cm.s[k - 1]) == Approx(q).epsilon(1e-12));
  // Areas add up to the parent areas; tissue tags inherited; mechanics nodes keep their positions.
  std::vector<double> sum(m.num_elements(), 0.0);
  for (int e = 0; e < c.num_elements(); ++e) {
    sum[cm.parent[e]] += c.element_area(e);
    CHECK(c.tissue[e] == m.tissue[cm.parent[e]]);
  }
  for (int e = 0; e < m.num_elements(); ++e) CHECK(sum[e] == Approx(m.element_area(e)).epsilon(1e-13));
  for (int a = 0; a < m.num_nodes(); ++a) CHECK((c.nodes.col(cm.parent_node_to_chem[a]) - m.nodes.col(a)).norm() < 1e-18);
  CHECK(c.intima_nodes.size() == m.intima_nodes.size());
  for (std::size_t k = 0; k < c.intima_nodes.size(); ++k) CHECK((c.nodes.col(c.intima_nodes[k]) - m.nodes.col(m.intima_nodes[k])).norm() < 1e-18);

  // A random current configuration: at a Gauss point of every sub-element, F = dx/dX from the sub-element's
  // own nodes equals the parent's isoparametric F at the same reference point.
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> d(-2e-5, 2e-5);
  Eigen::Matrix2Xd x = 1.05 * m.nodes;
  for (int a = 0; a < m.num_nodes(); ++a) x.col(a) += Eigen::Vector2d(d(gen), d(gen));
  const Eigen::Matrix2Xd xc = cm.interpolate(x);
  double max_err = 0;
  for (int e = 0; e < c.num_elements(); ++e) {
    const int j = c.element_j(e);
    if (j >= sub) continue;
    const double g = 1 / std::sqrt(3.0);
    for (double xi_s : {-g, g})
      for (double eta : {-g, g}) {
        Eigen::Vector2d X, xs, Xp, xp;
        Eigen::Matrix2d JX, Jx, JXp, Jxp;
        bilinear(c, c.nodes, e, xi_s, eta, X, JX);
        bilinear(c, xc, e, xi_s, eta, xs, Jx);
        // The parent's local coordinate: xi runs outward over [s_j, s_j+1] of the parent edge.
        const double xi_p = -1 + 2 * (cm.s[j] + 0.5 * (xi_s + 1) * (cm.s[j + 1] - cm.s[j]));
        bilinear(m, m.nodes, cm.parent[e], xi_p, eta, Xp, JXp);
        bilinear(m, x, cm.parent[e], xi_p, eta, xp, Jxp);
        max_err = std::max(max_err, (X - Xp).norm() / 1e-3);
        max_err = std::max(max_err, (xs - xp).norm() / 1e-3);
        max_err = std::max(max_err, (Jx * JX.inverse() - Jxp * JXp.inverse()).cwiseAbs().maxCoeff());
      }
  }
  CHECK(max_err < 1e-12);

  // Parent averages of a linear field are the parents' centroid values.
  Eigen::VectorXd f(c.num_nodes());
  for (int a = 0; a < c.num_nodes(); ++a) f[a] = 0.3 + 200 * c.nodes(0, a) + 90 * c.nodes(1, a);
  Parameters p;
  WallReactionDiffusion rd(c, ChemistryConstants::from(p));
  const Eigen::VectorXd avg = cm.parent_average(rd.element_average(f));
  for (int e = 0; e < m.num_elements(); ++e) {
    const Eigen::Vector2d X = centroid(m, e);
    CHECK(avg[e] == Approx(0.3 + 200 * X.x() + 90 * X.y()).epsilon(1e-12));
  }
}

TEST_CASE("wall chemistry: lambda_a is Eq. 25 of the element-mean C_NO in healthy media, 1 elsewhere",
          "[chemistry][tone]") {
  Parameters p;
  p.chemistry.diffusion_configuration = DiffusionConfiguration::Reference;
  const Mesh m = chem_test::annulus(16, 3, 2, true);
  WallChemistry wc(p, m);
  const Mesh& c = wc.chemistry_mesh().mesh;
  // u linear in X: element means are centroid values (see above).
  ChemFields f = ChemFields::basal(c.num_nodes());
  for (int a = 0; a < c.num_nodes(); ++a) f.u[a] = 0.002 + 3.0 * c.nodes(0, a) - 2.0 * c.nodes(1, a);
  wc.set_fields(f, 0.0);
  const std::vector<double> la = wc.element_lambda_a();
  const std::vector<InelasticState> st = wc.element_state();
  int media = 0;
  for (int e = 0; e < m.num_elements(); ++e) {
    const Eigen::Vector2d X = centroid(m, e);
    const double c_no = (1 + 0.002 + 3.0 * X.x() - 2.0 * X.y()) * p.chemistry.no_basal_concentration;
    if (m.tissue[e] == Tissue::Media) {
      ++media;
      CHECK(la[e] == Approx(active_stretch(p, c_no)).epsilon(1e-10));
      CHECK(st[e].lambda_a == la[e]);
      CHECK(st[e].lambda_s == Approx(1 + p.tone.xi_c * (la[e] - 1)).epsilon(1e-14));  // Eq. 26
    } else {
      CHECK(la[e] == 1.0);
      CHECK(st[e].lambda_a == 1.0);
      CHECK(st[e].lambda_s == 1.0);
    }
  }
  CHECK(media > 0);
  // The field spans lambda_a values away from the plateaus (a meaningful check of Eq. 25).
  const WallSummary sm = wc.summary();
  CHECK(sm.media_max_lambda_a - sm.media_min_lambda_a > 0.05);
  CHECK(sm.calcified_elements > 0);
  // No tone regulation: lambda_a = lambda_b whatever C_NO.
  Parameters q = p;
  q.tone.regulation = false;
  WallChemistry wq(q, m);
  wq.set_fields(f, 0.0);
  const std::vector<double> lq = wq.element_lambda_a();
  for (int e = 0; e < m.num_elements(); ++e) CHECK(lq[e] == (m.tissue[e] == Tissue::Media ? q.tone.lambda_basal : 1.0));
}

TEST_CASE("wall chemistry: endothelial schedules (Eq. 24, linear ramp) and input errors", "[chemistry]") {
  Parameters p;
  const EndothelialState b = endothelium_for_tawss(p, 1.74, 1.74);
  CHECK(b.no_ratio == Approx(1.0).epsilon(1e-13));
  CHECK(b.ros_ratio == Approx(1.0).epsilon(1e-13));
  // Eq. 29: full dysfunction -> basal whatever tau.
  Parameters d = p;
  d.endothelium.alpha_dys = 1.0;
  CHECK(endothelium_for_tawss(d, 3.0, 1.74).no_ratio == Approx(1.0).epsilon(1e-13));
  const EndothelialSchedule r = linear_ramp({1.0, 1.0}, {1.8, 1.0}, 0.0, 120.0);
  CHECK(r(-5).no_ratio == 1.0);
  CHECK(r(60).no_ratio == Approx(1.4).epsilon(1e-14));
  CHECK(r(500).no_ratio == 1.8);
  CHECK(linear_ramp({1, 1}, {2, 1}, 10.0, 0.0)(10.0).no_ratio == 2.0);
  CHECK_THROWS_AS(endothelium_for_no_ratio(-0.1), InputError);
  CHECK_THROWS_AS(WallChemistry(p, chem_test::annulus(8, 1, 1)), InputError);  // "current" needs the mechanics
}
