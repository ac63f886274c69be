#pragma once
// The steady state of the local model at one (variant, p_mean, N): the one value type for it across the three
// places that hold it (paper Sect. 2.3, Fig. 6 "local model" box):
//   the offline solver that computes it (offline/local/local_steady.h solve_local_steady),
//   the table that stores one per grid point (common/table/table_io.h PointData adds the step-response fit; written
//     and read by common/table/table_io.cpp and the builder's checkpoints, offline/tables/checkpoint.cpp),
//   the runtime, which turns it into its LocalResponse (runtime/local/local_model.h steady_response) or interpolates
//     the table's (runtime/local/local_model_table.h).
// SI throughout.
#include <algorithm>
#include <cmath>
#include <vector>

#include "common/media_means.h"
#include "common/surrogate.h"
#include "common/units.h"

namespace vasotone {

// Solver statistics of one local steady solve (deterministic counts only).
struct LocalSolverStats {
  int tone_iterations = 0;  // chemistry <-> mechanics fixed-point iterations at p_mean
  int chem_iterations = 0;  // Newton iterations of the chemistry solves
  int fe_iterations = 0;    // Newton iterations of the FE solves (tone iteration + sweep)
  int fit_evaluations = 0;  // objective evaluations of the Eq. 27 fit
};

struct LocalSteadyState {
  std::vector<double> c_no, c_ros;         // nodal on the mechanics mesh, mol/m^3 (empty: a table read without fields)
  std::vector<double> lambda_a, lambda_s;  // per element, 1 without SMC (empty: a table read without fields)
  std::vector<double> sweep_pressure;      // Pa, n_sweep points from 0 (SweepParams::pressure)
  std::vector<double> sweep_area;          // m^2, the FE lumen area at each
  Eq27 fit;                                // the constrained Eq. 27 fit to the sweep
  double fit_rms = 0;                      // m^2
  MediaMeans media;                        // over the healthy media (common/media_means.h)
  double unloaded_area = 0;                // FE lumen area at p = 0 (sweep_area[0]), m^2
  LocalSolverStats stats;
  // sqrt(A(0) / pi), m.
  double unloaded_radius() const { return std::sqrt(std::max(unloaded_area, 0.0) / units::pi); }
};

}  // namespace vasotone
