#include "offline/fe/cross_section_model.h"

// The façade: CrossSectionModel over the discretization, the system and the solver (see the header).
#include <string>

#include "common/errors.h"
#include "common/polygon.h"
#include "common/tone_maps.h"
#include "offline/fe/cross_section_solver.h"
#include "offline/fe/cross_section_system.h"
#include "offline/fe/discretization.h"

namespace vasotone::offline {

std::vector<InelasticState> element_state_from_active_stretch(const Parameters& p, const Mesh& mesh,
                                                              const std::vector<double>& lambda_a) {
  if (static_cast<int>(lambda_a.size()) != mesh.num_elements())
    throw InputError("element_state_from_active_stretch: " + std::to_string(lambda_a.size()) +
                     " values for " + std::to_string(mesh.num_elements()) + " elements");
  std::vector<InelasticState> s(lambda_a.size());
  for (int e = 0; e < mesh.num_elements(); ++e) {
    if (mesh.tissue[e] != Tissue::Media || !p.media.smc) continue;  // (1, 1): no SMC here
    if (!(lambda_a[e] > 0.0)) throw InputError("element_state_from_active_stretch: lambda_a must be > 0");
    s[e].lambda_a = lambda_a[e];
    s[e].lambda_s = collagen_inelastic_stretch(p.tone.xi_c, lambda_a[e]);  // Eq. 26
  }
  return s;
}

std::vector<InelasticState> uniform_active_state(const Parameters& p, const Mesh& mesh, double lambda_a) {
  return element_state_from_active_stretch(p, mesh, std::vector<double>(mesh.num_elements(), lambda_a));
}

// A warm start: a converged solution and its own factorization objects (offline/fe/cross_section_solver.h).
struct CrossSectionModel::WarmStart::Data : WarmPoint {};

CrossSectionModel::WarmStart::WarmStart() = default;
CrossSectionModel::WarmStart::~WarmStart() = default;
CrossSectionModel::WarmStart::WarmStart(WarmStart&&) noexcept = default;
CrossSectionModel::WarmStart& CrossSectionModel::WarmStart::operator=(WarmStart&&) noexcept = default;
bool CrossSectionModel::WarmStart::valid() const { return d_ && d_->owner; }
void CrossSectionModel::WarmStart::clear() { d_.reset(); }

CrossSectionModel::CrossSectionModel(const Parameters& p)
    : CrossSectionModel(p, build_mesh(p.geometry, p.calcification), tissue_laws(p)) {}

CrossSectionModel::CrossSectionModel(const Parameters& p, Mesh mesh, TissueLaws laws)
    : solver_(std::make_unique<CrossSectionSolver>(std::make_shared<const CrossSectionSystem>(
          p, std::make_shared<const Discretization>(std::move(mesh)), std::move(laws)))) {}

CrossSectionModel::~CrossSectionModel() = default;

const Mesh& CrossSectionModel::mesh() const { return solver_->system().mesh(); }
const Parameters& CrossSectionModel::parameters() const { return solver_->system().parameters(); }

void CrossSectionModel::set_parameters(const Parameters& p) {
  const Mesh& mine = mesh();
  const Mesh other = build_mesh(p.geometry, p.calcification);
  if (other.num_nodes() != mine.num_nodes() || other.num_elements() != mine.num_elements() ||
      other.tissue != mine.tissue || other.elements != mine.elements || !other.nodes.isApprox(mine.nodes, 1e-14))
    throw InputError("CrossSectionModel::set_parameters: the new parameters build another mesh (geometry or "
                     "calcification changed): build a new model");
  solver_->set_system(std::make_shared<const CrossSectionSystem>(p, solver_->system().shared_dofs(), tissue_laws(p)));
}
NewtonOptions& CrossSectionModel::newton_options() { return solver_->options(); }

void CrossSectionModel::solve(double lumen_pressure, const std::vector<InelasticState>& element_state) {
  solver_->solve(lumen_pressure, element_state);
}

double CrossSectionModel::pressure() const { return solver_->pressure(); }
const std::vector<InelasticState>& CrossSectionModel::element_state() const { return solver_->state(); }
double CrossSectionModel::axial_stretch() const { return solver_->axial_stretch(); }

Eigen::Matrix2Xd CrossSectionModel::displacement() const {
  return Eigen::Map<const Eigen::Matrix2Xd>(solver_->u().data(), 2, mesh().num_nodes());
}
Eigen::Matrix2Xd CrossSectionModel::current_nodes() const { return mesh().nodes + displacement(); }

double CrossSectionModel::lumen_area() const { return signed_area(current_nodes(), mesh().intima_nodes); }
double CrossSectionModel::reference_lumen_area() const { return signed_area(mesh().nodes, mesh().intima_nodes); }

Eigen::Matrix2d CrossSectionModel::deformation_gradient(int e, int q) const {
  const Discretization& d = solver_->system().dofs();
  return element_F2D(d.geo[e], q, d.gather(solver_->u(), e));
}

Eigen::Vector3d CrossSectionModel::reactions() const { return solver_->reactions(); }

ElementFields CrossSectionModel::element_fields() const {
  return solver_->system().element_fields(solver_->u(), solver_->axial_stretch(), solver_->state());
}

CrossSectionModel::Snapshot CrossSectionModel::snapshot() const {
  return {solver_->u(), solver_->pressure(), solver_->state()};
}
void CrossSectionModel::restore(const Snapshot& s) {
  if (s.u.size() != solver_->system().dofs().n_dofs || static_cast<int>(s.state.size()) != mesh().num_elements())
    throw InputError("CrossSectionModel::restore: snapshot of a different mesh");
  solver_->restore(s.u, s.pressure, s.state);
}

namespace {
// r and the potential at (u, condensed pressures), in a scratch of the call's own (the tests' diagnostics).
AssemblyScratch assemble_condensed(const CrossSectionSystem& sys, const Eigen::VectorXd& u, double lumen_pressure,
                                   const std::vector<InelasticState>& state, const char* who) {
  AssemblyScratch s;
  if (!sys.assemble({u, nullptr, lumen_pressure, sys.lambda_z(), state}, s, false))
    throw SolverError(std::string("CrossSectionModel::") + who + ": inverted element");
  return s;
}
}  // namespace

Eigen::VectorXd CrossSectionModel::residual(const Eigen::VectorXd& u, double lumen_pressure,
                                            const std::vector<InelasticState>& state) const {
  return assemble_condensed(solver_->system(), u, lumen_pressure, state, "residual").r;
}

double CrossSectionModel::potential(const Eigen::VectorXd& u, double lumen_pressure,
                                    const std::vector<InelasticState>& state) const {
  return assemble_condensed(solver_->system(), u, lumen_pressure, state, "potential").potential;
}

Eigen::MatrixXd CrossSectionModel::dense_tangent(const Eigen::VectorXd& u, double lumen_pressure,
                                                 const std::vector<InelasticState>& state) const {
  return solver_->system().dense_tangent(u, lumen_pressure, state);
}

bool CrossSectionModel::solve_warm(double lumen_pressure, const std::vector<InelasticState>& element_state,
                                   WarmStart& guess, bool newton_fallback) {
  return solver_->solve_warm(lumen_pressure, element_state, guess.d_.get(), newton_fallback);
}
bool CrossSectionModel::solve_from_warm(double lumen_pressure, const std::vector<InelasticState>& element_state,
                                        const WarmStart& from, std::string& why) {
  return solver_->solve_from_warm(lumen_pressure, element_state, from.d_.get(), why);
}
void CrossSectionModel::store_warm_start(WarmStart& w) {
  if (!w.d_) w.d_ = std::make_unique<WarmStart::Data>();
  solver_->store_warm_start(*w.d_);
}
const CrossSectionModel::WarmStats& CrossSectionModel::warm_stats() const { return solver_->warm_stats(); }

const CrossSectionModel::Stats& CrossSectionModel::stats() const { return solver_->stats(); }
void CrossSectionModel::reset_stats() { solver_->reset_stats(); }

}  // namespace vasotone::offline
