#include "offline/chemistry/wall_chemistry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/substeps.h"
#include "common/errors.h"
#include "common/stopwatch.h"
#include "common/tone_maps.h"

namespace vasotone::offline {

EndothelialState endothelium_for_tawss(const Parameters& p, double tau, double tau_basal) {
  const double P = endothelial_no_production(p, tau, tau_basal, p.endothelium.alpha_dys);  // Eq. 24b, 29
  const EndothelialLevels lev = endothelial_levels(p, P);                                  // Eq. 24a
  return {lev.no / p.chemistry.no_basal_concentration, lev.ros / p.derived().ros_basal_concentration};
}

EndothelialState endothelium_for_no_ratio(double N) {
  if (!(N >= 0)) throw InputError("chemistry: endothelial NO ratio must be >= 0");
  return {N, 1.0};
}

EndothelialSchedule linear_ramp(EndothelialState from, EndothelialState to, double t0, double ramp) {
  return [from, to, t0, ramp](double t) {
    const double f = ramp > 0 ? std::clamp((t - t0) / ramp, 0.0, 1.0) : (t >= t0 ? 1.0 : 0.0);
    return EndothelialState{from.no_ratio + f * (to.no_ratio - from.no_ratio),
                            from.ros_ratio + f * (to.ros_ratio - from.ros_ratio)};
  };
}

namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

struct WallChemistry::Impl {
  Parameters p;
  CrossSectionModel* mech = nullptr;
  Mesh mesh;  // mechanics mesh
  ChemistryMesh cm;
  std::unique_ptr<WallReactionDiffusion> rd;
  bool current = false;
  double p_mean = 0;
  EndothelialSchedule schedule;
  ChemTransient tr;  // fields, time and BDF2 history
  std::vector<double> area;  // mechanics element reference areas

  Impl(const Parameters& p_in, CrossSectionModel* m, const Mesh& mesh_in, double pm)
      : p(p_in), mech(m), mesh(mesh_in), p_mean(pm) {
    const auto& c = p.chemistry;
    current = c.diffusion_configuration == DiffusionConfiguration::Current;
    if (current && !mech)
      throw InputError("chemistry: diffusion_configuration = \"current\" needs the mechanics model (the wall "
                       "deformation at the cycle-mean pressure)");
    cm = refine_intima(mesh, c.intima_sublayers, c.intima_sublayer_ratio);
    rd = std::make_unique<WallReactionDiffusion>(cm.mesh, ChemistryConstants::from(p));
    area.resize(mesh.num_elements());
    for (int e = 0; e < mesh.num_elements(); ++e) area[e] = mesh.element_area(e);
    schedule = [](double) { return EndothelialState{}; };
    rd->set_dirichlet([this](int, double t) {
      const EndothelialState e = schedule(t);
      return Eigen::Vector2d(e.no_ratio - 1.0, e.ros_ratio - 1.0);
    });
    tr.y = ChemFields::basal(cm.mesh.num_nodes());
  }

  std::vector<double> lambda_a() const {
    const Eigen::VectorXd no = cm.parent_average(rd->element_average(tr.y.u));  // C_NO / C^b - 1
    std::vector<double> la(mesh.num_elements(), 1.0);
    for (int e = 0; e < mesh.num_elements(); ++e) {
      if (mesh.tissue[e] != Tissue::Media || !p.media.smc) continue;  // no SMC: lambda_a = 1
      la[e] = p.tone.regulation ? active_stretch(p, (1.0 + no[e]) * p.chemistry.no_basal_concentration)  // Eq. 25
                                : p.tone.lambda_basal;
    }
    return la;
  }

  // Mechanics at p_mean with lambda_a; the chemistry then diffuses in that configuration.
  void deform(const std::vector<double>& la, ChemCouplingReport& rep) {
    if (!current) return;
    const auto t0 = Clock::now();
    mech->solve(p_mean, element_state_from_active_stretch(p, mesh, la));
    ++rep.mechanics_solves;
    rep.mechanics_seconds += seconds_since(t0);
    rd->use_current_configuration(cm.interpolate(mech->current_nodes()));
  }
};

WallChemistry::WallChemistry(const Parameters& p, CrossSectionModel& mechanics, double mean_pressure)
    : impl_(std::make_unique<Impl>(p, &mechanics, mechanics.mesh(), mean_pressure)) {
  if (!impl_->current) impl_->rd->use_reference_configuration();
}
WallChemistry::WallChemistry(const Parameters& p, const Mesh& mesh) : impl_(std::make_unique<Impl>(p, nullptr, mesh, 0.0)) {
  impl_->rd->use_reference_configuration();
}
WallChemistry::~WallChemistry() = default;

const Parameters& WallChemistry::parameters() const { return impl_->p; }
const Mesh& WallChemistry::mesh() const { return impl_->mesh; }
const ChemistryMesh& WallChemistry::chemistry_mesh() const { return impl_->cm; }
WallReactionDiffusion& WallChemistry::solver() { return *impl_->rd; }
bool WallChemistry::current_configuration() const { return impl_->current; }
CrossSectionModel* WallChemistry::mechanics() const { return impl_->mech; }
void WallChemistry::set_mean_pressure(double p) { impl_->p_mean = p; }
double WallChemistry::mean_pressure() const { return impl_->p_mean; }
void WallChemistry::set_endothelium(const EndothelialState& e) {
  impl_->schedule = [e](double) { return e; };
}
void WallChemistry::set_endothelium(EndothelialSchedule s) {
  if (!s) throw InputError("chemistry: empty endothelial schedule");
  impl_->schedule = std::move(s);
}
EndothelialState WallChemistry::endothelium(double t) const { return impl_->schedule(t); }
double WallChemistry::time() const { return impl_->tr.t; }
const ChemFields& WallChemistry::fields() const { return impl_->tr.y; }
void WallChemistry::set_fields(const ChemFields& f, double t) {
  const int n = impl_->cm.mesh.num_nodes();
  if (f.u.size() != n || f.v.size() != n) throw InputError("chemistry: fields must live on the chemistry mesh");
  impl_->tr = ChemTransient{};
  impl_->tr.t = t;
  impl_->tr.y = f;
}
void WallChemistry::reset_to_basal(double t) { set_fields(ChemFields::basal(impl_->cm.mesh.num_nodes()), t); }

ChemCouplingReport WallChemistry::solve_steady() {
  Impl& I = *impl_;
  ChemCouplingReport rep;
  const double t = I.tr.t;
  ChemFields y = I.tr.y;
  std::vector<double> la = I.lambda_a();
  const int max_it = I.current ? I.p.chemistry.max_coupling_iterations : 1;
  rep.converged = false;
  for (int k = 0; k < max_it; ++k) {
    I.deform(la, rep);
    const auto t0 = Clock::now();
    const ChemSolveReport r = I.rd->solve_steady(y, t);
    rep.chemistry_seconds += seconds_since(t0);
    rep.newton_iterations += r.iterations;
    ++rep.iterations;
    I.tr.y = y;
    const std::vector<double> la_new = I.lambda_a();
    double d = 0;
    for (std::size_t e = 0; e < la.size(); ++e) d = std::max(d, std::abs(la_new[e] - la[e]));
    rep.lambda_change = d;
    la = la_new;
    if (!I.current || d < I.p.chemistry.lambda_tolerance) {
      rep.converged = true;
      break;
    }
  }
  if (!rep.converged) {
    std::ostringstream os;
    os << "chemistry: the chemistry <-> mechanics fixed point at p_mean = " << I.p_mean << " Pa did not converge in "
       << max_it << " iterations (last max |delta lambda_a| = " << rep.lambda_change
       << "); raise chemistry.max_coupling_iterations or chemistry.lambda_tolerance";
    throw SolverError(os.str());
  }
  if (I.current) I.deform(la, rep);  // leave the mechanics in the state of the returned lambda_a
  // A steady solution has no history: the next transient starts with backward Euler.
  const double tt = I.tr.t;
  ChemFields f = I.tr.y;
  set_fields(f, tt);
  return rep;
}

ChemCouplingReport WallChemistry::advance(double t_end, const StepObserver& observer) {
  Impl& I = *impl_;
  ChemCouplingReport rep;
  const double slow = I.p.coupling.slow_time_step, h_max = I.p.chemistry.time_step;
  const double eps = 1e-9 * std::max(1.0, std::abs(t_end));
  while (I.tr.t < t_end - eps) {
    // One slow step: deformation from lambda_a at its start, then chemistry steps.
    const double t_next = std::min(t_end, I.tr.t + slow);
    I.deform(I.lambda_a(), rep);
    ++rep.iterations;
    const double span = t_next - I.tr.t;
    const int n = substep_count(span, h_max, "chemistry (chemistry.time_step_s)");
    const double h = span / n;
    for (int k = 0; k < n; ++k) {
      const auto t0 = Clock::now();
      const ChemSolveReport r = I.rd->step(I.tr, h);
      rep.chemistry_seconds += seconds_since(t0);
      rep.newton_iterations += r.iterations;
      if (k == n - 1) I.tr.t = t_next;  // no drift from summed steps
      if (observer) observer(*this);
    }
  }
  return rep;
}

void WallChemistry::update_mechanics() {
  Impl& I = *impl_;
  if (!I.mech) throw InputError("chemistry: no mechanics model to update");
  ChemCouplingReport rep;
  I.mech->solve(I.p_mean, element_state_from_active_stretch(I.p, I.mesh, I.lambda_a()));
  if (I.current) I.rd->use_current_configuration(I.cm.interpolate(I.mech->current_nodes()));
}

Eigen::VectorXd WallChemistry::element_no_ratio() const {
  return (impl_->cm.parent_average(impl_->rd->element_average(impl_->tr.y.u)).array() + 1.0).matrix();
}
Eigen::VectorXd WallChemistry::element_ros_ratio() const {
  return (impl_->cm.parent_average(impl_->rd->element_average(impl_->tr.y.v)).array() + 1.0).matrix();
}
std::vector<double> WallChemistry::element_lambda_a() const { return impl_->lambda_a(); }
std::vector<InelasticState> WallChemistry::element_state() const {
  return element_state_from_active_stretch(impl_->p, impl_->mesh, impl_->lambda_a());
}
Eigen::VectorXd WallChemistry::node_no_ratio() const {
  return (impl_->cm.restrict_nodal(impl_->tr.y.u).array() + 1.0).matrix();
}
Eigen::VectorXd WallChemistry::node_ros_ratio() const {
  return (impl_->cm.restrict_nodal(impl_->tr.y.v).array() + 1.0).matrix();
}

WallSummary WallChemistry::summary() const {
  const Impl& I = *impl_;
  const Eigen::VectorXd no = element_no_ratio(), ros = element_ros_ratio();
  const std::vector<double> la = I.lambda_a();
  WallSummary s;
  double a_m = 0, a_w = 0, a_c = 0, sn = 0, sr = 0, sl = 0, wn = 0, wr = 0, cn = 0, cr = 0;
  const double inf = std::numeric_limits<double>::infinity();
  s.media_min_no_ratio = s.media_min_ros_ratio = s.media_min_lambda_a = inf;
  s.media_max_no_ratio = s.media_max_ros_ratio = s.media_max_lambda_a = -inf;
  for (int e = 0; e < I.mesh.num_elements(); ++e) {
    const double a = I.area[e];
    a_w += a;
    wn += a * no[e];
    wr += a * ros[e];
    if (I.mesh.tissue[e] == Tissue::Calcified) {
      a_c += a;
      cn += a * no[e];
      cr += a * ros[e];
      ++s.calcified_elements;
    }
    if (I.mesh.tissue[e] != Tissue::Media) continue;
    a_m += a;
    sn += a * no[e];
    sr += a * ros[e];
    sl += a * la[e];
    s.media_min_no_ratio = std::min(s.media_min_no_ratio, no[e]);
    s.media_max_no_ratio = std::max(s.media_max_no_ratio, no[e]);
    s.media_min_ros_ratio = std::min(s.media_min_ros_ratio, ros[e]);
    s.media_max_ros_ratio = std::max(s.media_max_ros_ratio, ros[e]);
    s.media_min_lambda_a = std::min(s.media_min_lambda_a, la[e]);
    s.media_max_lambda_a = std::max(s.media_max_lambda_a, la[e]);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s.media.no_ratio = a_m > 0 ? sn / a_m : nan;
  s.media.ros_ratio = a_m > 0 ? sr / a_m : nan;
  s.media.lambda_a = a_m > 0 ? sl / a_m : nan;
  s.wall_mean_no_ratio = wn / a_w;
  s.wall_mean_ros_ratio = wr / a_w;
  s.calcified_mean_no_ratio = a_c > 0 ? cn / a_c : nan;
  s.calcified_mean_ros_ratio = a_c > 0 ? cr / a_c : nan;
  return s;
}

RadialProfile WallChemistry::profile(double theta) const {
  const Impl& I = *impl_;
  const Mesh& m = I.cm.mesh;
  // Column whose intima node is closest in angle to theta.
  int best = 0;
  double best_d = 1e300;
  for (int i = 0; i < m.n_circumferential; ++i) {
    const auto X = m.nodes.col(m.node_index(i, 0));
    const double d = std::abs(std::remainder(std::atan2(X.y(), X.x()) - theta, 2 * units::pi));
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  RadialProfile pr;
  const auto X0 = m.nodes.col(m.node_index(best, 0));
  pr.theta = std::atan2(X0.y(), X0.x());
  pr.interface_index = m.n_radial_media;
  const double total = (m.nodes.col(m.node_index(best, m.n_radial)) - X0).norm();
  for (int j = 0; j <= m.n_radial; ++j) {
    const int a = m.node_index(best, j);
    const double d = (m.nodes.col(a) - X0).norm();
    pr.depth_mm.push_back(d / units::mm);
    pr.depth_fraction.push_back(d / total);
    pr.no_ratio.push_back(1.0 + I.tr.y.u[a]);
    pr.ros_ratio.push_back(1.0 + I.tr.y.v[a]);
  }
  return pr;
}

}  // namespace vasotone::offline
