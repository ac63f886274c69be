#pragma once
// The full local model at one state of the endothelium (paper Sect. 2.3, Fig. 6 "local model" box), in
// one function: steady chemistry (Eq. 22-23) at the endothelial NO ratio N = C_NO,e / C_NO^b with ROS at
// basal (Eq. 24a), iterated with the mechanics at the cycle-mean pressure p_mean (tone: Eq. 25-26; the
// chemistry diffuses in that configuration, docs/model.md §2), then the pressure sweep 0..p_max from the
// unloaded state with the converged lambda_a field and the Eq. 27 fit (Sect. 2.3, 2.4.1).
// Built on offline/chemistry (WallChemistry) and offline/sweep (pressure_sweep, fit_surrogate).
//
// Deterministic: a fresh CrossSectionModel and WallChemistry per call, started from the basal state, so
// the result depends only on (parameters, N, p_mean) — what the table builder needs for bitwise
// reproducible, order-independent builds.
#include <vector>

#include <Eigen/Dense>

#include "common/parameters.h"
#include "offline/sweep/pressure_sweep.h"

namespace vasotone::offline {

struct LocalSteadySolution {
  Eigen::VectorXd c_no, c_ros;             // nodal on the mechanics mesh, mol/m^3
  std::vector<double> lambda_a, lambda_s;  // per element (1 without SMC)
  std::vector<double> sweep_pressure;      // Pa, n_p + 1 points from 0
  std::vector<double> sweep_area;          // m^2
  SurrogateFit fit;                        // Eq. 27, SI
  double no_media_mean = 1, ros_media_mean = 1, lambda_a_media_mean = 0;  // healthy media, area mean
  double unloaded_area = 0;                // sweep_area[0], m^2
  double unloaded_radius = 0;              // sqrt(unloaded_area / pi), m
  // solver statistics
  int tone_iterations = 0;                 // chemistry <-> mechanics iterations
  int chem_newton_iterations = 0;
  int fe_newton_iterations = 0;            // tone iteration + sweep
  int fit_evaluations = 0;
  double seconds = 0;                      // wall time (not reproducible)
};

// Throws SolverError (what failed, at which N and p_mean) when the chemistry, the mechanics or the fit
// fails; InputError for N < 0 or p_mean < 0.
// `sweep` (optional): a sweep already computed for this element state, used instead of running one (the
// table builder passes the one sweep of a variant without tone regulation, whose lambda_a field does not
// depend on N or p_mean).
LocalSteadySolution solve_local_steady(const Parameters& p, double no_ratio, double mean_pressure,
                                       const SweepResult* sweep = nullptr);
// The sweep of a variant without tone regulation (lambda_a = lambda_b in the healthy media, Sect. 3.2.2),
// computed on a fresh model from the reference state: the same for every N and p_mean. InputError if
// p.tone.regulation is true.
SweepResult unregulated_sweep(const Parameters& p);

}  // namespace vasotone::offline
