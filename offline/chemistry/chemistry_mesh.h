#pragma once
// The chemistry's mesh: the mechanics mesh with its first (intima) element row split radially into
// graded sub-layers.
//
// Why: Eq. 22 has a fast NO-ROS mode (rate eta + K_RNS (C_NO^b + C_ROS^b) ~ 48/s, reaction length
// sqrt(D / 48 s^-1) ~ 4 um) that is excited at the intima, where Eq. 23a holds ROS at C_ROS^b while the
// tissue just inside sits on the slow manifold (Delta ROS ~ -Delta NO). On the mechanics mesh (80 um
// elements) that layer is invisible at the nodes but spoils the element averages of the first row: the
// media means are off by 1.4 % (NO) and 3.3 % (ROS) against a resolved 1D solution at +-50 % TAWSS
// (tests/verification/chemistry). The default eight sub-layers growing by 1.4 (first 2.3 um) bring the
// media means within 0.2 % and the nodal profile within 0.5 % (chemistry.intima_sublayers, _ratio).
//
// The sub-layer nodes lie on the radial edges (i, 0)-(i, 1) of the parent elements, so each sub-element is
// the image of a strip xi in [xi_k, xi_k+1] of its parent under the parent's bilinear map, in the reference
// and in any current configuration: the chemistry sees exactly the mechanics' isoparametric deformation.
// The refined mesh keeps the structured numbering of offline/mesh/mesh.h (n_radial grows).
#include <vector>

#include <Eigen/Dense>

#include "offline/mesh/mesh.h"

namespace vasotone::offline {

struct ChemistryMesh {
  Mesh mesh;                  // refined mesh (structured numbering, intima at j = 0)
  int sublayers = 1;          // sub-layers in the parent row j = 0
  std::vector<double> s;      // sublayers + 1 edge fractions of the sub-layer boundaries, s[0] = 0, s.back() = 1
  std::vector<int> parent;    // chemistry element -> mechanics element
  std::vector<int> parent_node_to_chem;  // mechanics node -> chemistry node at the same point
  int n_parent_nodes = 0, n_parent_elements = 0;

  // Chemistry-mesh positions from mechanics-mesh positions (reference or current), 2 x n_parent_nodes.
  Eigen::Matrix2Xd interpolate(const Eigen::Matrix2Xd& parent_nodes) const;
  // Nodal field on the mechanics nodes (the chemistry value at the same point).
  Eigen::VectorXd restrict_nodal(const Eigen::VectorXd& chem_nodal) const;
  // Mechanics-element averages (reference volume) from chemistry-element averages.
  Eigen::VectorXd parent_average(const Eigen::VectorXd& chem_element_average) const;
  // Reference area of each chemistry element (for the parent averages).
  std::vector<double> area;
};

// Splits row j = 0 of the structured mesh m into `sublayers` layers whose thicknesses (as fractions of the
// parent edge) grow geometrically by `ratio` from the intima. sublayers = 1 returns m unchanged.
ChemistryMesh refine_intima(const Mesh& m, int sublayers, double ratio);

}  // namespace vasotone::offline
