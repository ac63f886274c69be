// Mesh of Appendix A: layer areas against the analytic polar integrals, orientation, tags, numbering.
#include <catch2/catch.hpp>

#include <cmath>

#include "offline/fe/q1.h"
#include "common/config.h"
#include "common/errors.h"
#include "offline/mesh/mesh.h"

using namespace vasotone;
using namespace vasotone::offline;

namespace {
// Area inside a star-shaped boundary r(theta) = c0 + sum_k A_k cos(n_k theta - phi_k) (distinct harmonics
// n_k >= 1): (1/2) int_0^{2 pi} r^2 dtheta = pi c0^2 + (pi/2) sum_{k,l: n_k = n_l} A_k A_l cos(phi_k - phi_l)
// (orthogonality of the harmonics; the cross terms of different n vanish).
struct Harmonic {
  double n, amp, phase;
};
double polar_area(double c0, const std::vector<Harmonic>& h) {
  double a = units::pi * c0 * c0;
  for (const auto& x : h)
    for (const auto& y : h)
      if (x.n == y.n) a += 0.5 * units::pi * x.amp * y.amp * std::cos(x.phase - y.phase);
  return a;
}
// Analytic areas enclosed by the three boundaries of Eq. A.1-A.3.
struct Areas {
  double lumen, interface, outer;
};
Areas analytic_areas(const GeometryParams& g) {
  const double D = g.intima_media_thickness, DA = g.adventitia_thickness, R = g.inner_radius;
  const Harmonic hI{g.gamma_I, D * g.eta_I, g.theta_I};
  const Harmonic hM{g.gamma_M, D * g.eta_M, g.theta_M};
  const Harmonic hA{g.gamma_A, DA * g.eta_A, g.theta_A};
  return {polar_area(R, {hI}), polar_area(R + D, {hI, hM}), polar_area(R + D + DA, {hI, hM, hA})};
}
struct MeshAreas {
  double media = 0, adventitia = 0;
};
MeshAreas mesh_areas(const Mesh& m) {
  MeshAreas a;
  for (int e = 0; e < m.num_elements(); ++e) (m.element_j(e) < m.n_radial_media ? a.media : a.adventitia) += m.element_area(e);
  return a;
}
}  // namespace

TEST_CASE("mesh: default counts, numbering and boundary loops", "[mesh]") {
  const Parameters p;
  const Mesh m = build_mesh(p.geometry, p.calcification);
  REQUIRE(m.num_elements() == 96 * 16);  // 1536, "approximately 1500" (Sect. 2.4.1)
  REQUIRE(m.num_nodes() == 96 * 17);
  REQUIRE(m.n_radial_media == 10);
  for (int i = 0; i < m.n_circumferential; ++i) {
    const double th = 2 * units::pi * i / m.n_circumferential;
    CHECK(m.nodes.col(m.intima_nodes[i]).norm() == Approx(intima_radius(p.geometry, th)).epsilon(1e-14));
    CHECK(m.nodes.col(m.interface_nodes[i]).norm() == Approx(interface_radius(p.geometry, th)).epsilon(1e-14));
    CHECK(m.nodes.col(m.outer_nodes[i]).norm() == Approx(outer_radius(p.geometry, th)).epsilon(1e-14));
    CHECK(std::atan2(m.nodes(1, m.outer_nodes[i]), m.nodes(0, m.outer_nodes[i])) ==
          Approx(std::remainder(th, 2 * units::pi)).margin(1e-12));
  }
  // Conforming interface: the media elements of the last row and the adventitia elements of the first
  // share the interface nodes.
  for (int i = 0; i < m.n_circumferential; ++i) {
    const int em = m.element_index(i, m.n_radial_media - 1), ea = m.element_index(i, m.n_radial_media);
    CHECK(m.elements(1, em) == m.elements(0, ea));
    CHECK(m.elements(2, em) == m.elements(3, ea));
    CHECK(m.elements(1, em) == m.interface_nodes[i]);
  }
}

TEST_CASE("mesh: all Gauss-point Jacobians positive (counter-clockwise elements)", "[mesh]") {
  for (const char* shape : {"lobed", "circular"}) {
    Parameters p;
    p.geometry.shape = parse<SectionShape>(shape, "test");
    const Mesh m = build_mesh(p.geometry, p.calcification);
    double min_det = 1e300;
    for (int e = 0; e < m.num_elements(); ++e) {
      Eigen::Matrix<double, 2, 4> X;
      for (int a = 0; a < 4; ++a) X.col(a) = m.nodes.col(m.elements(a, e));
      for (int q = 0; q < 4; ++q) min_det = std::min(min_det, (X * q1::shape_derivatives(q1::gauss_point(q)).transpose()).determinant());
      CHECK(m.element_area(e) > 0);
    }
    CHECK(min_det > 0);
  }
}

TEST_CASE("mesh: layer areas converge to the analytic polar integrals at second order", "[mesh]") {
  for (const char* shape : {"lobed", "circular"}) {
    Parameters p;
    p.geometry.shape = parse<SectionShape>(shape, "test");
    GeometryParams g = p.geometry;
    if (std::string(shape) == "circular") g.eta_I = g.eta_M = g.eta_A = 0.0;  // the reference of the circle
    const Areas ex = analytic_areas(g);
    const double media_ex = ex.interface - ex.lumen, adv_ex = ex.outer - ex.interface;
    std::vector<double> err_media, err_adv;
    for (int ref : {1, 2, 4}) {
      p.geometry.mesh_refinement = ref;
      const Mesh m = build_mesh(p.geometry, p.calcification);
      const MeshAreas a = mesh_areas(m);
      err_media.push_back(std::abs(a.media - media_ex) / media_ex);
      err_adv.push_back(std::abs(a.adventitia - adv_ex) / adv_ex);
    }
    INFO(shape << " media errors " << err_media[0] << " " << err_media[1] << " " << err_media[2]);
    INFO(shape << " adventitia errors " << err_adv[0] << " " << err_adv[1] << " " << err_adv[2]);
    // The polygon inscribed in the boundaries: error O(h^2), below 1e-2 already on the default mesh.
    CHECK(err_media[0] < 1e-2);
    CHECK(err_adv[0] < 1e-2);
    for (int k = 0; k < 2; ++k) {
      CHECK(std::log2(err_media[k] / err_media[k + 1]) == Approx(2.0).margin(0.1));
      CHECK(std::log2(err_adv[k] / err_adv[k + 1]) == Approx(2.0).margin(0.1));
    }
  }
}

TEST_CASE("mesh: tissue tags and the calcified sector (MODEL.md §2)", "[mesh]") {
  Parameters p;
  {
    const Mesh m = build_mesh(p.geometry, p.calcification);
    for (int e = 0; e < m.num_elements(); ++e)
      CHECK(m.tissue[e] == (m.element_j(e) < m.n_radial_media ? Tissue::Media : Tissue::Adventitia));
  }
  p.calcification.enabled = true;  // 120 deg centred at 0, whole media thickness
  Mesh m = build_mesh(p.geometry, p.calcification);
  int n_calc = 0;
  double calc_area = 0, media_area = 0;
  for (int e = 0; e < m.num_elements(); ++e) {
    const int i = m.element_i(e), j = m.element_j(e);
    const double th = std::remainder(2 * units::pi * (i + 0.5) / m.n_circumferential, 2 * units::pi);
    const bool expect = j < m.n_radial_media && std::abs(th) <= units::pi / 3;
    CHECK((m.tissue[e] == Tissue::Calcified) == expect);
    if (m.tissue[e] == Tissue::Calcified) {
      ++n_calc;
      calc_area += m.element_area(e);
    }
    if (j < m.n_radial_media) media_area += m.element_area(e);
  }
  CHECK(n_calc == 32 * 10);  // 120/360 of 96 columns, all 10 media rows
  CHECK(calc_area / media_area == Approx(1.0 / 3.0).margin(0.05));  // "one third" (lobes shift it a little)
  // Partial thickness, off-centre sector.
  p.calcification.radial_start = 0.5;
  p.calcification.center = units::pi;
  p.calcification.span = units::pi / 2;
  m = build_mesh(p.geometry, p.calcification);
  n_calc = 0;
  for (int e = 0; e < m.num_elements(); ++e) {
    if (m.tissue[e] != Tissue::Calcified) continue;
    ++n_calc;
    CHECK(m.element_j(e) >= 5);
    CHECK(m.element_j(e) < 10);
    const double th = 2 * units::pi * (m.element_i(e) + 0.5) / m.n_circumferential;
    CHECK(std::abs(th - units::pi) <= units::pi / 4);
  }
  CHECK(n_calc == 24 * 5);
}

TEST_CASE("mesh: bad shape is an input error (parsed once, by the parameter registry)", "[mesh]") {
  Parameters p;
  CHECK_THROWS_WITH(apply_override(p, "geometry.shape=square"),
                    "--set geometry.shape: must be one of \"lobed\", \"circular\", got \"square\"");
  CHECK(p.geometry.shape == SectionShape::Lobed);  // unchanged
}
