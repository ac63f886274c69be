// The full FE LocalModel (offline/local/full_local_model.h).
#include "offline/local/full_local_model.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <fmt/format.h>

#include "common/errors.h"
#include "common/units.h"
#include "offline/chemistry/wall_chemistry.h"
#include "offline/fe/cross_section_model.h"
#include "offline/local/local_steady.h"
#include "offline/sweep/pressure_sweep.h"

namespace vasotone::offline {

namespace {

class FullLocalModel final : public LocalModel {
 public:
  explicit FullLocalModel(const Parameters& p) : p_(p) {}
  ~FullLocalModel() override {
    if (std::getenv("VASOTONE_FULL_STATS")) print_stats();
  }

  LocalResponse steady(const LocalQuery& q) override {
    Slot& s = slot(q.pathology);
    solve_steady(s, q);
    s.steady_of = q;
    s.steady_valid = true;
    return respond(s);
  }

  // The slow step asks steady(q), then steady_state(q) with the same query (runtime/coupling/slow_step.cpp, step 0):
  // the chemistry that steady() solved is that state (the sweep after it does not touch the fields). Solving
  // again would run the mechanics back from the sweep's last point (sweep.max_pressure_mmHg) to p_mean and
  // the chemistry Newton from its own solution, for the same answer within the chemistry's tolerances.
  ChemistryState steady_state(const LocalQuery& q) override {
    Slot& s = slot(q.pathology);
    const bool same = s.steady_valid && s.steady_of.no_ratio == q.no_ratio &&
                      s.steady_of.mean_pressure == q.mean_pressure && s.steady_of.pathology == q.pathology;
    if (same) {
      ++s.timing.steady_reused;
    } else {
      solve_steady(s, q);
      s.steady_of = q;
      s.steady_valid = true;
    }
    return state_of(s, q);
  }

  LocalResponse advance(const ChemistryState& start, const LocalQuery& q, double dt, ChemistryState* end) override {
    if (!(dt > 0)) throw InputError("local model: a transient step needs dt > 0");
    Slot& s = slot(q.pathology);
    if (start.data.size() != state_size(s))
      throw InputError("full local model: the start state has " + std::to_string(start.data.size()) +
                       " values, a state of this model " + std::to_string(state_size(s)) +
                       " (a state of the table model is mapped first)");
    s.steady_valid = false;  // the fields become the transient's
    const int n = s.chem->chemistry_mesh().mesh.num_nodes();
    ChemFields f{Eigen::Map<const Eigen::VectorXd>(start.data.data(), n),
                 Eigen::Map<const Eigen::VectorXd>(start.data.data() + n, n)};
    s.chem->set_fields(f, 0.0);
    s.chem->set_mean_pressure(q.mean_pressure);
    s.chem->set_endothelium(linear_ramp(endothelium_for_no_ratio(start.no_ratio), endothelium_for_no_ratio(q.no_ratio),
                                        0.0, dt));
    try {
      const auto t0 = Clock::now();
      solve_mean_pressure(s, q.mean_pressure);
      s.chem->update_mechanics();  // the model is there already: only the chemistry's configuration
      const auto t1 = Clock::now();
      s.chem->advance(dt);
      s.timing.mechanics += seconds(t0, t1);
      s.timing.chemistry += seconds(t1, Clock::now());
      ++s.timing.advances;
    } catch (const SolverError& e) {
      throw SolverError(std::string("full local model, transient step to N = ") + std::to_string(q.no_ratio) + ": " +
                        e.what());
    }
    const LocalResponse r = respond(s);
    if (end) *end = state_of(s, q);
    return r;
  }

  bool owns(const ChemistryState& st) const override {
    const Slot& s = slots_[static_cast<int>(st.pathology)];
    return s.model && st.data.size() == state_size(s);
  }

  std::vector<double> active_stretch(const ChemistryState& st) const override {
    if (!owns(st)) return {};
    const Slot& s = slots_[static_cast<int>(st.pathology)];
    const auto lambda = st.data.begin() + 2 * static_cast<std::ptrdiff_t>(s.chem->chemistry_mesh().mesh.num_nodes());
    return {lambda, st.data.end()};
  }

  std::string describe() const override {
    return "full FE (" + std::to_string(mechanics_elements_) + " elements, chemistry + tone + sweep + Eq. 27 fit per query)";
  }

 private:
  struct Slot {
    Parameters p;
    std::unique_ptr<CrossSectionModel> model;
    std::unique_ptr<WallChemistry> chem;
    // Further models of the same cross-section for the sweep's other threads (coupling.full_model_threads).
    std::vector<std::unique_ptr<CrossSectionModel>> sweep_helpers;
    // Warm starts from the previous evaluation of this slot: the sweep points (one set per sweep model) and
    // the mechanics at p_mean.
    std::vector<SweepWarmStarts> sweep_warm;
    CrossSectionModel::WarmStart mean_warm;
    int mean_warm_solves = 0, mean_cold_solves = 0, mean_fallbacks = 0;
    LocalQuery steady_of;       // the query of the last steady solve, while the fields are its solution
    bool steady_valid = false;
    struct Timing {  // seconds of the evaluations' parts (print_stats)
      long advances = 0, sweeps = 0, steady_reused = 0;
      double mechanics = 0, chemistry = 0, sweep_fe = 0, fit = 0;
    } timing;
  };
  // A state's values (state_of): u and v per chemistry node, lambda_a per mechanics element.
  static std::size_t state_size(const Slot& s) {
    return 2 * static_cast<std::size_t>(s.chem->chemistry_mesh().mesh.num_nodes()) +
           static_cast<std::size_t>(s.model->mesh().num_elements());
  }
  using Clock = std::chrono::steady_clock;
  static double seconds(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  }

  // VASOTONE_FULL_STATS set: one line per pathology on stderr when the model is destroyed (where the
  // time goes, how often the warm starts worked and how often the continuation had to be used instead).
  void print_stats() const {
    for (int k = 0; k < 2; ++k) {
      const Slot& s = slots_[k];
      if (!s.model) continue;
      CrossSectionModel::Stats st = s.model->stats();
      CrossSectionModel::WarmStats w = s.model->warm_stats();
      for (const auto& h : s.sweep_helpers) {
        st += h->stats();
        w += h->warm_stats();
      }
      SweepWarmStarts sw;
      for (const auto& x : s.sweep_warm) sw.add_counts(x);
      const Slot::Timing& t = s.timing;
      std::fprintf(stderr,
                   "full local model (%s): %ld transient steps (mechanics at p_mean %.2f s, chemistry %.2f s), %ld "
                   "sweeps (FE %.2f s, Eq. 27 fit %.2f s), steady states reused %ld; sweep points warm %d / continuation %d (fallbacks %d); "
                   "p_mean solves warm %d / continuation %d (fallbacks %d); warm solves: chord %d (%d iterations), "
                   "Newton %d, failed %d; Newton iterations %d, factorizations %d (LU %d), residual assemblies %d "
                   "(assembly %.2f s, factorization %.2f s)\n",
                   to_string(static_cast<Pathology>(k)), t.advances, t.mechanics, t.chemistry, t.sweeps, t.sweep_fe, t.fit,
                   t.steady_reused,
                   sw.warm_points, sw.cold_points + sw.fallbacks, sw.fallbacks,
                   s.mean_warm_solves, s.mean_cold_solves + s.mean_fallbacks, s.mean_fallbacks, w.chord_solves,
                   w.chord_iterations, w.newton_solves, w.failures, st.newton_iterations, st.factorizations,
                   st.lu_fallbacks, st.residual_evaluations, st.assembly_seconds, st.factor_seconds);
    }
  }

  // The mechanics at p_mean with the lambda_a field of the chemistry's current fields (what
  // WallChemistry::update_mechanics solves), by Newton from the previous evaluation's solution there;
  // continuation from the model's last solution when there is none or it fails.
  void solve_mean_pressure(Slot& s, double p_mean) {
    const std::vector<InelasticState> st = s.chem->element_state();
    if (s.mean_warm.valid() && s.model->solve_warm(p_mean, st, s.mean_warm)) {
      ++s.mean_warm_solves;
      return;
    }
    ++(s.mean_warm.valid() ? s.mean_fallbacks : s.mean_cold_solves);
    s.model->solve(p_mean, st);
    s.model->store_warm_start(s.mean_warm);
  }

  Slot& slot(Pathology pathology) {
    Slot& s = slots_[static_cast<int>(pathology)];
    if (!s.model) {
      s.p = p_;
      s.p.calcification.enabled = pathology == Pathology::Calcified;
      s.model = std::make_unique<CrossSectionModel>(s.p);
      s.chem = std::make_unique<WallChemistry>(s.p, *s.model, 0.0);
      s.chem->reset_to_basal(0.0);
      mechanics_elements_ = s.model->mesh().num_elements();
      for (int m = 1; m < std::max(1, p_.coupling.full_model_threads); ++m)
        s.sweep_helpers.push_back(std::make_unique<CrossSectionModel>(s.p));
      s.sweep_warm.resize(1 + s.sweep_helpers.size());
    }
    return s;
  }

  void solve_steady(Slot& s, const LocalQuery& q) {
    if (!(q.no_ratio >= 0)) throw InputError("local model: N must be >= 0");
    s.chem->set_mean_pressure(q.mean_pressure);
    s.chem->set_endothelium(endothelium_for_no_ratio(q.no_ratio));
    try {
      s.chem->solve_steady();
    } catch (const SolverError& e) {
      // A warm start from a far state can fail where the basal start does not: retry from basal.
      s.chem->reset_to_basal(0.0);
      try {
        s.chem->solve_steady();
      } catch (const SolverError&) {
        throw SolverError(fmt::format("full local model, steady state at N = {:.6g}, p_mean = {:.6g} mmHg: {}",
                                      q.no_ratio, q.mean_pressure / units::mmHg, e.what()));
      }
    }
  }

  LocalResponse respond(Slot& s) {
    const std::vector<InelasticState> state = s.chem->element_state();
    std::vector<CrossSectionModel*> models{s.model.get()};
    for (const auto& h : s.sweep_helpers) models.push_back(h.get());
    SweepResult sw = pressure_sweep(models, state, s.p.sweep, s.sweep_warm);
    s.timing.sweep_fe += sw.seconds;
    s.timing.fit += sw.fit_seconds;
    ++s.timing.sweeps;
    return steady_response(local_state_summary(s.chem->summary(), sw), s.p.surrogate.law, "full local model sweep");
  }

  ChemistryState state_of(Slot& s, const LocalQuery& q) const {
    ChemistryState st;
    st.no_ratio = q.no_ratio;
    st.mean_pressure = q.mean_pressure;
    st.pathology = q.pathology;
    const WallSummary sum = s.chem->summary();
    st.media = sum.media;
    const ChemFields& f = s.chem->fields();
    const std::vector<double> lambda_a = s.chem->element_lambda_a();
    st.data.resize(static_cast<std::size_t>(f.u.size() + f.v.size()) + lambda_a.size());
    Eigen::Map<Eigen::VectorXd>(st.data.data(), f.u.size()) = f.u;
    Eigen::Map<Eigen::VectorXd>(st.data.data() + f.u.size(), f.v.size()) = f.v;
    std::copy(lambda_a.begin(), lambda_a.end(), st.data.begin() + f.u.size() + f.v.size());
    return st;
  }

  Parameters p_;
  Slot slots_[2];
  int mechanics_elements_ = 0;
};

}  // namespace

std::unique_ptr<LocalModel> make_full_local_model(const Parameters& p) { return std::make_unique<FullLocalModel>(p); }

}  // namespace vasotone::offline
