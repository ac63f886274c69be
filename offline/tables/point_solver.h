#pragma once
// The builder's point solver for real tables: solve_local_steady at (N, p_mean) with the variant's
// parameters, converted to a table::PointData; at the transient points (PointSpec::transient) also the
// chemistry's step response and its lag fit (offline/local/step_response.h).
#include "common/table/table_io.h"
#include "offline/tables/builder.h"

namespace vasotone::offline {

struct PointSolverOptions {
  double step_dN = 0.05;         // size of the N step whose response is fitted
  double step_duration = 1800;   // s of response simulated (the slowest wall mode is ~2 min)
};

table::PointData solve_table_point(const Parameters& variant_params, const PointSpec& s,
                                   const PointSolverOptions& o = {});

}  // namespace vasotone::offline
