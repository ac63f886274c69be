// Builds the tissue laws of the cross-section from offline/materials.
#include "offline/fe/tissue_laws.h"

#include "offline/materials/laws.h"

namespace vasotone::offline {

TissueLaws tissue_laws(const Parameters& p) {
  TissueLaws t;
  t.law[0] = std::make_shared<TissueMaterial>(TissueMaterial::layer(p.media, p.mechanics, "media"));
  t.law[1] = std::make_shared<TissueMaterial>(TissueMaterial::layer(p.adventitia, p.mechanics, "adventitia"));
  t.law[2] = std::make_shared<TissueMaterial>(TissueMaterial::calcified(p.calcification, "calcification"));
  if (p.media.smc) t.smc = std::make_shared<SmoothMuscle>(p.media.smc_stiffness, p.media.smc_max_stress);
  return t;
}

}  // namespace vasotone::offline
