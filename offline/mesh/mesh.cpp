#include "offline/mesh/mesh.h"

#include <cmath>

#include "common/errors.h"
#include "common/polygon.h"

namespace vasotone::offline {

const char* tissue_name(Tissue t) {
  switch (t) {
    case Tissue::Media: return "media";
    case Tissue::Adventitia: return "adventitia";
    case Tissue::Calcified: return "calcified";
  }
  return "unknown";
}

int Mesh::node_index(int i, int j) const {
  const int n = n_circumferential;
  const int ii = ((i % n) + n) % n;
  return j * n + ii;
}

double Mesh::element_area(int e) const {
  // Shoelace formula (common/polygon.h): exact for the straight-sided bilinear quadrilateral.
  return 0.5 * twice_signed_area(4, [&](std::size_t k) { return nodes.col(elements(static_cast<int>(k), e)); });
}

namespace {
bool circular(const GeometryParams& g) {
  switch (g.shape) {
    case SectionShape::Circular: return true;
    case SectionShape::Lobed: return false;
  }
  throw InternalError("geometry.shape " + std::to_string(static_cast<int>(g.shape)));
}
}  // namespace

// Eq. A.1: R_I = R_{s,0}^i + Delta^IM eta_I cos(gamma_I theta - theta_I).
double intima_radius(const GeometryParams& g, double theta) {
  const double eta = circular(g) ? 0.0 : g.eta_I;
  return g.inner_radius + g.intima_media_thickness * eta * std::cos(g.gamma_I * theta - g.theta_I);
}
// Eq. A.2: R_M = R_I + Delta^IM [1 + eta_M cos(gamma_M theta - theta_M)].
double interface_radius(const GeometryParams& g, double theta) {
  const double eta = circular(g) ? 0.0 : g.eta_M;
  return intima_radius(g, theta) + g.intima_media_thickness * (1.0 + eta * std::cos(g.gamma_M * theta - g.theta_M));
}
// Eq. A.3: R_A = R_M + Delta^A [1 + eta_A cos(gamma_A theta - theta_A)].
double outer_radius(const GeometryParams& g, double theta) {
  const double eta = circular(g) ? 0.0 : g.eta_A;
  return interface_radius(g, theta) + g.adventitia_thickness * (1.0 + eta * std::cos(g.gamma_A * theta - g.theta_A));
}

Mesh build_mesh(const GeometryParams& g, const CalcificationParams& c) {
  const bool circ = circular(g);
  const int nc = g.mesh_circumferential * g.mesh_refinement;
  const int nm = g.mesh_radial_media * g.mesh_refinement;
  const int na = g.mesh_radial_adventitia * g.mesh_refinement;
  if (nc < 8 || nm < 1 || na < 1) throw InputError("geometry: mesh needs >= 8 elements around and >= 1 per layer");
  // The rays from O must cross each boundary once with positive wall thickness everywhere.
  if (!circ) {
    if (g.intima_media_thickness * g.eta_I >= g.inner_radius)
      throw InputError("geometry: eta_I * intima_media_thickness must be < inner_radius (lumen would not be star-shaped)");
    if (g.gamma_I != std::round(g.gamma_I) || g.gamma_M != std::round(g.gamma_M) || g.gamma_A != std::round(g.gamma_A))
      throw InputError("geometry: gamma_I, gamma_M, gamma_A must be integers for a closed lobed boundary");
  }

  Mesh m;
  m.n_circumferential = nc;
  m.n_radial = nm + na;
  m.n_radial_media = nm;
  const int n_nodes = nc * (m.n_radial + 1);
  m.nodes.resize(2, n_nodes);
  for (int i = 0; i < nc; ++i) {
    const double th = 2.0 * units::pi * i / nc;
    const double rI = intima_radius(g, th), rM = interface_radius(g, th), rA = outer_radius(g, th);
    for (int j = 0; j <= m.n_radial; ++j) {
      const double r = j <= nm ? rI + (rM - rI) * j / nm : rM + (rA - rM) * (j - nm) / na;
      m.nodes.col(m.node_index(i, j)) << r * std::cos(th), r * std::sin(th);
    }
  }

  const int n_el = nc * m.n_radial;
  m.elements.resize(4, n_el);
  m.tissue.assign(n_el, Tissue::Media);
  const double two_pi = 2.0 * units::pi;
  for (int j = 0; j < m.n_radial; ++j) {
    for (int i = 0; i < nc; ++i) {
      const int e = m.element_index(i, j);
      m.elements.col(e) << m.node_index(i, j), m.node_index(i, j + 1), m.node_index(i + 1, j + 1), m.node_index(i + 1, j);
      if (j >= nm) {
        m.tissue[e] = Tissue::Adventitia;
        continue;
      }
      if (!c.enabled) continue;
      // docs/model.md §2: a media sector of angular span c.span centred at c.center, between the radial
      // fractions [radial_start, radial_end] of the media thickness; tagged by the element's centre.
      const double th = two_pi * (i + 0.5) / nc;
      double dth = std::fmod(th - c.center, two_pi);
      if (dth > units::pi) dth -= two_pi;
      if (dth < -units::pi) dth += two_pi;
      const double s = (j + 0.5) / nm;
      if (std::abs(dth) <= 0.5 * c.span && s >= c.radial_start && s <= c.radial_end) m.tissue[e] = Tissue::Calcified;
    }
  }

  for (int i = 0; i < nc; ++i) {
    m.intima_nodes.push_back(m.node_index(i, 0));
    m.interface_nodes.push_back(m.node_index(i, nm));
    m.outer_nodes.push_back(m.node_index(i, m.n_radial));
  }
  return m;
}

}  // namespace vasotone::offline
