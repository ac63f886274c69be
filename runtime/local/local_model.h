#pragma once
// The local model as the runtime coupling sees it (paper Sect. 2.3, Fig. 6): given the endothelial NO
// level N = C_NO,e / C_NO^b (Eq. 24a; endothelial ROS stays at C_ROS^b), the segment's cycle-mean pressure
// p_mean (the configuration in which the chemistry diffuses, docs/model.md §2) and the pathology, return the
// Eq. 27 surrogate A(p) of the cross-section plus the media means the outputs report.
//
// Two implementations behind one interface:
//   - the composed table model (runtime/local/composite_local_model.h, make_table_local_model below): the table's
//     steady interpolation (runtime/local/local_model_table.h, reads an HDF5 table, common/table/table_io.h; no FE code, a
//     steady query costs well under a microsecond), a transient model (runtime/local/transient_model.h, today the
//     table's lag model), the full model for what the table does not cover, and a hand-over policy
//     (runtime/local/hand_over_policy.h) that runs the slow steps in which the tone switches on the full model;
//   - the full FE model (offline/local/full_local_model.h): chemistry + tone iteration + pressure sweep +
//     Eq. 27 fit at every call. The runtime library never links it; the `vasotone` executable passes its
//     factory in LocalModelOptions::full_factory when built with VASOTONE_WITH_FE.
// The table model falls back to the full model for queries the table does not cover (N or p_mean outside
// the axes, pathology or tone-regulation variant not tabulated, parameter hash different from the table's)
// and says so once per reason through LocalModelOptions::notify; with Fallback::Error it throws InputError
// instead. A table built with other parameters is never used silently.
//
// Steady states: steady(q) is the fixed point of the chemistry (Eq. 22-23 at steady state) and the tone
// maps (Eq. 25-26) at p_mean, then the sweep 0..p_max and the Eq. 27 fit.
//
// Slow-time transients (Sect. 3.1, 3.3): the chemistry is not at steady state within a slow step of
// minutes. The coupling carries a ChemistryState from step to step:
//     ChemistryState s = model.steady_state(q0);                  // initial (e.g. basal) state
//     for each slow step k: for each Aitken iterate tau_j:
//         LocalResponse r = model.advance(s, q_j, dt, &s_trial);  // s is not modified
//     s = s_trial of the converged iterate;
// advance() integrates the chemistry over dt with the endothelial level ramping LINEARLY in time from
// start.no_ratio to q.no_ratio (dt > 0), the deformation taken at q.mean_pressure, and returns the local
// response at the end of the step (chemistry, lambda_a field, sweep and Eq. 27 fit at that state). How the
// state is represented is the implementation's business (nodal fields for the full model, a reduced state
// for the table model, see docs/tables.md); a state is only valid with the model that made it.
//
// All values SI (Pa, m, m^2) unless a name says otherwise.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/media_means.h"
#include "common/parameters.h"
#include "common/surrogate.h"

namespace vasotone {

// Pathology, parse_pathology: common/choices.h (the segment key network.segments.NAME.pathology).

struct LocalQuery {
  double no_ratio = 1.0;        // N = C_NO,e / C_NO^b, >= 0
  double mean_pressure = 0.0;   // p_mean, Pa (cycle mean of the segment pressure)
  Pathology pathology = Pathology::Healthy;
};

enum class LocalSource : int { Table = 0, Full = 1 };
inline const char* local_source_name(LocalSource s) { return s == LocalSource::Table ? "table" : "full"; }

struct LocalResponse {
  Surrogate surrogate;               // Eq. 27, SI (a, d in m^2, c in Pa)
  MediaMeans media;                  // over the healthy media: NO, ROS, lambda_a (common/media_means.h)
  double unloaded_radius = 0.0;      // sqrt(A(0) / pi) with A(0) the FE lumen area at p = 0, m
  double max_pressure = 0.0;         // upper end of the sweep: A(p) above it is an extrapolation, Pa
  double fit_rms = 0.0;              // rms of the Eq. 27 fit to the sweep points, m^2 (interpolated for tables)
  LocalSource source = LocalSource::Table;
};

// What a local model decided, before a slow step's fixed point, about the step from one start state
// (LocalModel::plan_step).
struct StepPlan {
  bool estimate = false;  // the step is expensive and advance_estimate offers a cheap estimate (the initial guess)
};

// Chemistry state carried along the slow time (opaque outside its model).
struct ChemistryState {
  double no_ratio = 1.0;            // endothelial N at the end of the last step
  double mean_pressure = 0.0;       // p_mean of the last step, Pa
  Pathology pathology = Pathology::Healthy;
  MediaMeans media;                 // summaries of the state (as LocalResponse; lambda_a not read)
  std::vector<double> data;         // implementation-defined (which model made it: LocalModel::owns)
};

class LocalModel {
 public:
  virtual ~LocalModel() = default;
  // Steady local model at q.
  virtual LocalResponse steady(const LocalQuery& q) = 0;
  // The steady chemistry state at q (initial condition of transients).
  virtual ChemistryState steady_state(const LocalQuery& q) = 0;
  // Transient over dt > 0 (s) from `start` (see the header comment); writes the end state to *end if given.
  virtual LocalResponse advance(const ChemistryState& start, const LocalQuery& q, double dt, ChemistryState* end) = 0;
  // Whether s is a state this model made (one it can advance from). Default: every state (a model with one kind).
  virtual bool owns(const ChemistryState& s) const {
    (void)s;
    return true;
  }
  // The SMC active stretch lambda_a per mechanics element (1 without SMC) of a state this model made; empty when
  // its states do not carry the field (the table model's). The full FE model's states carry it, for the composed
  // model's test whether such a state has settled (runtime/local/hand_over_policy.h).
  virtual std::vector<double> active_stretch(const ChemistryState& s) const {
    (void)s;
    return {};
  }
  // One line for logs: "table tables/default.h5 (hash ...)" or "full FE (1536 elements)".
  virtual std::string describe() const = 0;
  // Whether the table answers the queries it covers (false for the full FE model, and for the table path when the
  // table is unusable or was built with other parameters, so that every query goes to the full FE model).
  virtual bool uses_table() const { return false; }
  // The table file that answers (uses_table()), empty otherwise.
  virtual std::string table_file() const { return {}; }
  // The slow step from `start` (q: the query at the carried TAWSS), decided once before its fixed point
  // (runtime/coupling/slow_step.h): which model answers every advance() from `start` in this step (the composed
  // table model: its transient model or the full FE model, runtime/local/composite_local_model.h), and whether
  // advance_estimate() offers a cheap estimate for the initial guess. Default: the model answers itself, no estimate.
  virtual StepPlan plan_step(const ChemistryState& start, const LocalQuery& q, double dt) {
    (void)start;
    (void)q;
    (void)dt;
    return {};
  }
  // After the step's fixed point, with q the query of the accepted evaluation (the last advance() from `start`):
  // true when the model cannot vouch for its answer there and has moved the step to another model (the composed
  // model: the transient model's indicator beyond coupling.table_transient_tolerance, the step to the full model);
  // the coupling then solves the step again. A step changes model at most once. Default: false.
  virtual bool replan(const ChemistryState& start, const LocalQuery& q, double dt) {
    (void)start;
    (void)q;
    (void)dt;
    return false;
  }
  // A cheap estimate of advance(start, q, dt) for the coupling's initial guess, offered when plan_step() said so
  // (the composed table model while a step runs on the full FE model: its transient model's answer);
  // std::nullopt (the default) when advance() is cheap itself or there is no estimate. It never changes what
  // advance() answers and writes no end state.
  virtual std::optional<LocalResponse> advance_estimate(const ChemistryState& start, const LocalQuery& q, double dt) {
    (void)start;
    (void)q;
    (void)dt;
    return std::nullopt;
  }
};

using LocalModelFactory = std::function<std::unique_ptr<LocalModel>(const Parameters&)>;
// The local model of one active segment, given its name and its own parameters (segment_parameters of
// common/config.h: the run's parameters with the segment's artery applied).
using SegmentModelFactory =
    std::function<std::unique_ptr<LocalModel>(const std::string& segment, const Parameters& segment_params)>;

// Fallback (--fallback full | error): common/choices.h.

struct LocalModelOptions {
  std::string table_path;            // empty: default_table_path()
  Fallback fallback = Fallback::Full;
  LocalModelFactory full_factory;    // the full FE model; empty when the executable has no FE (then
                                     // a needed fallback throws InputError naming the reason)
  std::function<void(const std::string&)> notify;  // one line per distinct fallback reason (default: stderr)
};

// The composed table model (CompositeLocalModel, runtime/local/composite_local_model.h) over the HDF5 table at
// o.table_path. Throws InputError if the file cannot be used at all
// (missing, truncated, wrong schema version, missing dataset) and o.fallback == Error or there is no
// full_factory; otherwise notes the reason and answers every query with the full model.
std::unique_ptr<LocalModel> make_table_local_model(const Parameters& p, const LocalModelOptions& o);

// The shipped table, the one rule of the executable, the tests and the Python module: $VASOTONE_TABLE if set, else
// tables/default.h5 in the executable's folder or up to three levels above it (build/vasotone -> tables/), else the
// same above the binary that holds this code (the Python module's build/python/vasotone*.so), else
// tables/default.h5 of the working directory (which the error message then names).
std::string default_table_path();

}  // namespace vasotone
