#pragma once
// The slow-time driver of a study (paper Sect. 2.3, 2.4.3, Fig. 6): at every slow step t_k the heart rate
// f_h(t_k) sets the inflow, and for every active segment the TAWSS fixed point (Eq. 32-33) couples its
// local model (through N = C_NO,e/C_NO^b, Eq. 24/29) with the global network. Step 0 is the equilibrium at
// t = 0 with steady chemistry; later steps advance the chemistry over delta t_k from the committed state.
// In "local" mode (Sect. 3.1) the TAWSS is prescribed and only the local model runs.
//
// tau_b (Eq. 24b) is computed first: the TAWSS of the basal state (healthy cross-sections, N = 1, i.e.
// uniform lambda_a = lambda_b) from the global model at the schedule's t = 0 heart rate (Sect. 2.4.2).
//
// Reading guide: one coupled slow step, from the driver to the element kernel.
//   run_scenario (scenario_runner.cpp): basal_equilibrium -> tau_b; then per step k: SlowStepSolver::solve,
//     the law-range check, SlowStepSolver::commit (runtime/coupling/slow_step.h: what is carried, iterated, committed).
//   SlowStepSolver::solve (slow_step.cpp): plan_step (LocalModel::plan_step: who answers the step), initial_guess
//     (the fixed point on LocalModel::advance_estimate where a plan offers one) -> solve_fixed_point (then
//     LocalModel::replan, once more where a model moved the step) -> solve_tawss_fixed_point
//     (runtime/coupling/fixed_point.h, Aitken-Steffensen, Eq. 32-33) calling transfer(tau) = evaluate(tau): per active
//     segment LocalModel::advance at N(tau) (Eq. 24a, 29), its Eq. 27 law into the Network, then solve_periodic
//     (runtime/global/periodic.h: the global 0D network over beats, runtime/global/network.h) -> the TAWSS g(tau).
//   LocalModel::advance on the table path is CompositeLocalModel::advance (runtime/local/composite_local_model.h):
//     TableSteadyModel::usable (runtime/local/local_model_table.h), HandOverPolicy (runtime/local/hand_over_policy.h),
//     then LagTransientModel::advance (runtime/local/lag_transient_model.h: lags, TableInterpolator) or the full model.
//   The full model (offline/local/full_local_model.cpp, FullLocalModel::advance): WallChemistry::advance
//     (offline/chemistry/wall_chemistry.cpp: NO/ROS reaction-diffusion Eq. 22-23 with the tone maps Eq. 25-26,
//     offline/chemistry/reaction_diffusion.cpp), then respond(): pressure_sweep (offline/sweep/pressure_sweep.cpp)
//     of CrossSectionModel solves (offline/fe/cross_section_model.cpp: Newton, assembly) whose element kernel is
//     q1p0_element (offline/fe/element.h), and the Eq. 27 fit.
#include <functional>
#include <string>
#include <vector>

#include "common/parameters.h"
#include "runtime/coupling/scenario_result.h"
#include "runtime/global/periodic.h"
#include "runtime/local/local_model.h"

namespace vasotone {

// What run_scenario does when a segment's pressure over a beat leaves the range [p_lo, p_hi] its lumen law was
// built on (common/surrogate.h): stop (the step fails naming segment, pressure and range; always with
// `strict`, i.e. --fallback=error), or record a note and go on with the extrapolated law.
struct RangePolicy {
  bool stop = true;    // surrogate.out_of_range == "error"
  bool strict = false; // --fallback=error: stop whatever surrogate.out_of_range says
};

// schedule_value (the heart-rate and TAWSS schedules): runtime/coupling/slow_step.h.

// tau_b as run_scenario computes it, without the slow steps (the default tau_b of `local chem` / `local sweep`):
// the basal equilibrium of the global model (healthy cross-sections at N = 1, the t = 0 heart rate of the
// scenario schedule), one local model per active segment from make_local. Throws SolverError / InputError.
struct BasalTawss {
  double tau_b = 0;                    // Pa, of the first active segment
  std::string segment;                 // its name
  std::vector<std::string> active;     // active segment names
  std::vector<double> tau_b_segments;  // Pa, per active segment (same order)
  std::string local_model;             // LocalModel::describe() of the first segment's model
};
BasalTawss basal_tawss(const Parameters& p, const SegmentModelFactory& make_local);
// The same with one factory for every segment: refuses (InputError) a network whose segments name arteries of
// their own (network.segments.NAME.local), which need the per-segment factory above.
BasalTawss basal_tawss(const Parameters& p, const std::function<std::unique_ptr<LocalModel>()>& make_local);

// One local model per active segment (the factory is called once per segment); progress gets one line per
// slow step. Never throws for a solver failure or an input error met inside the slow-step loop: the result is
// marked incomplete instead. after_step (optional) sees the result after every accepted step (checkpoints);
// returning false stops the run there (interrupted, incomplete).
// make_local is called once per active segment with the segment's own parameters (segment_parameters).
ScenarioResult run_scenario(const Parameters& p, const SegmentModelFactory& make_local,
                            const std::function<void(const std::string&)>& progress,
                            const std::function<bool(const ScenarioResult&)>& after_step = {},
                            bool strict_range = false);
// The same with one factory for every segment (refuses segments with arteries of their own, as basal_tawss).
ScenarioResult run_scenario(const Parameters& p, const std::function<std::unique_ptr<LocalModel>()>& make_local,
                            const std::function<void(const std::string&)>& progress,
                            const std::function<bool(const ScenarioResult&)>& after_step = {},
                            bool strict_range = false);

}  // namespace vasotone
