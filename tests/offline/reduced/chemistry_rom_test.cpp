// The POD-Galerkin reduced chemistry (runtime/reduced/reduced_chemistry.h, offline/local/chemistry_rom.h) against the
// full chemistry it was built from (offline/chemistry/wall_chemistry.h), on the coarse test mesh at p_mean =
// 100 mmHg, healthy wall with tone regulation. Trained on three N ramps (up across the tone switch, down,
// slow up); checked on a schedule it has not seen (up, down, up again within the switching time), stepped as
// the full LocalModel steps (the deformation at each slow step's start, BDF2 in 10-s steps), with
//   (a) the exact configuration of each step (the full model's): the error of the basis alone;
//   (b) the configuration interpolated between steady states with the same lambda_a mean (what the runtime
//       can know): the basis plus the geometry approximation.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "common/config.h"
#include "common/tone_maps.h"
#include "common/units.h"
#include "offline/chemistry/wall_chemistry.h"
#include "offline/fe/cross_section_model.h"
#include "offline/local/chemistry_rom.h"

using namespace vasotone;
using namespace vasotone::offline;

namespace {
Parameters coarse() {
  return load_parameters("", {"geometry.mesh_circumferential=32", "geometry.mesh_radial_media=4",
                              "geometry.mesh_radial_adventitia=2"});
}
using Schedule = std::function<double(double t)>;
Schedule piecewise(std::vector<std::pair<double, double>> pts) {  // (t min, N)
  return [pts](double t) {
    t /= 60.0;
    if (t <= pts.front().first) return pts.front().second;
    for (std::size_t k = 1; k < pts.size(); ++k)
      if (t <= pts[k].first)
        return pts[k - 1].second + (t - pts[k - 1].first) / (pts[k].first - pts[k - 1].first) * (pts[k].second - pts[k - 1].second);
    return pts.back().second;
  };
}

// lambda_a per mechanics element from element NO ratios (Eq. 25 on healthy media, 1 elsewhere).
std::vector<double> lambda_field(const Parameters& p, const Mesh& m, const Eigen::VectorXd& no) {
  std::vector<double> la(m.num_elements(), 1.0);
  for (int e = 0; e < m.num_elements(); ++e)
    if (m.tissue[e] == Tissue::Media) la[e] = active_stretch(p, no[e] * p.chemistry.no_basal_concentration);
  return la;
}
double mean_media(const Mesh& m, const std::vector<double>& f) {
  double s = 0, a = 0;
  for (int e = 0; e < m.num_elements(); ++e)
    if (m.tissue[e] == Tissue::Media) {
      s += m.element_area(e) * f[e];
      a += m.element_area(e);
    }
  return s / a;
}

// One slow step of the full model (offline/local/full_local_model.cpp): deformation from the start field at
// p_mean, N ramping linearly over dt; the observer sees every chemistry step.
void full_step(WallChemistry& chem, double n0, double n1, double dt, const WallChemistry::StepObserver& obs = {}) {
  const ChemFields f = chem.fields();
  chem.set_fields(f, 0.0);
  chem.set_endothelium(linear_ramp(endothelium_for_no_ratio(n0), endothelium_for_no_ratio(n1), 0.0, dt));
  chem.update_mechanics();
  chem.advance(dt, obs);
}

void train(WallChemistry& chem, const Schedule& N, double t_end, double dt, ChemistrySnapshots& snaps) {
  chem.reset_to_basal(0.0);
  chem.set_endothelium(endothelium_for_no_ratio(N(0)));
  chem.solve_steady();
  snaps.add(chem.fields(), N(0));
  for (double t = 0; t < t_end - 1e-9; t += dt) {
    double t_step = t;
    full_step(chem, N(t), N(t + dt), dt, [&](const WallChemistry& c) { snaps.add(c.fields(), N(t_step + c.time())); });
  }
}
}  // namespace

TEST_CASE("reduced chemistry: POD-Galerkin against the full chemistry on an unseen schedule") {
  const Parameters p = coarse();
  const double pm = 100 * units::mmHg, dt = 60.0, h = p.chemistry.time_step;
  CrossSectionModel model(p);
  WallChemistry chem(p, model, pm);
  const Mesh& mesh = chem.mesh();
  ChemistrySnapshots snaps;
  train(chem, piecewise({{0, 1}, {2, 1.75}, {6, 1.75}}), 360, dt, snaps);
  train(chem, piecewise({{0, 1}, {2, 0.25}, {6, 0.25}}), 360, dt, snaps);
  train(chem, piecewise({{0, 1}, {6, 1.3}, {8, 1.3}}), 480, dt, snaps);
  // The same test at three basis sizes: the basis error (exact configuration) must fall with the modes.
  struct Errors {
    double no[2], ros[2], la[2], la_mean[2];
  };
  std::vector<Errors> by_modes;
  for (int modes : {6, 15, 30}) {
  PodOptions po;
  po.relative_singular_value = 0;
  po.max_modes = modes;
  const ChemistryRom rom = build_chemistry_rom(chem, snaps, po);
  const ReducedChemistry red(rom.basis);
  std::printf("reduced chemistry: %zu snapshots, modes NO %d, ROS %d\n", snaps.size(), rom.basis.r_u(), rom.basis.r_v());

  // The tabulated configurations: steady states on an N grid (diffusion and lambda_a mean of each).
  std::vector<double> grid_la;
  std::vector<ReducedDiffusion> grid_D;
  double max_steady_no = 0;
  for (double N : {0.0, 0.25, 0.5, 0.7, 0.85, 0.9, 0.95, 0.975, 1.0, 1.025, 1.05, 1.075, 1.1, 1.15, 1.2, 1.3, 1.5, 2.0}) {
    chem.reset_to_basal(0.0);
    chem.set_endothelium(endothelium_for_no_ratio(N));
    chem.solve_steady();
    grid_la.push_back(chem.summary().media.lambda_a);
    grid_D.push_back(rom.diffusion(chem.solver()));
    // The reduced steady state in the full steady configuration equals the full steady state's media NO.
    ReducedChemistryState s = rom.project(chem.fields(), N);
    red.solve_steady(s, N, grid_D.back());
    max_steady_no = std::max(max_steady_no, std::abs(red.media_no_ratio(s) / chem.summary().media.no_ratio - 1));
  }
  std::printf("  steady media NO, reduced vs full, max rel %.2e\n", max_steady_no);
  CHECK(max_steady_no < 5e-3);  // 2.2e-3 with 6 modes, 1.5e-4 with 30
  auto interpolated_D = [&](double la_mean) {  // linear in lambda_a mean between the bracketing steady states
    std::size_t k = 0;
    while (k + 2 < grid_la.size() && grid_la[k + 1] < la_mean) ++k;
    double w = (la_mean - grid_la[k]) / std::max(1e-12, grid_la[k + 1] - grid_la[k]);
    w = std::clamp(w, 0.0, 1.0);
    return ReducedDiffusion::combine({&grid_D[k], &grid_D[k + 1]}, {1 - w, w});
  };

  // The unseen schedule, full and reduced side by side.
  const Schedule N = piecewise({{0, 1}, {1, 1.15}, {2.5, 0.9}, {4, 1.05}, {8, 1.05}});
  chem.reset_to_basal(0.0);
  chem.set_endothelium(endothelium_for_no_ratio(1.0));
  chem.solve_steady();
  ReducedChemistryState exact = rom.project(chem.fields(), 1.0), interp = exact;
  double err_no[2] = {0, 0}, err_ros[2] = {0, 0}, err_la[2] = {0, 0}, err_la_mean[2] = {0, 0};
  for (double t = 0; t < 480 - 1e-9; t += dt) {
    const double n0 = N(t), n1 = N(t + dt);
    const double la_start = mean_media(mesh, lambda_field(p, mesh, red.element_no_ratio(interp)));
    full_step(chem, n0, n1, dt);  // sets the exact configuration of this step first
    // (the configuration is the one of the step's start: take it before the chemistry moved on)
    red.advance(exact, n1, dt, h, rom.diffusion(chem.solver()));
    red.advance(interp, n1, dt, h, interpolated_D(la_start));
    const WallSummary full = chem.summary();
    const std::vector<double> la_full = chem.element_lambda_a();
    int k = 0;
    for (const ReducedChemistryState* s : {&exact, &interp}) {
      const std::vector<double> la = lambda_field(p, mesh, red.element_no_ratio(*s));
      double d = 0;
      for (int e = 0; e < mesh.num_elements(); ++e) d = std::max(d, std::abs(la[e] - la_full[e]));
      err_la[k] = std::max(err_la[k], d);
      err_la_mean[k] = std::max(err_la_mean[k], std::abs(mean_media(mesh, la) - full.media.lambda_a));
      err_no[k] = std::max(err_no[k], std::abs(red.media_no_ratio(*s) / full.media.no_ratio - 1));
      err_ros[k] = std::max(err_ros[k], std::abs(red.media_ros_ratio(*s) / full.media.ros_ratio - 1));
      ++k;
    }
    std::printf("  t %4.1f min N %.3f  lambda_a mean full %.4f, reduced exact-config %.4f / interpolated %.4f\n",
                (t + dt) / 60, n1, full.media.lambda_a,
                mean_media(mesh, lambda_field(p, mesh, red.element_no_ratio(exact))),
                mean_media(mesh, lambda_field(p, mesh, red.element_no_ratio(interp))));
  }
  for (int k = 0; k < 2; ++k)
    std::printf("  %s: media NO %.3f %%, ROS %.3f %%, lambda_a max %.4f, lambda_a mean %.4f\n",
                k ? "interpolated configuration" : "exact configuration", 100 * err_no[k], 100 * err_ros[k], err_la[k],
                err_la_mean[k]);
  by_modes.push_back({{err_no[0], err_no[1]}, {err_ros[0], err_ros[1]}, {err_la[0], err_la[1]}, {err_la_mean[0], err_la_mean[1]}});
  }
  // Measured 2026-12-17 (6 / 15 / 30 modes per species), exact configuration: lambda_a max 0.033 / 0.007 /
  // 0.003, media NO 0.05 / 0.002 / 0.000 %; interpolated: lambda_a max 0.033 / 0.011 / 0.010 (the geometry
  // approximation's floor), media NO 0.05 / 0.014 / 0.016 %. Bounds with a margin:
  CHECK(by_modes[2].la[0] < 0.5 * by_modes[0].la[0]);
  CHECK(by_modes[1].la[0] < 0.5 * by_modes[0].la[0]);
  for (const Errors& e : by_modes) {
    CHECK(e.no[0] < 1e-3);
    CHECK(e.no[1] < 1e-3);
    CHECK(e.ros[1] < 1e-3);
  }
  CHECK(by_modes[2].la[0] < 0.006);
  CHECK(by_modes[1].la[1] < 0.02);
  CHECK(by_modes[1].la_mean[1] < 0.003);
}
