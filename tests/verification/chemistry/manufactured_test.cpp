// Manufactured-solution verification of the NO/ROS reaction-diffusion solver on a DEFORMED mesh
// (diffusion J C^-1 of a smooth non-trivial map, Eq. 22): observed L2 order in space under uniform
// refinement, and observed order in time of the BDF2 scheme with a time-dependent exact solution; plus a
// spatially uniform exact solution (the ODE of Eq. 22 without diffusion) that isolates the time error.
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>
#include <vector>

#include "../../offline/chemistry/chem_test_mesh.h"
#include "common/parameters.h"
#include "mms.h"
#include "offline/chemistry/reaction_diffusion.h"

using namespace vasotone;
using namespace vasotone::offline;

namespace {

chem_test::AnnulusSpec spec(int level) {
  chem_test::AnnulusSpec s;  // the paper's mean wall: 5.55 mm lumen, 0.8 mm media, 0.4 mm adventitia
  s.n_circ = 24 << level;
  s.n_media = 2 << level;
  s.n_adv = 2 << level;
  return s;
}

// Steady manufactured problem at refinement levels 0..levels-1; returns the L2 errors (u, v).
std::vector<mms::L2> steady_errors(const ChemistryConstants& c, int levels, bool current) {
  std::vector<mms::L2> out;
  for (int l = 0; l < levels; ++l) {
    const chem_test::AnnulusSpec s = spec(l);
    const Mesh mesh = chem_test::annulus(s);
    WallReactionDiffusion rd(mesh, c);
    mms::Problem pb{c, {s.r_i, s.r_o}, {}, current};
    pb.setup(rd);
    ChemFields y = ChemFields::basal(mesh.num_nodes());
    const ChemSolveReport rep = rd.solve_steady(y);
    REQUIRE(rep.residual < 1e-10);
    out.push_back(mms::l2_error(rd.mesh(), y, pb.ex, 0.0));
  }
  return out;
}

void check_orders(const std::vector<mms::L2>& e, const char* label) {
  for (std::size_t l = 0; l < e.size(); ++l)
    std::cout << label << " level " << l << ": L2 error u " << e[l].err_u / e[l].norm_u << ", v "
              << e[l].err_v / e[l].norm_v << " (relative)\n";
  for (std::size_t l = 1; l < e.size(); ++l) {
    const double pu = std::log2(e[l - 1].err_u / e[l].err_u), pv = std::log2(e[l - 1].err_v / e[l].err_v);
    std::cout << "  order " << l - 1 << "->" << l << ": u " << pu << ", v " << pv << "\n";
  }
  const std::size_t n = e.size();
  const double pu = std::log2(e[n - 2].err_u / e[n - 1].err_u), pv = std::log2(e[n - 2].err_v / e[n - 1].err_v);
  INFO(label << ": finest observed orders u " << pu << ", v " << pv);
  CHECK(pu > 1.85);
  CHECK(pu < 2.2);
  CHECK(pv > 1.85);
  CHECK(pv < 2.2);
  CHECK(e[n - 1].err_u / e[n - 1].norm_u < 2e-3);
  CHECK(e[n - 1].err_v / e[n - 1].norm_v < 2e-3);
}

}  // namespace

TEST_CASE("chemistry MMS: second order in space on a deformed mesh (paper constants)", "[chemistry][mms]") {
  const ChemistryConstants c = ChemistryConstants::from(Parameters{});
  check_orders(steady_errors(c, 4, true), "MMS deformed, Table 2 constants");
}

TEST_CASE("chemistry MMS: second order in space on a deformed mesh (diffusion-dominated, K_RNS / 1000)",
          "[chemistry][mms]") {
  // With the paper's K_RNS the fast reaction mode dominates; slowing the reaction by 1e3 makes the
  // (anisotropic, J C^-1) diffusion the leading operator, so its discretisation is what is measured.
  ChemistryConstants c = ChemistryConstants::from(Parameters{});
  c.K *= 1e-3;
  check_orders(steady_errors(c, 4, true), "MMS deformed, K_RNS/1000");
}

TEST_CASE("chemistry MMS: BDF2 is second order in time with a time-dependent exact solution (deformed mesh)",
          "[chemistry][mms]") {
  const ChemistryConstants c = ChemistryConstants::from(Parameters{});
  const chem_test::AnnulusSpec s = spec(1);
  const Mesh mesh = chem_test::annulus(s);
  // g(t) = 1 + 0.5 sin(2 pi t / 600 s): the exact solution changes on the NO slow-mode time scale.
  mms::Problem pb{c, {s.r_i, s.r_o, 600.0}, {}, true};
  const double T = 300.0;
  auto run = [&](double h) {
    WallReactionDiffusion rd(mesh, c);
    pb.setup(rd);
    ChemTransient tr;
    tr.y = ChemFields::basal(mesh.num_nodes());
    for (int a = 0; a < mesh.num_nodes(); ++a) {
      const Eigen::Vector2d y0 = pb.ex.value(mesh.nodes.col(a), 0.0);
      tr.y.u[a] = y0[0];
      tr.y.v[a] = y0[1];
    }
    rd.advance(tr, T, h);
    return tr;
  };
  // Time error against the same discretisation with an 8 times smaller step than the finest (its own
  // time error is 64 times smaller), in the discrete L2 sense on the nodes (lumped mass).
  WallReactionDiffusion mass_only(mesh, c);
  const Eigen::VectorXd& m = mass_only.lumped_mass();
  const std::vector<double> hs = {20.0, 10.0, 5.0, 2.5};
  const ChemTransient ref = run(hs.back() / 8);
  std::vector<double> err;
  for (double h : hs) {
    const ChemTransient tr = run(h);
    const Eigen::VectorXd du = tr.y.u - ref.y.u, dv = tr.y.v - ref.y.v;
    err.push_back(std::sqrt((m.array() * (du.array().square() + dv.array().square())).sum()));
  }
  const mms::L2 space = mms::l2_error(mesh, ref.y, pb.ex, T);
  std::cout << "MMS time: spatial L2 error at T (reference run) u " << space.err_u / space.norm_u << ", v "
            << space.err_v / space.norm_v << "\n";
  for (std::size_t k = 0; k < hs.size(); ++k) {
    std::cout << "  h = " << hs[k] << " s: time error " << err[k];
    if (k > 0) std::cout << ", order " << std::log2(err[k - 1] / err[k]);
    std::cout << "\n";
  }
  const double p_fine = std::log2(err[hs.size() - 2] / err.back());
  INFO("observed temporal order (finest pair) " << p_fine);
  CHECK(p_fine > 1.85);
  CHECK(p_fine < 2.2);
  CHECK(std::log2(err[0] / err[1]) > 1.7);
  // The reference run is the exact solution up to the spatial error of this mesh (level 1: 2.3 % for u
  // in the steady study above).
  CHECK(space.err_u / space.norm_u < 3e-2);
  CHECK(space.err_v / space.norm_v < 3e-2);
}

TEST_CASE("chemistry: spatially uniform exact solution (Eq. 22 ODE) - BDF2 time order 2 in the max norm",
          "[chemistry][mms]") {
  // Constants are in the null space of the diffusion matrix (any configuration) and the reactions are
  // nodal, so with uniform initial data and intima values equal to the ODE solution the exact solution
  // is uniform, with no spatial error: what is left is the time error of BDF2 on the ODE of Eq. 22a-b
  // (plus the O(h^2) jump between the exact intima values and the interior). The exact ODE solution is
  // integrated here with classical RK4 at a 1 ms step.
  const ChemistryConstants c = ChemistryConstants::from(Parameters{});
  auto rhs = [&c](const Eigen::Vector2d& y) {
    const double w = y[0] + y[1] + y[0] * y[1];
    return Eigen::Vector2d(-c.eta * y[0] - c.K * c.c_ros_b * w, -c.K * c.c_no_b * w);
  };
  const Eigen::Vector2d y0(0.4, -0.35);
  const double T = 300.0, dt = 1e-3;
  std::vector<Eigen::Vector2d> ode(static_cast<int>(T / dt + 0.5) + 1);
  ode[0] = y0;
  for (std::size_t k = 1; k < ode.size(); ++k) {
    const Eigen::Vector2d y = ode[k - 1];
    const Eigen::Vector2d k1 = rhs(y), k2 = rhs(y + 0.5 * dt * k1), k3 = rhs(y + 0.5 * dt * k2), k4 = rhs(y + dt * k3);
    ode[k] = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  auto exact = [&](double t) {  // linear interpolation of the 1 ms table (error ~1e-9 << time errors)
    const double x = t / dt;
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(x), ode.size() - 2);
    const double f = x - k;
    return Eigen::Vector2d((1 - f) * ode[k] + f * ode[k + 1]);
  };
  chem_test::AnnulusSpec s = spec(0);
  const Mesh mesh = chem_test::annulus(s);
  const mms::Deformation def;
  Eigen::Matrix2Xd x(2, mesh.num_nodes());
  for (int a = 0; a < mesh.num_nodes(); ++a) x.col(a) = def.x(mesh.nodes.col(a));
  std::vector<double> err;
  const std::vector<double> hs = {20.0, 10.0, 5.0, 2.5};
  for (double h : hs) {
    WallReactionDiffusion rd(mesh, c);
    rd.use_current_configuration(x);
    rd.set_dirichlet([&exact](int, double t) { return exact(t); });
    ChemTransient tr;
    tr.y.u = Eigen::VectorXd::Constant(mesh.num_nodes(), y0[0]);
    tr.y.v = Eigen::VectorXd::Constant(mesh.num_nodes(), y0[1]);
    rd.advance(tr, T, h);
    const Eigen::Vector2d ye = exact(T);
    err.push_back(std::max((tr.y.u.array() - ye[0]).abs().maxCoeff(), (tr.y.v.array() - ye[1]).abs().maxCoeff()));
  }
  for (std::size_t k = 0; k < hs.size(); ++k) {
    std::cout << "uniform ODE: h = " << hs[k] << " s, error " << err[k];
    if (k > 0) std::cout << ", order " << std::log2(err[k - 1] / err[k]);
    std::cout << "\n";
  }
  for (std::size_t k = 1; k < hs.size(); ++k) {
    const double p = std::log2(err[k - 1] / err[k]);
    INFO("h " << hs[k] << ": order " << p);
    CHECK(p > 1.8);
    CHECK(p < 2.3);
  }
}
