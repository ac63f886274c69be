#pragma once
// One slow step of a study (paper Sect. 2.3, 2.4.3, Fig. 6) as an object with explicit state; run_scenario
// (runtime/coupling/scenario_runner.h, reading guide there) makes one and calls solve() and commit() per step.
//
//   Carried   what one step hands to the next (set by commit() only): the local models' chemistry states, the
//             accepted TAWSS (the next step's first iterate), the cycle-mean pressures in which the chemistry
//             diffuses, the global model's periodic start, the secant slopes (coupling.fixed_point = "secant").
//   Iteration what solve() iterates within a step: the TAWSS of the Aitken-Steffensen fixed point
//             (runtime/coupling/fixed_point.h; the solver keeps the iterates), the cycle-mean pressures (each
//             evaluation's local queries take those of the previous global solve: the chemistry's configuration follows
//             the flow), the latest Evaluation and which model answered each evaluation.
//   Evaluation one value of the transfer function g (Eq. 32) at a TAWSS vector: local responses and end states,
//             the global solution; solve() returns the accepted one, commit() takes it.
//
// Coupled mode, step k > 0: first every local model plans the step from its carried state (LocalModel::plan_step:
// who answers it, e.g. the table path's transient model or the full model); where a plan is expensive and offers
// a cheap estimate (LocalModel::advance_estimate), the fixed point with the estimates gives the initial guess
// (else the previous step's TAWSS). The fixed point proper starts there, every evaluation of it answered as
// planned. After it each local model judges its accepted answer (LocalModel::replan); where one moves the step
// to another model (the table path's switch to the full model), the step is solved again from the result:
// each segment changes at most once, so at most one solve more than active segments. Step 0: steady local
// models (LocalModel::steady). Local mode (Sect. 3.1): the TAWSS is prescribed (scenario.tawss_ratio_*), no fixed
// point: the step is planned, evaluated once, and evaluated once more where a local model re-plans it.
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "common/parameters.h"
#include "runtime/coupling/fixed_point.h"
#include "runtime/coupling/scenario_result.h"
#include "runtime/global/inflow.h"
#include "runtime/global/network.h"
#include "runtime/global/periodic.h"
#include "runtime/local/local_model.h"

namespace vasotone {

// Piecewise-linear schedule value at t (held constant outside the listed times; `fallback` if empty).
double schedule_value(const std::vector<double>& times, const std::vector<double>& values, double t, double fallback);

// An active segment as the slow step sees it.
struct CoupledSegment {
  int index = 0;                            // the network's segment index
  LocalModel* model = nullptr;              // its local model (owned by the caller)
  Pathology pathology = Pathology::Healthy;
  double tau_b = 0;                         // Pa, the basal TAWSS of Eq. 24b
  const Parameters* params = nullptr;       // the segment's own parameters (its endothelium: Eq. 24a, 29); null:
                                            // the run's (owned by the caller, like the model)
};

class SlowStepSolver {
 public:
  struct Carried {
    std::vector<ChemistryState> chemistry;  // per active segment: the local model's state at the end of the last step
    std::vector<double> tawss;              // Pa: the last accepted TAWSS (initially tau_b)
    std::vector<double> p_mean;             // Pa: the cycle-mean pressures of the latest global solve
    Eigen::VectorXd y_warm;                 // the global model's periodic start (the last accepted solution's)
    std::vector<double> slope;              // coupling.fixed_point = "secant": dg/dtau per segment (NaN: unknown)
  };
  struct Evaluation {
    std::vector<double> tawss;               // where g was evaluated, Pa
    std::vector<LocalResponse> local;        // per active segment, at N(tawss)
    std::vector<LocalQuery> query;           // per active segment, what its local model was asked
    std::vector<ChemistryState> end_state;   // the local models' states at the end of the step
    PeriodicSolution global;                 // the global model with these lumen laws: g(tawss) is its TAWSS
  };

  // `basal`: the basal equilibrium (its cycle-mean pressures and periodic start begin the carried state).
  SlowStepSolver(const Parameters& p, Network& net, std::vector<CoupledSegment> segments, const PeriodicSolution& basal);

  // Solves slow step k at time t (s) with the inflow of its heart rate and returns the accepted evaluation; adds
  // its Aitken updates and global solves to record.iterations / record.evaluations, sets record.converged.
  // Commits nothing. Throws SolverError (no convergence, a global solve failed) or InputError (a local query
  // refused, e.g. --fallback=error).
  Evaluation solve(int k, double t, const Inflow& inflow, SlowStep& record);
  // Makes `accepted` (solve()'s result) the carried state and fills record.segments (out_of_range per active
  // segment, from the caller's law-range check) and record.global.
  void commit(Evaluation accepted, const std::vector<bool>& out_of_range, SlowStep& record);

  const Carried& carried() const { return carried_; }
  // N = C_NO,e / C_NO^b of active segment i at TAWSS tau (Eq. 24a-b, 29).
  double no_ratio(int i, double tau) const;

 private:
  struct Iteration {
    int k = 0;                                      // the step
    double t = 0;                                   // its time, s
    const Inflow* inflow = nullptr;                 // its inflow
    std::vector<double> p_mean;                     // Pa: the next local queries' cycle-mean pressures
    Evaluation latest;                              // the last evaluation of the local models
    std::vector<StepPlan> plan;                     // per segment: its local model's plan of the step (k > 0)
    Eigen::VectorXd y_latest;                       // the latest global solve's periodic start (empty: none yet)
    std::vector<double> slope;                      // the secant slopes (from the carried ones)
  };

  // The local models at N(tau) (steady at k = 0, else a transient step from the carried state), then the global
  // model. Sets the network's active lumen laws; reads the iteration's cycle-mean pressures. `accepted`: the
  // evaluation a step returns (integration.physical_beats), else an iterate (coupling.iterate_physical_beats).
  Evaluation evaluate(const std::vector<double>& tau, bool accepted);
  // g(tau) for the fixed point: evaluate(), then remember it and let the cycle-mean pressures follow the flow.
  std::vector<double> transfer(const std::vector<double>& tau, bool accepted = false);
  // The global model's periodic solution with the network's current lumen laws (coupling.periodic_warm_start).
  PeriodicSolution global_solve(bool accepted);
  // g(tau) with every local model's estimate where its plan offers one (its transient step otherwise), for the guess.
  std::vector<double> estimated_transfer(const std::vector<double>& tau);
  // Every local model's plan of the step from its carried state (LocalModel::plan_step) into iter_.plan.
  void plan_step();
  // The fixed point with the estimates if any local model's plan offers one, else the carried TAWSS.
  std::vector<double> initial_guess(SlowStep& record);
  // The fixed point from tau_start, solved again once more for every re-plan; the accepted evaluation.
  Evaluation solve_fixed_point(std::vector<double> tau_start, SlowStep& record);
  // Local mode: the prescribed TAWSS evaluated (again after a re-plan); the accepted evaluation.
  Evaluation solve_local();
  // After a fixed point (k > 0): asks every local model to judge its accepted answer (LocalModel::replan); true
  // when one moved the step to another model.
  bool replan();
  LocalQuery query(std::size_t i, double tau) const;
  std::vector<double> tawss_of(const PeriodicSolution& sol) const;
  void follow_flow(const PeriodicSolution& sol);
  std::vector<double> prescribed_tawss(double t) const;  // local mode

  const Parameters& p_;
  Network& net_;
  std::vector<CoupledSegment> segments_;
  bool local_mode_ = false;
  double dt_ = 0;  // s, coupling.slow_time_step
  FixedPointOptions fixed_point_;
  Carried carried_;
  Iteration iter_;
};

}  // namespace vasotone
