#pragma once
// Test meshes for the chemistry: a structured annulus filling offline::Mesh with the numbering of
// offline/mesh/mesh.h (node (i, j) -> j n_c + i, element nodes (i,j), (i,j+1), (i+1,j+1), (i+1,j)),
// so the solver is tested independently of the mesh generator. Optional geometric radial grading
// towards the intima (ratio q between consecutive radial sizes) and a calcified sector.
#include <cmath>
#include <vector>

#include "offline/mesh/mesh.h"

namespace chem_test {

struct AnnulusSpec {
  double r_i = 5.55e-3, r_m = 6.35e-3, r_o = 6.75e-3;  // intima, interface, outer radius (m)
  int n_circ = 96, n_media = 10, n_adv = 6;
  double grading = 1.0;            // radial size ratio between consecutive layers (1 = uniform)
  int intima_sublayers = 0;        // > 0: the first media layer split into this many layers, geometric
  double intima_ratio = 1.6;       //   with this growth ratio from the intima
  bool calcified = false;          // media sector |theta| <= span/2 tagged calcified
  double calc_span = 2.0 * 3.14159265358979323846 / 3.0;
};

// Radii of the layer boundaries j = 0..n in [a, b], geometric with ratio q.
inline std::vector<double> graded(double a, double b, int n, double q) {
  std::vector<double> r(n + 1);
  double total = 0, h = 1;
  for (int k = 0; k < n; ++k, h *= q) total += h;
  r[0] = a;
  h = (b - a) / total;
  for (int k = 0; k < n; ++k, h *= q) r[k + 1] = r[k] + h;
  r[n] = b;
  return r;
}

inline vasotone::offline::Mesh annulus(const AnnulusSpec& s) {
  using vasotone::offline::Tissue;
  vasotone::offline::Mesh m;
  std::vector<double> rad = graded(s.r_i, s.r_m, s.n_media, s.grading);
  int n_media = s.n_media;
  if (s.intima_sublayers > 0) {
    const std::vector<double> sub = graded(rad[0], rad[1], s.intima_sublayers, s.intima_ratio);
    rad.erase(rad.begin(), rad.begin() + 2);
    rad.insert(rad.begin(), sub.begin(), sub.end());
    n_media += s.intima_sublayers - 1;
  }
  m.n_circumferential = s.n_circ;
  m.n_radial = n_media + s.n_adv;
  m.n_radial_media = n_media;
  const std::vector<double> ra = graded(s.r_m, s.r_o, s.n_adv, s.grading);
  rad.insert(rad.end(), ra.begin() + 1, ra.end());
  const double pi = 3.14159265358979323846;
  m.nodes.resize(2, s.n_circ * (m.n_radial + 1));
  for (int j = 0; j <= m.n_radial; ++j)
    for (int i = 0; i < s.n_circ; ++i) {
      const double th = 2 * pi * i / s.n_circ;
      m.nodes.col(m.node_index(i, j)) << rad[j] * std::cos(th), rad[j] * std::sin(th);
    }
  m.elements.resize(4, s.n_circ * m.n_radial);
  m.tissue.assign(s.n_circ * m.n_radial, Tissue::Media);
  for (int j = 0; j < m.n_radial; ++j)
    for (int i = 0; i < s.n_circ; ++i) {
      const int e = j * s.n_circ + i;
      m.elements.col(e) << m.node_index(i, j), m.node_index(i, j + 1), m.node_index(i + 1, j + 1), m.node_index(i + 1, j);
      if (j >= n_media) {
        m.tissue[e] = Tissue::Adventitia;
      } else if (s.calcified) {
        double th = 2 * pi * (i + 0.5) / s.n_circ;
        if (th > pi) th -= 2 * pi;
        if (std::abs(th) <= 0.5 * s.calc_span) m.tissue[e] = Tissue::Calcified;
      }
    }
  for (int i = 0; i < s.n_circ; ++i) {
    m.intima_nodes.push_back(m.node_index(i, 0));
    m.interface_nodes.push_back(m.node_index(i, n_media));
    m.outer_nodes.push_back(m.node_index(i, m.n_radial));
  }
  return m;
}

// The common case: uniform layers, the given counts, optionally the calcified sector.
inline vasotone::offline::Mesh annulus(int n_circ, int n_media, int n_adv, bool calcified = false) {
  AnnulusSpec s;
  s.n_circ = n_circ;
  s.n_media = n_media;
  s.n_adv = n_adv;
  s.calcified = calcified;
  return annulus(s);
}

}  // namespace chem_test
