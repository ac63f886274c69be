// CrossSectionModel on small meshes with the test law: global residual = gradient of the total potential
// (follower pressure included), tangent = Jacobian of the residual, a patch test on a distorted mesh,
// observed quadratic Newton convergence, vanishing reactions, path independence of the homotopy,
// SolverError on failure.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>

#include "common/errors.h"
#include "offline/fe/cross_section_model.h"
#include "tests/offline/fe/test_law.h"

using namespace vasotone;
using namespace vasotone::offline;
using vasotone::offline::testing::TestLaw;

namespace {
Parameters small_params(const char* shape = "lobed") {
  Parameters p;
  p.geometry.shape = parse<SectionShape>(shape, "test");
  p.geometry.mesh_circumferential = 16;
  p.geometry.mesh_radial_media = 2;
  p.geometry.mesh_radial_adventitia = 1;
  return p;
}
TissueLaws test_laws(double k_fibre = 20e3) {
  TissueLaws l;
  l.law[0] = std::make_shared<TestLaw>(10e3, k_fibre);
  l.law[1] = std::make_shared<TestLaw>(10e3, 0.0);
  l.law[2] = std::make_shared<TestLaw>(300e3, 0.0);
  l.bulk_modulus = tissue_bulk_moduli(Parameters{});
  return l;
}
std::vector<InelasticState> media_state(const Mesh& m, double la) {
  std::vector<InelasticState> s(m.num_elements());
  for (int e = 0; e < m.num_elements(); ++e)
    if (m.tissue[e] == Tissue::Media) s[e] = {la, 1.0 + 0.15 * (la - 1.0)};
  return s;
}
double rel_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }
}  // namespace

TEST_CASE("model: residual = gradient of the potential, tangent = Jacobian (follower load included)", "[fe][model]") {
  const Parameters p = small_params();
  CrossSectionModel model(p, build_mesh(p.geometry, p.calcification), test_laws());
  const Mesh& m = model.mesh();
  const auto s = media_state(m, 0.8);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  // A general state: radial contraction, a lobe-shaped perturbation and noise.
  Eigen::VectorXd uv(2 * m.num_nodes());
  for (int n = 0; n < m.num_nodes(); ++n) {
    const Eigen::Vector2d X = m.nodes.col(n);
    uv.segment<2>(2 * n) = -0.12 * X + 2e-5 * Eigen::Vector2d(u(rng), u(rng));
  }
  const double pressure = 100 * units::mmHg;
  const Eigen::VectorXd r = model.residual(uv, pressure, s);
  const Eigen::MatrixXd K = model.dense_tangent(uv, pressure, s);
  const double h = 1e-9;
  Eigen::VectorXd r_fd(r.size());
  Eigen::MatrixXd K_fd(r.size(), r.size());
  for (int d = 0; d < r.size(); ++d) {
    Eigen::VectorXd up = uv, um = uv, up2 = uv, um2 = uv;
    up[d] += h;
    um[d] -= h;
    up2[d] += 2 * h;
    um2[d] -= 2 * h;
    r_fd[d] = (model.potential(um2, pressure, s) - 8 * model.potential(um, pressure, s) +
               8 * model.potential(up, pressure, s) - model.potential(up2, pressure, s)) / (12 * h);
    K_fd.col(d) = (model.residual(um2, pressure, s) - 8 * model.residual(um, pressure, s) +
                   8 * model.residual(up, pressure, s) - model.residual(up2, pressure, s)) / (12 * h);
  }
  CHECK(rel_error(r, r_fd) < 1e-6);
  CHECK(rel_error(K, K_fd) < 1e-6);
  // Closed intima loop: the pressure load is conservative, the assembled tangent symmetric.
  CHECK(rel_error(K, K.transpose()) < 1e-12);
}

TEST_CASE("model: patch test, homogeneous deformation reproduced exactly on a distorted mesh", "[fe][model]") {
  Parameters p = small_params("circular");
  p.geometry.mesh_radial_media = 3;
  p.geometry.mesh_radial_adventitia = 2;
  Mesh mesh = build_mesh(p.geometry, p.calcification);
  // Distort the interior nodes (boundary loops untouched, elements stay convex).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < mesh.n_circumferential; ++i)
    for (int j = 1; j < mesh.n_radial; ++j) mesh.nodes.col(mesh.node_index(i, j)) += 60e-6 * Eigen::Vector2d(u(rng), u(rng));
  // Isotropic law (no e_theta fibre): a homogeneous F is then an equilibrium of the interior.
  TissueLaws laws;
  laws.law[0] = laws.law[1] = laws.law[2] = std::make_shared<TestLaw>(10e3, 0.0);
  laws.bulk_modulus = tissue_bulk_moduli(p);
  CrossSectionModel model(p, mesh, laws);
  const std::vector<InelasticState> s(mesh.num_elements());
  Eigen::Matrix2d F0;
  F0 << 0.93, 0.11, -0.04, 0.87;  // det F0 * lambda_z != 1: the condensed pressure is active too
  const int nd = 2 * mesh.num_nodes();
  Eigen::VectorXd u_exact(nd);
  for (int n = 0; n < mesh.num_nodes(); ++n)
    u_exact.segment<2>(2 * n) = (F0 - Eigen::Matrix2d::Identity()) * mesh.nodes.col(n);
  std::vector<int> free;
  for (int i = 0; i < mesh.n_circumferential; ++i)
    for (int j = 1; j < mesh.n_radial; ++j) free.push_back(2 * mesh.node_index(i, j)), free.push_back(2 * mesh.node_index(i, j) + 1);
  const Eigen::VectorXd r_exact = model.residual(u_exact, 0.0, s);
  const double force_scale = 10e3 * 100e-6;  // mu * element size, N/m
  double r_free = 0;
  for (int d : free) r_free = std::max(r_free, std::abs(r_exact[d]));
  CHECK(r_free < 1e-9 * force_scale * 1e4);  // kappa/mu = 1e4 amplifies round-off
  // Newton on the interior dofs with the exact boundary values, from a perturbed interior (0.5 um;
  // plain condensed Newton without line search, so start inside its basin at kappa/mu = 1e4).
  Eigen::VectorXd uv = u_exact;
  for (int d : free) uv[d] += 0.5e-6 * u(rng);
  for (int it = 0; it < 20; ++it) {
    const Eigen::VectorXd r = model.residual(uv, 0.0, s);
    const Eigen::MatrixXd K = model.dense_tangent(uv, 0.0, s);
    const int nf = static_cast<int>(free.size());
    Eigen::MatrixXd Kff(nf, nf);
    Eigen::VectorXd rf(nf);
    for (int a = 0; a < nf; ++a) {
      rf[a] = r[free[a]];
      for (int b = 0; b < nf; ++b) Kff(a, b) = K(free[a], free[b]);
    }
    const Eigen::VectorXd du = Kff.lu().solve(-rf);
    for (int a = 0; a < nf; ++a) uv[free[a]] += du[a];
    if (du.lpNorm<Eigen::Infinity>() < 1e-16) break;
  }
  double err = 0, umax = u_exact.lpNorm<Eigen::Infinity>();
  for (int d : free) err = std::max(err, std::abs(uv[d] - u_exact[d]));
  INFO("max interior error " << err << " m, max displacement " << umax << " m");
  CHECK(err < 1e-10 * umax);
}

TEST_CASE("model: Newton converges quadratically, reactions vanish at equilibrium", "[fe][model]") {
  const Parameters p = small_params();
  CrossSectionModel model(p, build_mesh(p.geometry, p.calcification), test_laws());
  const auto s = media_state(model.mesh(), 0.75);
  model.solve(0.0, s);  // unloaded state at lambda_a = 0.75 (homotopy from the reference)
  model.newton_options().residual_tolerance = 1e-12;
  model.solve(60 * units::mmHg, s);  // one load step from the unloaded state
  const auto& h = model.stats().last_residual_history;
  REQUIRE(h.size() >= 4);
  // Order estimates log(r_{k+1}/r_k) / log(r_k/r_{k-1}) over the iterations above round-off.
  const double floor = 1e-10 * h.front();
  int n_checked = 0;
  double q_best = 0;
  for (std::size_t k = 1; k + 1 < h.size(); ++k) {
    if (h[k + 1] < floor || h[k] >= h[k - 1]) continue;
    const double q = std::log(h[k + 1] / h[k]) / std::log(h[k] / h[k - 1]);
    q_best = std::max(q_best, q);
    ++n_checked;
  }
  std::string hist;
  for (double x : h) hist += std::to_string(x) + " ";
  INFO("residual history " << hist);
  REQUIRE(n_checked >= 1);
  CHECK(q_best > 1.8);
  // Reactions at the three constrained dofs against the size of the applied load.
  const double f_scale = 60 * units::mmHg * p.geometry.axial_stretch * model.reference_lumen_area() / p.geometry.inner_radius;
  CHECK(model.reactions().norm() < 1e-8 * f_scale);
  CHECK(model.lumen_area() > model.reference_lumen_area() * 0.5);
}

TEST_CASE("model: homotopy is path independent and snapshots restore", "[fe][model]") {
  const Parameters p = small_params();
  const Mesh mesh = build_mesh(p.geometry, p.calcification);
  CrossSectionModel direct(p, mesh, test_laws()), path(p, mesh, test_laws());
  const auto s_end = media_state(mesh, 0.65);
  direct.solve(90 * units::mmHg, s_end);  // from the reference in one call
  path.solve(0.0, media_state(mesh, 1.2));
  path.solve(150 * units::mmHg, media_state(mesh, 0.9));
  const auto snap = path.snapshot();
  const double area_snap = path.lumen_area();
  path.solve(90 * units::mmHg, s_end);
  CHECK(path.lumen_area() == Approx(direct.lumen_area()).epsilon(1e-9));
  CHECK((path.current_nodes() - direct.current_nodes()).lpNorm<Eigen::Infinity>() < 1e-12);
  path.restore(snap);
  CHECK(path.lumen_area() == Approx(area_snap).epsilon(1e-14));
  CHECK(path.pressure() == 150 * units::mmHg);
}

TEST_CASE("model: failure is a SolverError naming step, pressure and residual", "[fe][model]") {
  const Parameters p = small_params();
  CrossSectionModel model(p, build_mesh(p.geometry, p.calcification), test_laws());
  model.newton_options().max_iterations = 1;
  model.newton_options().max_step_cuts = 2;
  model.newton_options().max_snap_throughs = 0;  // the pseudo-time walk would get there (next test)
  try {
    model.solve(200 * units::mmHg, media_state(model.mesh(), 0.75));
    FAIL("expected SolverError");
  } catch (const SolverError& e) {
    const std::string msg = e.what();
    INFO(msg);
    CHECK(msg.find("load step") != std::string::npos);
    CHECK(msg.find("mmHg") != std::string::npos);
    CHECK(msg.find("residual") != std::string::npos);
  }
}

// The snap-through (offline/fe/snap_through.cpp) on a homotopy whose every load step fails: no step cuts and
// Newton limited to 4 iterations, too few from the reference to 200 mmHg. The pseudo-time walk must reach the
// equilibrium the ordinary continuation reaches (the reference: default options), to the Newton tolerance.
TEST_CASE("model: a stalled homotopy snaps through to the continuation's equilibrium", "[fe][model]") {
  const Parameters p = small_params();
  const Mesh mesh = build_mesh(p.geometry, p.calcification);
  const auto s = media_state(mesh, 0.75);
  CrossSectionModel reference(p, mesh, test_laws()), stalled(p, mesh, test_laws());
  reference.solve(200 * units::mmHg, s);
  stalled.newton_options().max_iterations = 4;
  stalled.newton_options().max_step_cuts = 0;
  stalled.newton_options().max_snap_throughs = 0;
  CHECK_THROWS_AS(stalled.solve(200 * units::mmHg, s), SolverError);  // the path without the snap fails
  CHECK(stalled.stats().snap_throughs == 0);
  stalled.newton_options().max_snap_throughs = 1;
  stalled.solve(200 * units::mmHg, s);
  CHECK(stalled.stats().snap_throughs == 1);
  CHECK(stalled.lumen_area() == Approx(reference.lumen_area()).epsilon(1e-8));
  // The same deformed shape up to a rigid translation: the three constrained dofs keep the value of the first
  // solve's start, u = (lambda_z^-1/2 - 1) X when its Newton converges (the reference), u = 0 when it does not (the
  // stalled model, 4 iterations): the fixed intima node then sits 0.7 mm apart. Positions about the centroid.
  auto centred = [](const Eigen::Matrix2Xd& x) -> Eigen::Matrix2Xd { return x.colwise() - x.rowwise().mean(); };
  CHECK((centred(stalled.current_nodes()) - centred(reference.current_nodes())).lpNorm<Eigen::Infinity>() <
        1e-9 * p.geometry.inner_radius);
  // Reactions at the three constrained dofs against the applied load, as for every converged solve.
  const double f_scale =
      200 * units::mmHg * p.geometry.axial_stretch * stalled.reference_lumen_area() / p.geometry.inner_radius;
  CHECK(stalled.reactions().norm() < 1e-8 * f_scale);
}

TEST_CASE("element state helper: Eq. 26 in the healthy media, (1, 1) in adventitia and calcification", "[fe][state]") {
  Parameters p = small_params();
  p.calcification.enabled = true;
  const Mesh m = build_mesh(p.geometry, p.calcification);
  const double la = 0.62;
  const auto s = uniform_active_state(p, m, la);
  int n_media = 0, n_calc = 0;
  for (int e = 0; e < m.num_elements(); ++e) {
    if (m.tissue[e] == Tissue::Media) {
      ++n_media;
      CHECK(s[e].lambda_a == la);
      CHECK(s[e].lambda_s == Approx(1.0 + p.tone.xi_c * (la - 1.0)).epsilon(1e-15));
    } else {
      n_calc += m.tissue[e] == Tissue::Calcified;
      CHECK(s[e].lambda_a == 1.0);
      CHECK(s[e].lambda_s == 1.0);
    }
  }
  CHECK(n_media > 0);
  CHECK(n_calc > 0);
  // A layer without SMC (media.smc = false) gets no active state either.
  p.media.smc = false;
  for (const auto& x : uniform_active_state(p, m, la)) CHECK((x.lambda_a == 1.0 && x.lambda_s == 1.0));
  CHECK_THROWS_AS(element_state_from_active_stretch(p, m, std::vector<double>(3, 0.7)), InputError);
}
