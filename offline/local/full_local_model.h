#pragma once
// The full FE implementation of the runtime's LocalModel (runtime/local_model.h): chemistry + tone
// iteration + pressure sweep + Eq. 27 fit at every call, on one CrossSectionModel and WallChemistry per
// pathology kept between calls (warm starts: the next solve continues from the last converged one).
// Used by `vasotone run --full`, by the table model's fallback, and by the table-versus-full checks.
//
// Transients: advance() restores the start state's chemistry fields, solves the mechanics at q's p_mean
// with the lambda_a field that goes with them (the deformation the chemistry diffuses in during the step,
// as WallChemistry::advance does at each slow-step start), ramps N linearly from start.no_ratio to
// q.no_ratio over dt, integrates the chemistry (BDF2, steps <= chemistry.time_step_s) and sweeps the
// cross-section with the lambda_a field at the end of the step. State data = the chemistry-mesh fields
// u = C_NO/C_NO^b - 1 then v = C_ROS/C_ROS^b - 1.
#include <memory>

#include "common/parameters.h"
#include "runtime/local_model.h"

namespace vasotone::offline {

std::unique_ptr<LocalModel> make_full_local_model(const Parameters& p);

}  // namespace vasotone::offline
