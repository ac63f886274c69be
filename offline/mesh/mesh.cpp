#include "offline/mesh/mesh.h"

namespace vasotone::offline {

int Mesh::node_index(int i, int j) const {
  const int n = n_circumferential;
  const int ii = ((i % n) + n) % n;
  return j * n + ii;
}

}  // namespace vasotone::offline
