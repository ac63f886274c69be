#pragma once
// The cross-section mesh shared by mechanics and chemistry: bilinear quadrilaterals, counter-clockwise
// node order, structured in (circumferential i, radial j) with the intima at j = 0. Coordinates in m,
// in the reference (unloaded) configuration, centre O at the origin.
//
// Numbering (fixed, other modules may rely on it):
//   node (i, j)    -> j * n_circumferential + i,   i = 0..n_c-1 (theta_i = 2 pi i / n_c), j = 0..n_radial
//   element (i, j) -> j * n_circumferential + i,   j = 0..n_radial-1; media for j < n_radial_media
//   element nodes  -> (i, j), (i, j+1), (i+1, j+1), (i+1, j): the local xi axis runs outward (e_r), eta
//                     around (e_theta), so e_r x e_theta = e_z gives a positive Jacobian.
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "common/parameters.h"

namespace vasotone::offline {

enum class Tissue : int { Media = 0, Adventitia = 1, Calcified = 2 };
const char* tissue_name(Tissue t);

struct Mesh {
  Eigen::Matrix2Xd nodes;          // 2 x n_nodes
  Eigen::Matrix4Xi elements;       // 4 x n_elements, node indices, counter-clockwise
  std::vector<Tissue> tissue;      // per element
  std::vector<int> intima_nodes;   // ordered counter-clockwise around the lumen (closed loop, no repeat)
  std::vector<int> outer_nodes;    // ordered counter-clockwise on the outer boundary
  std::vector<int> interface_nodes;  // media-adventitia interface, ordered
  int n_circumferential = 0;       // elements around
  int n_radial = 0;                // element layers across the wall (media + adventitia)
  int n_radial_media = 0;          // element layers in the media (j < n_radial_media)

  int num_nodes() const { return static_cast<int>(nodes.cols()); }
  int num_elements() const { return static_cast<int>(elements.cols()); }
  // Node index of structured position (i circumferential mod n_circumferential, j radial 0..n_radial).
  int node_index(int i, int j) const;
  // Element index of structured position (i mod n_circumferential, j = 0..n_radial-1).
  int element_index(int i, int j) const { return node_index(i, j); }
  // Structured position of an element.
  int element_i(int e) const { return e % n_circumferential; }
  int element_j(int e) const { return e / n_circumferential; }
  // Reference area of element e (exact for the bilinear map), m^2.
  double element_area(int e) const;
};

// Appendix A boundary radii at polar angle theta (rad), m. "circular" shape: all eta = 0.
double intima_radius(const GeometryParams& g, double theta);      // Eq. A.1
double interface_radius(const GeometryParams& g, double theta);   // Eq. A.2
double outer_radius(const GeometryParams& g, double theta);       // Eq. A.3

// The structured mesh of Appendix A (or the circular variant): nodes at theta_i = 2 pi i / n_c on
// rays from O, radially uniform in each layer between the boundaries, element counts from g (times
// g.mesh_refinement), tissue tags with the calcified media sector of c (docs/model.md §2) when enabled.
Mesh build_mesh(const GeometryParams& g, const CalcificationParams& c);

}  // namespace vasotone::offline
