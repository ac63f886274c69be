// What the values of a table's reduced transient model must be before it is used (runtime/reduced/reduced_transient_data.h,
// validate_reduced; docs/tables.md section 7.1, "Validation"). The checksum proves a file whole, not plausible: a
// sealed /reduced with zero media weights, another variant's data, a basis that is not orthonormal or envelope
// thresholds that accept every field would answer quietly and wrongly. Every check here is cheap next to the read
// (measured in docs/tables.md): sums, Gram matrices of the bases, one pass over the map's centres.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/errors.h"
#include "common/table/table_io.h"
#include "common/text.h"
#include "runtime/reduced/reduced_transient_data.h"

namespace vasotone {

namespace {

struct Check {
  const std::string& path;
  std::string group;  // "/reduced/v0"
  [[noreturn]] void fail(const std::string& dataset, const std::string& what) const {
    throw InputError("table " + path + ": " + group + (dataset.empty() ? "" : "/" + dataset) + ": " + what +
                     " (a sealed but implausible reduced model; retrain it with `vasotone tables train`)");
  }
};

std::string num(double x) { return text::short_number(x); }  // "%.6g"

// The healthy-media elements of variant v in the table's mesh (tissue 0), in element order.
std::vector<int> media_elements(const table::TableData& t, int v) {
  std::vector<int> out;
  const auto& tissue = t.mesh.tissue[static_cast<std::size_t>(v)];
  for (std::size_t e = 0; e < tissue.size(); ++e)
    if (tissue[e] == 0) out.push_back(static_cast<int>(e));
  return out;
}

// Phi' M Phi = I (lumped mass M) within kOrthonormalTolerance.
void check_orthonormal(const Check& c, const char* name, const Eigen::MatrixXd& B, const Eigen::VectorXd* mass) {
  const Eigen::MatrixXd G =
      mass ? Eigen::MatrixXd(B.transpose() * mass->asDiagonal() * B) : Eigen::MatrixXd(B.transpose() * B);
  const double err = (G - Eigen::MatrixXd::Identity(G.rows(), G.cols())).cwiseAbs().maxCoeff();
  if (!(err <= kReducedOrthonormalTolerance))
    c.fail(name, std::string("columns are not orthonormal") + (mass ? " in the lumped-mass inner product" : "") +
                     " (max |B'" + (mass ? "M" : "") + "B - I| = " + num(err) + ", tolerance " +
                     num(kReducedOrthonormalTolerance) + ")");
}

void check_chemistry(const Check& c, const ReducedVariant& r) {
  const ReducedChemistryBasis& B = r.basis;
  if (!(B.D_no > 0) || !(B.D_ros > 0) || !(B.eta >= 0) || !(B.K_r > 0) || !(B.K_n > 0))
    c.fail("constants", "diffusivities and rate constants must be positive (eta >= 0), got D_NO " + num(B.D_no) +
                            ", D_ROS " + num(B.D_ros) + ", eta " + num(B.eta) + ", K C_ROS^b " + num(B.K_r) +
                            ", K C_NO^b " + num(B.K_n));
  if (!(B.media_no_lift >= 0 && B.media_no_lift <= 1))
    c.fail("constants", "the media mean of the lift must lie in [0, 1], got " + num(B.media_no_lift));
  if ((r.mass.array() < 0).any()) c.fail("mass", "negative lumped mass");
  if (((r.lift.array() != 0) && (r.lift.array() != 1)).any()) c.fail("lift", "values other than 0 and 1");
  if (!(r.mass.sum() > 0)) c.fail("mass", "total mass is not positive");
  check_orthonormal(c, "Phi", r.Phi, &r.mass);
  check_orthonormal(c, "Psi", r.Psi, &r.mass);
}

// Weights of the healthy media of the table's variant: >= 0, zero outside it, positive on it, sum 1. The map reads the
// same elements. A swapped or foreign variant fails here (the calcified wall's media is not the healthy wall's).
void check_media(const Check& c, const table::TableData& t, const ReducedVariant& r) {
  const std::vector<int> media = media_elements(t, r.variant);
  const Eigen::VectorXd& w = r.media_weight;
  std::size_t k = 0;
  for (Eigen::Index e = 0; e < w.size(); ++e) {
    const bool in_media = k < media.size() && media[k] == e;
    if (in_media) ++k;
    if (w[e] < 0) c.fail("media_weight", "negative weight at element " + std::to_string(e));
    if (in_media != (w[e] > 0))
      c.fail("media_weight",
             std::string(in_media ? "zero" : "non-zero") + " weight at element " + std::to_string(e) + ", which is " +
                 (in_media ? "" : "not ") + "healthy media in /mesh/tissue of variant " +
                 t.grid.variants[static_cast<std::size_t>(r.variant)].name() + " (weights of another variant?)");
  }
  const double sum = w.sum();
  if (!(std::abs(sum - 1.0) <= 1e-9)) c.fail("media_weight", "weights sum to " + num(sum) + ", not 1");
  if (r.map.elements != media)
    c.fail("map_elements", "the map's elements are not the healthy media of variant " +
                               t.grid.variants[static_cast<std::size_t>(r.variant)].name() +
                               " (another variant's map?)");
}

// The map's envelope: centres scaled to max |xi| = 1, the largest nearest-neighbour spacing recomputed, thresholds in
// the ranges the training writes (a residual in lambda_a units, factors of order 1). modes orthonormal.
void check_map(const Check& c, const ReducedVariant& r) {
  const LambdaAreaMap& M = r.map;
  check_orthonormal(c, "map_modes", M.modes, nullptr);
  if (M.centers.rows() < M.num_modes() + 2) c.fail("map_centers", "fewer centres than modes + 2");
  const double scale = M.centers.cwiseAbs().maxCoeff();
  if (!(std::abs(scale - 1.0) <= 1e-9))
    c.fail("map_centers", "centres are not scaled to max |xi| = 1 (max " + num(scale) + ")");
  if (!((M.mean.array() > 0).all() && (M.mean.array() < 3).all()))
    c.fail("map_mean", "mean lambda_a field outside (0, 3)");
  double spacing = 0;
  for (Eigen::Index i = 0; i < M.centers.rows(); ++i) {
    double d = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < M.centers.rows(); ++j)
      if (j != i) d = std::min(d, (M.centers.row(j) - M.centers.row(i)).norm());
    spacing = std::max(spacing, d);
  }
  if (!(std::abs(spacing - M.max_center_spacing) <= 1e-9 * std::max(1.0, spacing)))
    c.fail("map_scalars", "the largest centre spacing " + num(M.max_center_spacing) + " is not the centres' (" +
                              num(spacing) + "): the training envelope was edited");
  if (!(M.max_training_residual >= 0 && M.max_training_residual <= 3))
    c.fail("map_scalars",
           "the training residual " + num(M.max_training_residual) + " lies outside [0, 3] (lambda_a units)");
  if (!(M.residual_factor >= 1 && M.residual_factor <= 10) || !(M.distance_factor >= 1 && M.distance_factor <= 10))
    c.fail("map_scalars",
           "envelope factors " + num(M.residual_factor) + ", " + num(M.distance_factor) + " outside [1, 10]");
}

// The projected steady states against the table's own media-mean NO at every grid point of the variant: catches a
// basis or steady states of another variant, or points in another order.
void check_steady(const Check& c, const table::TableData& t, const ReducedVariant& r) {
  const table::Grid& G = t.grid;
  const int nN = static_cast<int>(G.no_ratio.size()), ru = r.basis.r_u();
  double worst = 0;
  int at = -1;
  for (int jp = 0; jp < static_cast<int>(G.mean_pressure.size()); ++jp)
    for (int jn = 0; jn < nN; ++jn) {
      const std::size_t k = static_cast<std::size_t>(jp) * nN + jn;
      const double N = G.no_ratio[static_cast<std::size_t>(jn)];
      const double reduced = 1.0 + r.basis.media_no.dot(r.steady[k].head(ru)) + (N - 1.0) * r.basis.media_no_lift;
      const double tab = t.points[static_cast<std::size_t>(G.index(r.variant, jp, jn))].media.no_ratio;
      const double err = std::abs(reduced - tab) / std::max(1e-3, std::abs(tab));
      if (!(err <= worst)) worst = err, at = G.index(r.variant, jp, jn);
    }
  if (!(worst <= kReducedSteadyTolerance))
    c.fail("steady", "the reduced steady media-mean NO misses the table's /points/no_media_mean by " +
                         num(100 * worst) + " % at point " + std::to_string(at) + " (tolerance " +
                         num(100 * kReducedSteadyTolerance) + " %): states of another variant or order");
}

}  // namespace

void validate_reduced(const table::TableData& t, const std::vector<ReducedVariant>& reduced, const std::string& path) {
  const table::Grid& G = t.grid;
  const std::size_t points = G.no_ratio.size() * G.mean_pressure.size();
  int last = -1;
  for (const ReducedVariant& r : reduced) {
    const Check c{path, "/reduced/v" + std::to_string(r.variant)};
    if (r.variant < 0 || r.variant >= static_cast<int>(G.variants.size()))
      c.fail("", "variant index outside the table's " + std::to_string(G.variants.size()) + " variants");
    if (r.variant <= last) c.fail("", "variants not in increasing order");
    last = r.variant;
    if (!G.variants[static_cast<std::size_t>(r.variant)].regulation)
      c.fail("", "a reduced model for variant " + G.variants[static_cast<std::size_t>(r.variant)].name() +
                     ", which has no tone regulation (its lambda_a field does not move)");
    if (!t.complete()) c.fail("", "the table is incomplete (a reduced model belongs to a complete table)");
    if (r.diffusion.size() != points || r.steady.size() != points)
      c.fail("steady", std::to_string(r.steady.size()) + " grid points, the variant has " + std::to_string(points));
    if (r.map.rbf_weights.cols() != t.n_sweep)
      c.fail("map_rbf_weights", std::to_string(r.map.rbf_weights.cols()) + " outputs, the sweep has " +
                                    std::to_string(t.n_sweep) + " pressures");
    if (r.media_weight.size() != t.mesh.num_elements())
      c.fail("media_weight",
             std::to_string(r.media_weight.size()) + " elements, /mesh has " + std::to_string(t.mesh.num_elements()));
    check_chemistry(c, r);
    check_media(c, t, r);
    check_map(c, r);
    check_steady(c, t, r);
  }
}

}  // namespace vasotone

namespace vasotone {

bool same_reduced(const std::vector<ReducedVariant>& a, const std::vector<ReducedVariant>& b) {
  if (a.size() != b.size()) return false;
  auto same_list = [](const auto& x, const auto& y, const auto& eq) {
    if (x.size() != y.size()) return false;
    for (std::size_t k = 0; k < x.size(); ++k)
      if (!eq(x[k], y[k])) return false;
    return true;
  };
  auto mat = [](const auto& x, const auto& y) { return x.rows() == y.rows() && x.cols() == y.cols() && x == y; };
  for (std::size_t k = 0; k < a.size(); ++k) {
    const ReducedVariant &x = a[k], &y = b[k];
    const ReducedChemistryBasis &P = x.basis, &Q = y.basis;
    const bool basis = P.D_no == Q.D_no && P.D_ros == Q.D_ros && P.eta == Q.eta && P.K_r == Q.K_r && P.K_n == Q.K_n &&
                       P.media_no_lift == Q.media_no_lift && mat(P.C, Q.C) && P.T_u == Q.T_u && P.T_v == Q.T_v &&
                       mat(P.beta_u, Q.beta_u) && mat(P.beta_v, Q.beta_v) && mat(P.element_no, Q.element_no) &&
                       mat(P.element_no_lift, Q.element_no_lift) && mat(P.media_no, Q.media_no) &&
                       mat(P.media_ros, Q.media_ros);
    const LambdaAreaMap &M = x.map, &N = y.map;
    const bool map =
        M.elements == N.elements && mat(M.mean, N.mean) && mat(M.modes, N.modes) && mat(M.centers, N.centers) &&
        mat(M.rbf_weights, N.rbf_weights) && mat(M.poly_weights, N.poly_weights) && M.length_scale == N.length_scale &&
        M.max_training_residual == N.max_training_residual && M.max_center_spacing == N.max_center_spacing &&
        M.residual_factor == N.residual_factor && M.distance_factor == N.distance_factor;
    const bool diffusion =
        same_list(x.diffusion, y.diffusion, [&](const ReducedDiffusion& d, const ReducedDiffusion& e) {
          return mat(d.S_u, e.S_u) && mat(d.S_v, e.S_v) && mat(d.s_g, e.s_g);
        });
    if (x.variant != y.variant || !basis || !map || !diffusion || !same_list(x.steady, y.steady, mat) ||
        !mat(x.Phi, y.Phi) || !mat(x.Psi, y.Psi) || !mat(x.mass, y.mass) || !mat(x.lift, y.lift) ||
        !mat(x.media_weight, y.media_weight) || x.training_steps != y.training_steps)
      return false;
  }
  return true;
}

}  // namespace vasotone
