#include "offline/chemistry/chemistry_mesh.h"

#include <cmath>

#include "common/errors.h"

namespace vasotone::offline {

ChemistryMesh refine_intima(const Mesh& m, int sublayers, double ratio) {
  if (sublayers < 1) throw InputError("chemistry.intima_sublayers must be >= 1, got " + std::to_string(sublayers));
  if (!(ratio >= 1.0)) throw InputError("chemistry.intima_sublayer_ratio must be >= 1");
  const int nc = m.n_circumferential;
  if (nc < 3 || m.n_radial < 1 || m.n_radial_media < 1 || m.num_nodes() != nc * (m.n_radial + 1) ||
      m.num_elements() != nc * m.n_radial)
    throw InputError("chemistry: the mesh is not the structured (i, j) mesh of offline/mesh/mesh.h");
  ChemistryMesh out;
  out.sublayers = sublayers;
  out.n_parent_nodes = m.num_nodes();
  out.n_parent_elements = m.num_elements();
  // Edge fractions of the sub-layer boundaries: geometric thicknesses h, h q, h q^2, ... summing to 1.
  out.s.assign(sublayers + 1, 0.0);
  double total = 0, h = 1;
  for (int k = 0; k < sublayers; ++k, h *= ratio) total += h;
  h = 1.0 / total;
  for (int k = 0; k < sublayers; ++k, h *= ratio) out.s[k + 1] = out.s[k] + h;
  out.s[sublayers] = 1.0;

  Mesh& c = out.mesh;
  c.n_circumferential = nc;
  c.n_radial = m.n_radial + sublayers - 1;
  c.n_radial_media = m.n_radial_media + sublayers - 1;
  c.nodes.resize(2, nc * (c.n_radial + 1));
  out.parent_node_to_chem.assign(m.num_nodes(), -1);
  for (int i = 0; i < nc; ++i)
    for (int j = 0; j <= m.n_radial; ++j)
      out.parent_node_to_chem[m.node_index(i, j)] = c.node_index(i, j == 0 ? 0 : j + sublayers - 1);
  c.nodes = out.interpolate(m.nodes);

  c.elements.resize(4, nc * c.n_radial);
  c.tissue.resize(nc * c.n_radial);
  out.parent.resize(nc * c.n_radial);
  for (int j = 0; j < c.n_radial; ++j)
    for (int i = 0; i < nc; ++i) {
      const int e = c.element_index(i, j);
      c.elements.col(e) << c.node_index(i, j), c.node_index(i, j + 1), c.node_index(i + 1, j + 1), c.node_index(i + 1, j);
      const int pe = m.element_index(i, j < sublayers ? 0 : j - sublayers + 1);
      out.parent[e] = pe;
      c.tissue[e] = m.tissue[pe];
    }
  for (int i = 0; i < nc; ++i) {
    c.intima_nodes.push_back(c.node_index(i, 0));
    c.interface_nodes.push_back(c.node_index(i, c.n_radial_media));
    c.outer_nodes.push_back(c.node_index(i, c.n_radial));
  }
  out.area.resize(c.num_elements());
  for (int e = 0; e < c.num_elements(); ++e) out.area[e] = c.element_area(e);
  return out;
}

Eigen::Matrix2Xd ChemistryMesh::interpolate(const Eigen::Matrix2Xd& x) const {
  if (x.cols() != n_parent_nodes) throw InputError("chemistry: positions must be given at the mechanics nodes");
  const int nc = mesh.n_circumferential;
  Eigen::Matrix2Xd out(2, mesh.num_nodes());
  for (int i = 0; i < nc; ++i) {
    // Parent nodes (i, 0) and (i, 1) have chemistry indices (i, 0) and (i, sublayers).
    const int a = i, b = nc + i;  // mechanics node_index(i, 0), node_index(i, 1)
    for (int j = 0; j <= sublayers; ++j) out.col(mesh.node_index(i, j)) = (1 - s[j]) * x.col(a) + s[j] * x.col(b);
  }
  for (int p = 0; p < n_parent_nodes; ++p)
    if (p >= 2 * nc) out.col(parent_node_to_chem[p]) = x.col(p);
  return out;
}

Eigen::VectorXd ChemistryMesh::restrict_nodal(const Eigen::VectorXd& f) const {
  if (f.size() != mesh.num_nodes()) throw InputError("chemistry: nodal field must live on the chemistry mesh");
  Eigen::VectorXd out(n_parent_nodes);
  for (int p = 0; p < n_parent_nodes; ++p) out[p] = f[parent_node_to_chem[p]];
  return out;
}

Eigen::VectorXd ChemistryMesh::parent_average(const Eigen::VectorXd& avg) const {
  if (avg.size() != mesh.num_elements()) throw InputError("chemistry: element field must live on the chemistry mesh");
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(n_parent_elements), vol = Eigen::VectorXd::Zero(n_parent_elements);
  for (int e = 0; e < mesh.num_elements(); ++e) {
    sum[parent[e]] += area[e] * avg[e];
    vol[parent[e]] += area[e];
  }
  return sum.cwiseQuotient(vol);
}

}  // namespace vasotone::offline
