#pragma once
// VTU output (VTK XML UnstructuredGrid, ascii, ParaView-readable) of the deformed cross-section:
// points at the current positions (z = 0), VTK_QUAD cells, point data "displacement", cell data
// lambda_a, lambda_s, lambda_theta, J, pressure, sigma_theta, sigma_theta_smc, cauchy (3x3, Pa), tissue.
// Other modules add their own fields (e.g. the chemistry's C_NO) through VtuExtraFields.
#include <map>
#include <string>
#include <vector>

#include "offline/fe/cross_section_model.h"

namespace vasotone::offline {

struct VtuExtraFields {
  std::map<std::string, std::vector<double>> cell_scalars;   // one value per element
  std::map<std::string, std::vector<double>> point_scalars;  // one value per node
};

// Writes the model's last converged state to `path`; throws InputError if the file cannot be written
// and std::invalid_argument if an extra field has the wrong length.
void write_vtu(const std::string& path, const CrossSectionModel& model, const VtuExtraFields& extra = {});

}  // namespace vasotone::offline
