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
#include <string>
#include <vector>

#include "common/local_state.h"
#include "common/parameters.h"
#include "offline/sweep/pressure_sweep.h"
#include "runtime/local/local_model.h"

namespace vasotone::offline {

struct WallSummary;

// The state's sweep, fit and media means (no fields, no statistics) from a converged chemistry's summary and the
// sweep at its lambda_a field: the part solve_local_steady and the full LocalModel (full_local_model.cpp) share.
LocalSteadyState local_state_summary(const WallSummary& sum, const SweepResult& sw);
// The runtime's response to that state when the full model computed it: the lumen law (Eq. 27 fit, or the PCHIP
// of the sweep with law == "pchip", over the sweep's range), the media means and the unloaded radius.
LocalResponse steady_response(const LocalSteadyState& s, SurrogateLaw law, const char* what);

// The steady state at (N, p_mean), fields and solver statistics included. Throws SolverError (what failed, at
// which N and p_mean) when the chemistry, the mechanics or the fit fails; InputError for N < 0 or p_mean < 0.
// `sweep` (optional): a sweep already computed for this element state, used instead of running one (the
// table builder passes the one sweep of a variant without tone regulation, whose lambda_a field does not
// depend on N or p_mean).
LocalSteadyState solve_local_steady(const Parameters& p, double no_ratio, double mean_pressure,
                                    const SweepResult* sweep = nullptr);
// The sweep of a variant without tone regulation (lambda_a = lambda_b in the healthy media, Sect. 3.2.2),
// computed on a fresh model from the reference state: the same for every N and p_mean. InputError if
// p.tone.regulation is true.
SweepResult unregulated_sweep(const Parameters& p);

}  // namespace vasotone::offline
