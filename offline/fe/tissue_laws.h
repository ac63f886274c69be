#pragma once
// The constitutive laws the cross-section uses, one per tissue tag.
#include <array>
#include <memory>

#include "common/parameters.h"
#include "offline/materials/material.h"

namespace vasotone::offline {

// One constitutive law per tissue tag (law[static_cast<int>(Tissue)]: media, adventitia, calcified), plus
// the SMC part alone, used only for the output field sigma_theta_smc (null: reported as 0).
struct TissueLaws {
  std::array<std::shared_ptr<const Material>, 3> law;
  std::shared_ptr<const Material> smc;
};
// The paper's laws from the parameters: media ECM + SMC (Eq. 11, 16), adventitia ECM, calcified Yeoh
// (offline/materials). The volumetric part of Eq. 5 is added by the element, with kappa of the layer
// (calcified tissue: media.bulk_modulus).
TissueLaws tissue_laws(const Parameters& p);

}  // namespace vasotone::offline
