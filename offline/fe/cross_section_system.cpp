#include "offline/fe/cross_section_system.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "common/errors.h"
#include "common/polygon.h"
#include "common/stopwatch.h"

namespace vasotone::offline {

namespace {
// ||f_ext|| of 1 kPa on the reference intima with load thickness t (the scale of the residual test).
double reference_force(const Discretization& d, double t) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(d.n_dofs);
  for (const auto& ed : d.edges) {
    Eigen::Vector4d fe;
    Eigen::Matrix4d Ke;
    follower_edge(d.mesh.nodes.col(ed[0]), d.mesh.nodes.col(ed[1]), 1e3, t, fe, Ke);
    f.segment<2>(2 * ed[0]) += fe.head<2>();
    f.segment<2>(2 * ed[1]) += fe.tail<2>();
  }
  return f.norm();
}
// Adds the local matrix Ke (n x n, row-major map of value indices, -1: a constrained entry, skipped) into the
// global matrix's value array: the scatter of step-44's copy_local_to_global.
template <int n, class Local>
void scatter(const int* map, const Local& Ke, double* val) {
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (map[n * i + j] >= 0) val[map[n * i + j]] += Ke(i, j);
}
}  // namespace

CrossSectionSystem::CrossSectionSystem(const Parameters& p, std::shared_ptr<const Discretization> d, TissueLaws laws)
    : params_(p), dofs_(std::move(d)), laws_(std::move(laws)) {
  const Mesh& mesh = dofs_->mesh;
  const int ne = mesh.num_elements();
  law_.resize(ne);
  kappa_.resize(ne);
  for (int e = 0; e < ne; ++e) {
    const int t = static_cast<int>(mesh.tissue[e]);
    if (!laws_.law[t])
      throw InputError(std::string("CrossSectionModel: no constitutive law for tissue ") + tissue_name(mesh.tissue[e]));
    if (!(std::isfinite(laws_.bulk_modulus[t]) && laws_.bulk_modulus[t] > 0.0))
      throw InputError(std::string("CrossSectionModel: the bulk modulus of tissue ") + tissue_name(mesh.tissue[e]) +
                       " must be > 0");
    law_[e] = laws_.law[t].get();
    kappa_[e] = laws_.bulk_modulus[t];
  }
  lambda_z_ = p.geometry.axial_stretch;
  load_on_current_thickness_ = p.mechanics.lumen_load == LumenLoad::CurrentThickness;
  force_scale_ = reference_force(*dofs_, load_thickness(lambda_z_));
  const double kappa_media = laws_.bulk_modulus[static_cast<int>(Tissue::Media)];
  merit_weight_ = std::min(1.0, p.media.elastin_shear_modulus / kappa_media);
}

AssemblyScratch CrossSectionSystem::make_scratch() const {
  AssemblyScratch s;
  s.K = dofs_->pattern;
  s.r = Eigen::VectorXd::Zero(dofs_->n_dofs);
  s.mismatch = Eigen::VectorXd::Zero(dofs_->num_elements());
  s.G.resize(dofs_->num_elements());
  return s;
}

bool CrossSectionSystem::assemble(const AssemblyPoint& x, AssemblyScratch& s, bool with_tangent) const {
  const auto t0 = std::chrono::steady_clock::now();
  const Discretization& d = *dofs_;
  const int ne = d.num_elements();
  s.r.setZero(d.n_dofs);
  s.potential = 0.0;
  s.G.resize(ne);
  s.mismatch.resize(ne);
  double* val = s.K.valuePtr();
  if (with_tangent) std::fill(val, val + s.K.nonZeros(), 0.0);
  ElementOutput out;
  bool ok = true;
  for (int e = 0; e < ne && ok; ++e) {
    const Vec8 ue = d.gather(x.u, e);
    const double* pe_ptr = x.pe ? x.pe + e : nullptr;
    if (!q1p0_element(d.geo[e], *law_[e], x.state[e], kappa_[e], x.lambda_z, ue, with_tangent, out, pe_ptr)) {
      ok = false;
      break;
    }
    s.potential += out.energy;
    s.G[e] = out.G;
    s.mismatch[e] = kappa_[e] * (out.Jbar - 1.0) - out.p;
    for (int a = 0; a < 4; ++a) s.r.segment<2>(2 * d.mesh.elements(a, e)) += out.residual.segment<2>(2 * a);
    if (with_tangent) scatter<8>(&d.element_map[64 * e], out.tangent, val);
  }
  if (ok) {
    add_lumen_load(x, s, with_tangent);
    if (with_tangent)
      for (int idx : d.fixed_diag) val[idx] = 1.0;
    ok = s.r.allFinite() && std::isfinite(s.potential);
  }
  s.seconds = seconds_since(t0);
  return ok;
}

// Follower lumen pressure on the current intima; potential -t p (enclosed area) with the load's thickness t
// (lambda_z or 1: mechanics.lumen_load).
void CrossSectionSystem::add_lumen_load(const AssemblyPoint& x, AssemblyScratch& s, bool with_tangent) const {
  const Discretization& d = *dofs_;
  const double p = x.lumen_pressure;
  const double t_load = load_thickness(x.lambda_z);
  double* val = s.K.valuePtr();
  double area2 = 0.0;
  for (std::size_t k = 0; k < d.edges.size(); ++k) {
    const int a = d.edges[k][0], b = d.edges[k][1];
    const Eigen::Vector2d xa = d.mesh.nodes.col(a) + x.u.segment<2>(2 * a);
    const Eigen::Vector2d xb = d.mesh.nodes.col(b) + x.u.segment<2>(2 * b);
    area2 += shoelace_term(xa, xb);  // the lumen polygon's area (common/polygon.h), summed along its edges
    Eigen::Vector4d fe;
    Eigen::Matrix4d Ke;
    follower_edge(xa, xb, p, t_load, fe, Ke);
    s.r.segment<2>(2 * a) -= fe.head<2>();
    s.r.segment<2>(2 * b) -= fe.tail<2>();
    if (with_tangent) scatter<4>(&d.edge_map[16 * k], Ke, val);
  }
  s.potential -= t_load * p * 0.5 * area2;
}

Eigen::VectorXd CrossSectionSystem::condensed_pressures(const Eigen::VectorXd& u, double lz) const {
  const Discretization& d = *dofs_;
  Eigen::VectorXd pv(d.num_elements());
  for (int e = 0; e < d.num_elements(); ++e) {
    const Vec8 ue = d.gather(u, e);
    double Jint = 0.0;
    for (int q = 0; q < 4; ++q) Jint += lz * element_F2D(d.geo[e], q, ue).determinant() * d.geo[e].JxW[q];
    pv[e] = kappa_[e] * (Jint / d.geo[e].volume - 1.0);
  }
  return pv;
}

Eigen::MatrixXd CrossSectionSystem::dense_tangent(const Eigen::VectorXd& u, double lumen_pressure,
                                                  const std::vector<InelasticState>& state) const {
  const Discretization& d = *dofs_;
  Eigen::MatrixXd Kd = Eigen::MatrixXd::Zero(d.n_dofs, d.n_dofs);
  ElementOutput out;
  for (int e = 0; e < d.num_elements(); ++e) {
    if (!q1p0_element(d.geo[e], *law_[e], state[e], kappa_[e], lambda_z_, d.gather(u, e), true, out))
      throw SolverError("CrossSectionModel::dense_tangent: inverted element");
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 8; ++j)
        Kd(2 * d.mesh.elements(i / 2, e) + i % 2, 2 * d.mesh.elements(j / 2, e) + j % 2) += out.tangent(i, j);
  }
  for (const auto& ed : d.edges) {
    const Eigen::Vector2d xa = d.mesh.nodes.col(ed[0]) + u.segment<2>(2 * ed[0]);
    const Eigen::Vector2d xb = d.mesh.nodes.col(ed[1]) + u.segment<2>(2 * ed[1]);
    Eigen::Vector4d fe;
    Eigen::Matrix4d Ke;
    follower_edge(xa, xb, lumen_pressure, load_thickness(lambda_z_), fe, Ke);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) Kd(2 * ed[i / 2] + i % 2, 2 * ed[j / 2] + j % 2) += Ke(i, j);
  }
  return Kd;
}

ElementFields CrossSectionSystem::element_fields(const Eigen::VectorXd& u, double lz,
                                                 const std::vector<InelasticState>& state) const {
  const Discretization& d = *dofs_;
  const int ne = d.num_elements();
  ElementFields f;
  f.lambda_theta.resize(ne);
  f.J.resize(ne);
  f.pressure.resize(ne);
  f.cauchy.resize(ne);
  f.sigma_theta.resize(ne);
  f.sigma_theta_smc.resize(ne);
  for (int e = 0; e < ne; ++e) {
    const ElementGeometry& g = d.geo[e];
    const Vec8 ue = d.gather(u, e);
    double Jint = 0.0;
    for (int q = 0; q < 4; ++q) Jint += lz * element_F2D(g, q, ue).determinant() * g.JxW[q];
    const double Jbar = Jint / g.volume;
    const double pe = kappa_[e] * (Jbar - 1.0);
    double lt = 0.0, st = 0.0, ss = 0.0;
    Mat3 sig = Mat3::Zero();
    const bool smc = laws_.smc && d.mesh.tissue[e] == Tissue::Media && params_.media.smc;
    for (int q = 0; q < 4; ++q) {
      const Mat3 F = embed_F(element_F2D(g, q, ue), lz);
      const double J = F.determinant();
      const double w = g.JxW[q] / g.volume;
      const Vec3& et = g.basis[q].e_theta;
      const Vec3 Fet = F * et;
      const Vec3 et_cur = Fet.normalized();  // push-forward of e_theta (Fig. 9's e'_theta)
      lt += w * Fet.norm();                  // sqrt(e_theta . C e_theta)
      const MaterialResponse r = law_[e]->evaluate(F, g.basis[q], state[e]);
      const Mat3 s = r.P * F.transpose() / J + pe * Mat3::Identity();
      sig += w * s;
      st += w * et_cur.dot(s * et_cur);
      if (smc) {
        // Fig. 9 prints sigma_theta,smc = (e'_theta . sigma_smc e'_theta)^{1/2}; the square root of a
        // stress is dimensionally inconsistent, so the projection itself is reported (Pa).
        const MaterialResponse rs = laws_.smc->evaluate(F, g.basis[q], state[e]);
        ss += w * et_cur.dot((rs.P * F.transpose() / J) * et_cur);
      }
    }
    f.lambda_theta[e] = lt;
    f.J[e] = Jbar;
    f.pressure[e] = pe;
    f.cauchy[e] = sig;
    f.sigma_theta[e] = st;
    f.sigma_theta_smc[e] = ss;
  }
  return f;
}

}  // namespace vasotone::offline
