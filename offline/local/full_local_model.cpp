// The full FE LocalModel (offline/local/full_local_model.h).
#include "offline/local/full_local_model.h"

#include <cmath>
#include <cstdio>

#include "common/errors.h"
#include "common/units.h"
#include "offline/chemistry/wall_chemistry.h"
#include "offline/fe/cross_section_model.h"
#include "offline/sweep/pressure_sweep.h"

namespace vasotone::offline {

namespace {

class FullLocalModel final : public LocalModel {
 public:
  explicit FullLocalModel(const Parameters& p) : p_(p) {}

  LocalResponse steady(const LocalQuery& q) override {
    Slot& s = slot(q.pathology);
    solve_steady(s, q);
    return respond(s);
  }

  ChemistryState steady_state(const LocalQuery& q) override {
    Slot& s = slot(q.pathology);
    solve_steady(s, q);
    return state_of(s, q);
  }

  LocalResponse advance(const ChemistryState& start, const LocalQuery& q, double dt, ChemistryState* end) override {
    if (!(dt > 0)) throw InputError("local model: a transient step needs dt > 0");
    if (start.owner != LocalSource::Full)
      throw InputError("full local model: the start state was made by the table model (map it first)");
    Slot& s = slot(q.pathology);
    const int n = static_cast<int>(start.data.size()) / 2;
    if (n != s.chem->chemistry_mesh().mesh.num_nodes())
      throw InputError("full local model: the start state has " + std::to_string(n) + " nodes, the mesh " +
                       std::to_string(s.chem->chemistry_mesh().mesh.num_nodes()));
    ChemFields f{Eigen::Map<const Eigen::VectorXd>(start.data.data(), n),
                 Eigen::Map<const Eigen::VectorXd>(start.data.data() + n, n)};
    s.chem->set_fields(f, 0.0);
    s.chem->set_mean_pressure(q.mean_pressure);
    s.chem->set_endothelium(linear_ramp(endothelium_for_no_ratio(start.no_ratio), endothelium_for_no_ratio(q.no_ratio),
                                        0.0, dt));
    try {
      s.chem->update_mechanics();
      s.chem->advance(dt);
    } catch (const SolverError& e) {
      throw SolverError(std::string("full local model, transient step to N = ") + std::to_string(q.no_ratio) + ": " +
                        e.what());
    }
    const LocalResponse r = respond(s);
    if (end) *end = state_of(s, q);
    return r;
  }

  std::string describe() const override {
    return "full FE (" + std::to_string(mechanics_elements_) + " elements, chemistry + tone + sweep + Eq. 27 fit per query)";
  }

 private:
  struct Slot {
    Parameters p;
    std::unique_ptr<CrossSectionModel> model;
    std::unique_ptr<WallChemistry> chem;
  };

  Slot& slot(Pathology pathology) {
    Slot& s = slots_[static_cast<int>(pathology)];
    if (!s.model) {
      s.p = p_;
      s.p.calcification.enabled = pathology == Pathology::Calcified;
      s.model = std::make_unique<CrossSectionModel>(s.p);
      s.chem = std::make_unique<WallChemistry>(s.p, *s.model, 0.0);
      s.chem->reset_to_basal(0.0);
      mechanics_elements_ = s.model->mesh().num_elements();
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
        char buf[96];
        std::snprintf(buf, sizeof buf, "full local model, steady state at N = %.6g, p_mean = %.6g mmHg: ", q.no_ratio,
                      q.mean_pressure / units::mmHg);
        throw SolverError(buf + std::string(e.what()));
      }
    }
  }

  LocalResponse respond(Slot& s) {
    const std::vector<InelasticState> state = s.chem->element_state();
    SweepResult sw = pressure_sweep(*s.model, state, s.p.sweep);
    LocalResponse r;
    r.surrogate = sw.fit.surrogate;
    const WallSummary sum = s.chem->summary();
    r.no_media_mean = sum.media_mean_no_ratio;
    r.ros_media_mean = sum.media_mean_ros_ratio;
    r.lambda_a_media_mean = sum.media_mean_lambda_a;
    r.unloaded_radius = std::sqrt(sw.area.front() / units::pi);
    r.max_pressure = sw.pressure.back();
    r.fit_rms = sw.fit.rms;
    r.source = LocalSource::Full;
    return r;
  }

  ChemistryState state_of(Slot& s, const LocalQuery& q) const {
    ChemistryState st;
    st.no_ratio = q.no_ratio;
    st.mean_pressure = q.mean_pressure;
    st.pathology = q.pathology;
    const WallSummary sum = s.chem->summary();
    st.no_media_mean = sum.media_mean_no_ratio;
    st.ros_media_mean = sum.media_mean_ros_ratio;
    st.owner = LocalSource::Full;
    const ChemFields& f = s.chem->fields();
    st.data.resize(static_cast<std::size_t>(f.u.size() + f.v.size()));
    Eigen::Map<Eigen::VectorXd>(st.data.data(), f.u.size()) = f.u;
    Eigen::Map<Eigen::VectorXd>(st.data.data() + f.u.size(), f.v.size()) = f.v;
    return st;
  }

  Parameters p_;
  Slot slots_[2];
  int mechanics_elements_ = 0;
};

}  // namespace

std::unique_ptr<LocalModel> make_full_local_model(const Parameters& p) { return std::make_unique<FullLocalModel>(p); }

}  // namespace vasotone::offline
