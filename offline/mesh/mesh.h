#pragma once
// The cross-section mesh shared by mechanics and chemistry: bilinear quadrilaterals, counter-clockwise
// node order, structured in (circumferential i, radial j) with the intima at j = 0. Coordinates in m,
// in the reference (unloaded) configuration, centre O at the origin.
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace vasotone::offline {

enum class Tissue : int { Media = 0, Adventitia = 1, Calcified = 2 };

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
};

}  // namespace vasotone::offline
