#pragma once
// The full FE implementation of the runtime's LocalModel (runtime/local/local_model.h): chemistry + tone
// iteration + pressure sweep + Eq. 27 fit at every call, on one CrossSectionModel and WallChemistry per
// pathology kept between calls (warm starts: the next solve continues from the last converged one).
// Used by `vasotone run --full`, by the table model's fallback, and by the table-versus-full checks.
//
// Transients: advance() restores the start state's chemistry fields, solves the mechanics at q's p_mean
// with the lambda_a field that goes with them (the deformation the chemistry diffuses in during the step,
// as WallChemistry::advance does at each slow-step start), ramps N linearly from start.no_ratio to
// q.no_ratio over dt, integrates the chemistry (BDF2, steps <= chemistry.time_step_s) and sweeps the
// cross-section with the lambda_a field at the end of the step. State data = the chemistry-mesh fields
// u = C_NO/C_NO^b - 1 then v = C_ROS/C_ROS^b - 1, then the lambda_a field that goes with them (one value per
// mechanics element: LocalModel::active_stretch); owns() tells a state of this model by that size.
//
// Warm starts (issue 6, the --full speed): between two evaluations the lambda_a field changes little, so
// each sweep point and the mechanics at p_mean are solved by Newton from the previous evaluation's
// solution at the same pressure (CrossSectionModel::solve_warm: chord iterations on that solution's
// factorization, then full Newton), not by continuation through the load steps; the continuation stays
// as the fallback when that fails. Same residual test, so the same answers within the Newton tolerance.
// The table builder calls pressure_sweep() without warm starts and is unaffected. With the environment
// variable VASOTONE_FULL_STATS set, the model prints on stderr at the end where the time went and how
// often the warm starts worked / fell back.
#include <memory>

#include "common/parameters.h"
#include "runtime/local/local_model.h"

namespace vasotone::offline {

std::unique_ptr<LocalModel> make_full_local_model(const Parameters& p);

}  // namespace vasotone::offline
