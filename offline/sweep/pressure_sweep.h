#pragma once
// The pressure sweep of the local model (paper Sect. 2.3, 2.4.1): from the unloaded state at the given
// inelastic field, p = 0 .. p_max in n_p steps (n_p + 1 points including p = 0; SweepParams::pressure: equal or graded), the current lumen
// area at each point, and the constrained fit of the Eq. 27 surrogate to those pairs.
#include <functional>
#include <string>
#include <vector>

#include "common/parameters.h"
#include "common/surrogate.h"
#include "offline/fe/cross_section_model.h"

namespace vasotone::offline {

// Least-squares fit of Eq. 27, A(p) = a / (1 + exp(-b (p/c - 1))) + d, to (p_k, A_k) with c > 0 (SI).
struct SurrogateFit {
  Surrogate surrogate;   // SI: a, d in m^2, c in Pa
  double rms = 0.0;      // sqrt(mean (A(p_k) - A_k)^2), m^2
  int starts = 0;        // multi-start local solves tried
  int evaluations = 0;   // objective evaluations in all
};
SurrogateFit fit_surrogate(const std::vector<double>& pressure, const std::vector<double>& area);

struct SweepResult {
  std::vector<double> pressure;  // Pa
  std::vector<double> area;      // m^2
  SurrogateFit fit;
  int newton_iterations = 0;     // for the whole sweep including reaching the unloaded state
  int factorizations = 0;
  double seconds = 0.0;          // wall time of the FE solves (fit excluded)
  double fit_seconds = 0.0;
};

// Called after every converged sweep point (index k, pressure p) with the model in that state, e.g. to
// write a VTU file or to evaluate fields at that pressure.
using SweepObserver = std::function<void(int k, double pressure, const CrossSectionModel& model)>;

// Runs the sweep from the unloaded state at `state` (reached by solve(0, state), i.e. by continuation
// from the model's last converged solution). The model is left at p = 0 with `state` at the end.
SweepResult pressure_sweep(CrossSectionModel& model, const std::vector<InelasticState>& state, const SweepParams& sweep,
                           const SweepObserver& observer = {});

// Per-sweep-point warm starts for repeated sweeps of one model at slowly changing fields (the full local
// model, offline/local/full_local_model.cpp; the table builder does not use them). Kept by the caller
// between calls; entry k is the converged solution at sweep pressure k of the previous call.
struct SweepWarmStarts {
  std::vector<CrossSectionModel::WarmStart> points;
  int warm_points = 0;  // sweep points solved from their warm start (CrossSectionModel::solve_warm)
  int cold_points = 0;  // solved by the continuation of the plain sweep: no warm start yet
  int fallbacks = 0;    // the warm start failed: solved by the continuation (load steps from the previous point)
  int field_paths = 0;  // the continuation failed too: solved from the warm start along the field (solve_from_warm)
  void add_counts(const SweepWarmStarts& o) {
    warm_points += o.warm_points;
    cold_points += o.cold_points;
    fallbacks += o.fallbacks;
    field_paths += o.field_paths;
  }
};
// The same sweep (same pressures, same convergence test, same result within the Newton tolerance), each
// point solved by Newton from `warm.points[k]` when it holds one; when it does not, or that Newton fails,
// by continuation from the previous point as pressure_sweep() does; where that continuation fails (a limit point of
// the pressure path), by the homotopy in the field alone from the warm start (CrossSectionModel::solve_from_warm).
// At p = 0, where the unloaded wall can have more than one equilibrium, only chord iterations from the warm start
// are accepted (else the continuation from the model's last solution, as in pressure_sweep()). Updates `warm` to
// this call's solutions.
SweepResult pressure_sweep(CrossSectionModel& model, const std::vector<InelasticState>& state, const SweepParams& sweep,
                           SweepWarmStarts& warm, const SweepObserver& observer = {});
// The same warm-started sweep on several models of the same parameters, one thread each: p = 0 first on
// models[0] (from its last solution, as above), then the points k >= 1 dealt round-robin (k - 1) mod M, each
// model solving its points in increasing order (warm start, else continuation from that model's previous
// point). Every point passes the same residual test, so the result equals the one-model sweep within the
// Newton tolerance. models[0] is left at p = 0; warm[m] belongs to models[m]. One model: the sweep above.
SweepResult pressure_sweep(const std::vector<CrossSectionModel*>& models, const std::vector<InelasticState>& state,
                           const SweepParams& sweep, std::vector<SweepWarmStarts>& warm);

}  // namespace vasotone::offline
