// The reduced transient model (runtime/local/reduced_transient_model.h).
#include "runtime/local/reduced_transient_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/bracketing.h"
#include "common/errors.h"
#include "common/tone_maps.h"

namespace vasotone {

ReducedTransientModel::ReducedTransientModel(const TableSteadyModel& table, const Parameters& p,
                                             std::shared_ptr<const std::vector<ReducedVariant>> reduced)
    : table_(table), p_(p), lag_(table), reduced_(std::move(reduced)) {
  const TableInterpolator& T = table_.interpolator();
  const std::size_t points = T.no_axis().size() * T.pressure_axis().size();
  for (const ReducedVariant& r : *reduced_) {
    if (r.variant < 0 || r.variant >= T.num_variants()) throw InputError("table " + table_.path() + ": /reduced variant out of range");
    if (r.diffusion.size() != points || r.map.rbf_weights.cols() != static_cast<Eigen::Index>(T.sweep_pressures().size()) ||
        r.media_weight.size() != table_.num_elements())
      throw InputError("table " + table_.path() + ": /reduced does not fit the table's grid (rebuild it with `vasotone tables train`)");
    if (parts_.size() <= static_cast<std::size_t>(r.variant)) parts_.resize(static_cast<std::size_t>(r.variant) + 1);
    Part& P = parts_[static_cast<std::size_t>(r.variant)];
    P.data_ptr = &r;
    const int m = p_.coupling.reduced_chemistry_modes;
    if (m > 0 && (m < r.basis.r_u() || m < r.basis.r_v())) {
      P.truncated = std::make_shared<const ReducedVariant>(truncate_chemistry(r, m, m));
      P.data_ptr = P.truncated.get();
    }
    P.chem = std::make_unique<ReducedChemistry>(P.data_ptr->basis);
    const std::vector<int>& el = P.data_ptr->map.elements;
    P.map_no.resize(static_cast<Eigen::Index>(el.size()), P.data_ptr->basis.r_u());
    P.map_no_lift.resize(static_cast<Eigen::Index>(el.size()));
    for (std::size_t k = 0; k < el.size(); ++k) {
      P.map_no.row(static_cast<Eigen::Index>(k)) = P.data_ptr->basis.element_no.row(el[k]);
      P.map_no_lift[static_cast<Eigen::Index>(k)] = P.data_ptr->basis.element_no_lift[el[k]];
    }
  }
}

const ReducedTransientModel::Part* ReducedTransientModel::part(int v) const {
  if (v < 0 || static_cast<std::size_t>(v) >= parts_.size() || !parts_[static_cast<std::size_t>(v)].chem) return nullptr;
  return &parts_[static_cast<std::size_t>(v)];
}

std::string ReducedTransientModel::coverage_gap(int v) const { return part(v) ? std::string() : lag_.coverage_gap(v); }
bool ReducedTransientModel::has_indicator(int v) const { return part(v) ? true : lag_.has_indicator(v); }

bool ReducedTransientModel::owns(const ChemistryState& s) const {
  return lag_.owns(s) || (!s.data.empty() && s.data.back() == kReducedStateTag);
}

ReducedChemistryState ReducedTransientModel::unpack(const Part& P, const std::vector<double>& s, double N) const {
  const int ru = P.data_ptr->basis.r_u(), rv = P.data_ptr->basis.r_v();
  if (s.size() != static_cast<std::size_t>(ru) + rv + 1 || s.back() != kReducedStateTag)
    throw InputError("reduced transient model: a state of another model or variant");
  ReducedChemistryState r;
  r.a = Eigen::Map<const Eigen::VectorXd>(s.data(), ru);
  r.b = Eigen::Map<const Eigen::VectorXd>(s.data() + ru, rv);
  r.no_ratio = N;
  return r;
}

std::vector<double> ReducedTransientModel::pack(const ReducedChemistryState& s) const {
  std::vector<double> out(s.a.data(), s.a.data() + s.a.size());
  out.insert(out.end(), s.b.data(), s.b.data() + s.b.size());
  out.push_back(kReducedStateTag);
  return out;
}

// Linear in p_mean and in N between the bracketing grid points (clamped to the axes).
ReducedDiffusion ReducedTransientModel::diffusion_at(const Part& P, int v, double p_mean, double N) const {
  (void)v;
  const TableInterpolator& T = table_.interpolator();
  auto bracket = [](const std::vector<double>& x, double y, int& k, double& w) {
    k = 0;
    if (x.size() == 1) {
      w = 0;
      return;
    }
    while (k + 2 < static_cast<int>(x.size()) && x[static_cast<std::size_t>(k) + 1] < y) ++k;
    w = std::clamp((y - x[static_cast<std::size_t>(k)]) / (x[static_cast<std::size_t>(k) + 1] - x[static_cast<std::size_t>(k)]), 0.0, 1.0);
  };
  int jp, jn;
  double wp, wn;
  bracket(T.pressure_axis(), p_mean, jp, wp);
  bracket(T.no_axis(), N, jn, wn);
  const int nN = static_cast<int>(T.no_axis().size());
  std::vector<const ReducedDiffusion*> parts;
  std::vector<double> w;
  for (int dp = 0; dp < (T.pressure_axis().size() > 1 ? 2 : 1); ++dp)
    for (int dn = 0; dn < 2; ++dn) {
      parts.push_back(&P.data_ptr->diffusion[(static_cast<std::size_t>(jp) + dp) * nN + jn + dn]);
      w.push_back((dp ? wp : 1 - wp) * (dn ? wn : 1 - wn));
    }
  return ReducedDiffusion::combine(parts, w);
}

std::vector<double> ReducedTransientModel::lambda_field(const Part& P, const ReducedChemistryState& s) const {
  // C_NO / C_NO^b averaged over each of the map's elements (ReducedChemistry::element_no_ratio, those rows only)
  const Eigen::VectorXd no = (P.map_no * s.a + (s.no_ratio - 1.0) * P.map_no_lift).array() + 1.0;
  std::vector<double> la(static_cast<std::size_t>(P.data_ptr->basis.element_no.rows()), 1.0);
  const std::vector<int>& el = P.data_ptr->map.elements;
  for (std::size_t k = 0; k < el.size(); ++k)
    la[static_cast<std::size_t>(el[k])] = p_.tone.regulation
                                              ? active_stretch(p_, no[static_cast<Eigen::Index>(k)] * p_.chemistry.no_basal_concentration)
                                              : p_.tone.lambda_basal;
  return la;
}

double ReducedTransientModel::media_mean(const Part& P, const std::vector<double>& field) const {
  return P.data_ptr->media_weight.dot(Eigen::Map<const Eigen::VectorXd>(field.data(), static_cast<Eigen::Index>(field.size())));
}

double ReducedTransientModel::no_for_lambda_mean(int v, double p_mean, double m) const {
  const TableInterpolator& T = table_.interpolator();
  double lo = T.no_axis().front(), hi = T.no_axis().back();
  const double f_lo = T.evaluate(v, p_mean, lo, TableInterpolator::LambdaMean);
  const double f_hi = T.evaluate(v, p_mean, hi, TableInterpolator::LambdaMean);
  if (m <= f_lo) return lo;
  if (m >= f_hi) return hi;
  auto below = [&](double N) { return T.evaluate(v, p_mean, N, TableInterpolator::LambdaMean) < m; };
  using bracketing::BisectionStop;
  return bracketing::bisect(lo, hi, below, {60, BisectionStop::Width::Absolute, 1e-12}).mid();
}

// The map's sweep areas for a lambda_a field, made non-decreasing in pressure as the table's.
static std::vector<double> monotone_sweep_areas(const LambdaAreaMap::Answer& a) {
  std::vector<double> A(a.values.data(), a.values.data() + a.values.size());
  for (std::size_t k = 1; k < A.size(); ++k) A[k] = std::max(A[k], A[k - 1]);
  return A;
}

std::optional<std::vector<double>> ReducedTransientModel::remembered_areas(int v, const std::vector<double>& state,
                                                                   double no_ratio) const {
  std::lock_guard<std::mutex> lock(memo_mutex_);
  for (const AreaMemo& m : memo_)
    if (m.v == v && m.no_ratio == no_ratio && m.state == state) return m.areas;
  return std::nullopt;
}

void ReducedTransientModel::remember_areas(int v, const std::vector<double>& state, double no_ratio,
                                           const std::vector<double>& areas) const {
  constexpr std::size_t kMemo = 8;  // > the iterates of one slow step's fixed point, for every active segment
  std::lock_guard<std::mutex> lock(memo_mutex_);
  if (memo_.size() == kMemo) memo_.erase(memo_.begin());
  memo_.push_back({v, state, no_ratio, areas});
}

// The configuration the chemistry diffuses in during a step is the wall at p_mean with the start field. Of the
// tabulated steady configurations, the one with the same lumen area at p_mean (the map's answer for the start
// field, `areas`) stands for it: the diffusion distances across the wall follow the lumen's stretch
// (incompressible wall), which the lambda_a mean alone does not fix for a non-uniform field (docs/tables.md
// section 7.1). The steady area rises with N: Illinois (regula falsi) on the N axis, to round-off in the area.
double ReducedTransientModel::configuration_no_ratio(const Part& P, int v, double p_mean,
                                                     const std::vector<double>& areas) const {
  (void)P;
  const TableInterpolator& T = table_.interpolator();
  const double target = make_area_law(Surrogate::eq27(1, 1, 1, 0), T.sweep_pressures(), areas, SurrogateLaw::Pchip,
                                      "reduced transient model")
                            .area(p_mean);
  auto f = [&](double N) { return T.response(v, p_mean, N, true).surrogate.area(p_mean) - target; };
  double lo = T.no_axis().front(), hi = T.no_axis().back();
  double f_lo = f(lo), f_hi = f(hi);
  if (f_lo >= 0) return lo;
  if (f_hi <= 0) return hi;
  // Illinois while the bracket is wider than 1e-12, to |f| <= 1e-13 of the target area.
  return bracketing::illinois(f, lo, hi, f_lo, f_hi,
                              {bracketing::IllinoisRule::WidthOrResidual, 100, 1e-12, 1e-13 * target});
}

std::vector<double> ReducedTransientModel::rest_state(int v, const LocalQuery& q) const {
  const Part* P = part(v);
  if (!P) return lag_.rest_state(v, q);
  const ReducedDiffusion D = diffusion_at(*P, v, q.mean_pressure, q.no_ratio);
  // Start Newton from the nearest tabulated steady state on the N axis at the nearest p_mean node.
  const TableInterpolator& T = table_.interpolator();
  auto nearest = [](const std::vector<double>& x, double y) {
    std::size_t b = 0;
    for (std::size_t k = 1; k < x.size(); ++k)
      if (std::abs(x[k] - y) < std::abs(x[b] - y)) b = k;
    return b;
  };
  const std::size_t i = nearest(T.pressure_axis(), q.mean_pressure) * T.no_axis().size() + nearest(T.no_axis(), q.no_ratio);
  const Eigen::VectorXd& ab = P->data_ptr->steady[i];
  ReducedChemistryState s;
  s.a = ab.head(P->data_ptr->basis.r_u());
  s.b = ab.tail(P->data_ptr->basis.r_v());
  P->chem->solve_steady(s, q.no_ratio, D);
  return pack(s);
}

std::vector<double> ReducedTransientModel::state_for(const ChemistryState& other, int v, const LocalQuery& q) const {
  const Part* P = part(v);
  if (!P) return lag_.state_for(other, v, q);
  const auto n = static_cast<std::size_t>(P->data_ptr->Phi.rows());
  // The full model's state (offline/local/full_local_model.h): its nodal fields (u, v), then its lambda_a field.
  if (other.data.size() >= 2 * n) {  // the nodal fields' Galerkin projection
    const Eigen::Map<const Eigen::VectorXd> u(other.data.data(), static_cast<Eigen::Index>(n));
    const Eigen::Map<const Eigen::VectorXd> w(other.data.data() + n, static_cast<Eigen::Index>(n));
    ReducedChemistryState s;
    s.a = P->data_ptr->Phi.transpose() * (P->data_ptr->mass.asDiagonal() * (u - (other.no_ratio - 1.0) * P->data_ptr->lift));
    s.b = P->data_ptr->Psi.transpose() * (P->data_ptr->mass.asDiagonal() * w);
    return pack(s);
  }
  LocalQuery at = q;
  at.no_ratio = table_.interpolator().no_ratio_for_media_mean(v, q.mean_pressure, other.media.no_ratio);
  return rest_state(v, at);
}

double ReducedTransientModel::steady_no_ratio(const ChemistryState& s, int v) const {
  const Part* P = part(v);
  if (!P || s.data.empty() || s.data.back() != kReducedStateTag) return lag_.steady_no_ratio(s, v);
  const ReducedChemistryState r = unpack(*P, s.data, s.no_ratio);
  return table_.interpolator().no_ratio_for_media_mean(v, s.mean_pressure, P->chem->media_no_ratio(r));
}

TransientStep ReducedTransientModel::advance(const std::vector<double>& state, double n_start, int v, const LocalQuery& q,
                                             double dt, bool with_indicator) const {
  const Part* P = part(v);
  if (!P) return lag_.advance(state, n_start, v, q, dt, with_indicator);
  ReducedChemistryState s = unpack(*P, state, n_start);
  std::optional<std::vector<double>> start_areas = remembered_areas(v, state, n_start);
  if (!start_areas) start_areas = monotone_sweep_areas(P->data_ptr->map.evaluate(lambda_field(*P, s)));
  const double n_config = configuration_no_ratio(*P, v, q.mean_pressure, *start_areas);
  const ReducedDiffusion D = diffusion_at(*P, v, q.mean_pressure, n_config);
  try {
    const double h_max =
        p_.coupling.reduced_chemistry_time_step > 0 ? p_.coupling.reduced_chemistry_time_step : p_.chemistry.time_step;
    P->chem->advance(s, q.no_ratio, dt, h_max, D);
  } catch (const SolverError& e) {
    // A state the reduced chemistry cannot step (far outside what it was trained on): outside the envelope, the
    // policy hands the step to the full model. Without the indicator (no hand-over possible) it is an error.
    if (!with_indicator) throw SolverError(std::string(e.what()) + ": the state is far outside the reduced transient model's training envelope");
    TransientStep out;
    out.response = table_.interpolator().response(v, q.mean_pressure, q.no_ratio, table_.pchip_law());
    out.state = state;
    out.indicator = std::numeric_limits<double>::infinity();
    out.outside_envelope = true;
    return out;
  }
  const std::vector<double> field = lambda_field(*P, s);
  const double m_end = media_mean(*P, field);
  const LambdaAreaMap::Answer a = P->data_ptr->map.evaluate(field);
  const TableInterpolator& T = table_.interpolator();
  TransientStep out;
  out.response = T.response(v, q.mean_pressure, no_for_lambda_mean(v, q.mean_pressure, m_end), false);
  const std::vector<double> A = monotone_sweep_areas(a);
  if (table_.pchip_law())
    out.response.surrogate =
        make_area_law(out.response.surrogate, T.sweep_pressures(), A, SurrogateLaw::Pchip, "reduced transient model");
  out.response.unloaded_radius = std::sqrt(std::max(0.0, a.values[0]) / units::pi);
  out.response.media.no_ratio = P->chem->media_no_ratio(s);
  out.response.media.ros_ratio = P->chem->media_ros_ratio(s);
  out.response.media.lambda_a = m_end;
  out.response.source = LocalSource::Table;
  out.outside_envelope = !a.inside;
  if (with_indicator) out.indicator = a.inside ? 0.0 : std::numeric_limits<double>::infinity();
  out.state = pack(s);
  remember_areas(v, out.state, q.no_ratio, A);
  return out;
}

std::string ReducedTransientModel::indicator_text(double indicator) const {
  (void)indicator;
  return "the lambda_a field left the reduced model's training envelope";
}

}  // namespace vasotone
