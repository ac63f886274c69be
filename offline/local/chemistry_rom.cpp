#include "offline/local/chemistry_rom.h"

#include <algorithm>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>
#include <utility>

#include "common/dense_svd.h"
#include "common/errors.h"

namespace vasotone::offline {

namespace {
// Lumped-mass POD of the columns of X (nodes x snapshots), weights m (0 on the intima).
Eigen::MatrixXd pod(const Eigen::MatrixXd& X, const Eigen::VectorXd& m, const PodOptions& o, std::vector<double>& sv) {
  const Eigen::VectorXd sq = m.array().sqrt();
  const Eigen::MatrixXd W = sq.asDiagonal() * X;
  Eigen::VectorXd s;
  Eigen::MatrixXd Uall;
  if (W.cols() > W.rows()) {
    // More snapshots than nodes: the eigenvectors of W W' (nodes x nodes) are the left singular vectors; fine
    // for the leading modes (sigma_k / sigma_0 >> 1e-8).
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(W * W.transpose());
    const Eigen::Index n = W.rows();
    s.resize(n);
    Uall.resize(n, n);
    for (Eigen::Index k = 0; k < n; ++k) {  // descending
      s[k] = std::sqrt(std::max(0.0, eig.eigenvalues()[n - 1 - k]));
      Uall.col(k) = eig.eigenvectors().col(n - 1 - k);
    }
  } else {
    ThinLeftSvd svd = thin_left_svd(W);
    s = std::move(svd.singular_values);
    Uall = std::move(svd.u);
  }
  sv.assign(s.data(), s.data() + s.size());
  int r = 0;
  while (r < s.size() && r < o.max_modes && s[r] > 0 && s[r] >= o.relative_singular_value * s[0]) ++r;
  if (r == 0) r = 1;  // a trivial history (all basal): one mode, which the dynamics leave at zero
  Eigen::MatrixXd U = Uall.leftCols(r);
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(m.size());
  for (int a = 0; a < m.size(); ++a)
    if (m[a] > 0) inv[a] = 1.0 / sq[a];
  return inv.asDiagonal() * U;  // Phi = M^{-1/2} U: Phi' M Phi = U' U = I
}
}  // namespace

ChemistryRom build_chemistry_rom(WallChemistry& chem, const ChemistrySnapshots& snaps, const PodOptions& o) {
  WallReactionDiffusion& rd = chem.solver();
  const int n = chem.chemistry_mesh().mesh.num_nodes();
  if (snaps.size() == 0) throw InputError("reduced chemistry: no snapshots");
  ChemistryRom rom;
  rom.g = Eigen::VectorXd::Zero(n);
  rom.mass = rd.lumped_mass();
  for (int a = 0; a < n; ++a)
    if (rd.is_dirichlet(a)) {
      rom.g[a] = 1.0;
      rom.mass[a] = 0.0;
    }
  Eigen::MatrixXd U(n, snaps.size()), V(n, snaps.size());
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    if (snaps.u[k].size() != n || snaps.v[k].size() != n) throw InputError("reduced chemistry: snapshot not on the chemistry mesh");
    U.col(k) = snaps.u[k] - (snaps.no_ratio[k] - 1.0) * rom.g;
    V.col(k) = snaps.v[k];
  }
  rom.Phi = pod(U, rom.mass, o, rom.singular_values_no);
  rom.Psi = pod(V, rom.mass, o, rom.singular_values_ros);
  const int ru = static_cast<int>(rom.Phi.cols()), rv = static_cast<int>(rom.Psi.cols());
  ReducedChemistryBasis& B = rom.basis;
  const ChemistryConstants& c = rd.constants();
  B.D_no = c.D_no;
  B.D_ros = c.D_ros;
  B.eta = c.eta;
  B.K_r = c.K * c.c_ros_b;
  B.K_n = c.K * c.c_no_b;
  B.C = rom.Phi.transpose() * rom.mass.asDiagonal() * rom.Psi;
  B.T_u.assign(static_cast<std::size_t>(ru) * ru * rv, 0.0);
  B.T_v.assign(static_cast<std::size_t>(rv) * ru * rv, 0.0);
  for (int a = 0; a < n; ++a) {
    if (rom.mass[a] == 0) continue;
    const double m = rom.mass[a];
    for (int j = 0; j < ru; ++j)
      for (int k = 0; k < rv; ++k) {
        const double mjk = m * rom.Phi(a, j) * rom.Psi(a, k);
        for (int i = 0; i < ru; ++i) B.T_u[(static_cast<std::size_t>(i) * ru + j) * rv + k] += rom.Phi(a, i) * mjk;
        for (int i = 0; i < rv; ++i) B.T_v[(static_cast<std::size_t>(i) * ru + j) * rv + k] += rom.Psi(a, i) * mjk;
      }
  }
  Eigen::VectorXd bu = rd.basal_imbalance_no(), bv = rd.basal_imbalance_ros();
  for (int a = 0; a < n; ++a)
    if (rom.mass[a] == 0) bu[a] = bv[a] = 0;
  B.beta_u = rom.Phi.transpose() * bu;
  B.beta_v = rom.Psi.transpose() * bv;
  // Outputs: mechanics-element averages and healthy-media means (reference areas), as WallChemistry's.
  const ChemistryMesh& cm = chem.chemistry_mesh();
  const Mesh& mesh = chem.mesh();
  auto elements = [&](const Eigen::VectorXd& nodal) { return cm.parent_average(rd.element_average(nodal)); };
  const int n_el = mesh.num_elements();
  Eigen::VectorXd media_w = Eigen::VectorXd::Zero(n_el);
  for (int e = 0; e < n_el; ++e)
    if (mesh.tissue[e] == Tissue::Media) media_w[e] = mesh.element_area(e);
  if (media_w.sum() > 0) media_w /= media_w.sum();
  B.element_no.resize(n_el, ru);
  for (int j = 0; j < ru; ++j) B.element_no.col(j) = elements(rom.Phi.col(j));
  B.element_no_lift = elements(rom.g);
  B.media_no = media_w.transpose() * B.element_no;
  B.media_no_lift = media_w.dot(B.element_no_lift);
  Eigen::MatrixXd element_ros(n_el, rv);
  for (int j = 0; j < rv; ++j) element_ros.col(j) = elements(rom.Psi.col(j));
  B.media_ros = media_w.transpose() * element_ros;
  B.check();
  return rom;
}

ReducedDiffusion ChemistryRom::diffusion(const WallReactionDiffusion& rd) const {
  const Eigen::SparseMatrix<double>& S = rd.diffusion_stiffness();
  const Eigen::MatrixXd SPhi = S * Phi;
  return {Phi.transpose() * SPhi, Psi.transpose() * (S * Psi), SPhi.transpose() * g};
}

ReducedChemistryState ChemistryRom::project(const ChemFields& f, double N) const {
  ReducedChemistryState s;
  s.a = Phi.transpose() * (mass.asDiagonal() * (f.u - (N - 1.0) * g));
  s.b = Psi.transpose() * (mass.asDiagonal() * f.v);
  s.no_ratio = N;
  return s;
}

ChemFields ChemistryRom::reconstruct(const ReducedChemistryState& s) const {
  return {Phi * s.a + (s.no_ratio - 1.0) * g, Psi * s.b};
}

}  // namespace vasotone::offline
