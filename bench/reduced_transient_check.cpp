// Development check (issue 14): the reduced transient model's two parts chained, on the DEFAULT mesh, against
// the full model on N schedules it was not trained on (healthy wall, p_mean = 100 mmHg, slow steps of 30 s):
//   chemistry: POD-Galerkin (runtime/reduced/reduced_chemistry.h), configuration interpolated between steady states
//              with the same lambda_a mean;
//   mechanics: lambda_a field -> sweep areas (runtime/reduced/reduced_mechanics.h).
// Prints the errors in A(p) over the sweep, A(0), the lambda_a mean and the media means, per schedule.
//   reduced_transient_check [NO_MODES] [MAP_MODES]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "common/config.h"
#include "common/tone_maps.h"
#include "common/units.h"
#include "offline/chemistry/wall_chemistry.h"
#include "offline/fe/cross_section_model.h"
#include "offline/local/chemistry_rom.h"
#include "offline/local/full_local_model.h"
#include "runtime/local/local_model.h"
#include "runtime/reduced/reduced_mechanics.h"

using namespace vasotone;
using namespace vasotone::offline;
using Points = std::vector<std::pair<double, double>>;

namespace {
double at(const Points& s, double t) {
  t /= 60.0;
  if (t <= s.front().first) return s.front().second;
  for (std::size_t k = 1; k < s.size(); ++k)
    if (t <= s[k].first) return s[k - 1].second + (t - s[k - 1].first) / (s[k].first - s[k - 1].first) * (s[k].second - s[k - 1].second);
  return s.back().second;
}
Eigen::VectorXd areas_of(const Parameters& p, const LocalResponse& r) {
  Eigen::VectorXd a(p.sweep.steps + 1);
  for (int k = 0; k <= p.sweep.steps; ++k) a[k] = r.surrogate.area(p.sweep.pressure(k));
  return a;
}
// A full-model state's chemistry fields: its data is u, v per node, then the lambda_a field (LocalModel::active_stretch).
ChemFields fields_of(const LocalModel& full, const ChemistryState& s) {
  const auto n = static_cast<Eigen::Index>((s.data.size() - full.active_stretch(s).size()) / 2);
  return {Eigen::Map<const Eigen::VectorXd>(s.data.data(), n), Eigen::Map<const Eigen::VectorXd>(s.data.data() + n, n)};
}
std::vector<double> lambda_field(const Parameters& p, const Mesh& m, const Eigen::VectorXd& no) {
  std::vector<double> la(m.num_elements(), 1.0);
  for (int e = 0; e < m.num_elements(); ++e)
    if (m.tissue[e] == Tissue::Media) la[e] = active_stretch(p, no[e] * p.chemistry.no_basal_concentration);
  return la;
}
double media_mean(const Mesh& m, const std::vector<double>& f) {
  double s = 0, a = 0;
  for (int e = 0; e < m.num_elements(); ++e)
    if (m.tissue[e] == Tissue::Media) {
      s += m.element_area(e) * f[e];
      a += m.element_area(e);
    }
  return s / a;
}

// The full model's slow steps on the training schedules: chemistry snapshots, lambda_a fields and sweep areas.
struct TrainingData {
  ChemistrySnapshots snaps;
  std::vector<std::vector<double>> fields;
  std::vector<Eigen::VectorXd> outputs;
};
TrainingData collect_training(LocalModel& full, const Parameters& p, double pm, double dt,
                              const std::vector<Points>& training) {
  TrainingData d;
  for (const Points& s : training) {
    ChemistryState st = full.steady_state({s.front().second, pm, Pathology::Healthy});
    d.snaps.add(fields_of(full, st), s.front().second);
    for (double t = dt; t <= s.back().first * 60 + 1e-9; t += dt) {
      ChemistryState e;
      const LocalResponse r = full.advance(st, {at(s, t), pm, Pathology::Healthy}, dt, &e);
      d.snaps.add(fields_of(full, e), at(s, t));
      d.fields.push_back(full.active_stretch(e));
      d.outputs.push_back(areas_of(p, r));
      st = e;
    }
    std::fprintf(stderr, "trained on a schedule: %zu pairs\n", d.fields.size());
  }
  return d;
}

// Reduced diffusion operators of the steady states on an N grid, by their lambda_a media mean (increasing).
struct DiffusionGrid {
  std::vector<double> la;
  std::vector<ReducedDiffusion> D;
  ReducedDiffusion at(double m) const {
    std::size_t k = 0;
    while (k + 2 < la.size() && la[k + 1] < m) ++k;
    const double w = std::clamp((m - la[k]) / (la[k + 1] - la[k]), 0.0, 1.0);
    return ReducedDiffusion::combine({&D[k], &D[k + 1]}, {1 - w, w});
  }
};
DiffusionGrid diffusion_grid(WallChemistry& chem, const ChemistryRom& rom) {
  DiffusionGrid g;
  for (double N : {0.0, 0.5, 0.7, 0.8, 0.85, 0.9, 0.925, 0.95, 0.9625, 0.975, 0.9875, 1.0, 1.0125, 1.025, 1.0375, 1.05,
                   1.0625, 1.075, 1.0875, 1.1, 1.15, 1.2, 1.3, 1.5, 2.0, 5.0}) {
    chem.reset_to_basal(0.0);
    chem.set_endothelium(endothelium_for_no_ratio(N));
    chem.solve_steady();
    const double la = chem.summary().media.lambda_a;
    if (!g.la.empty() && la <= g.la.back() + 1e-9) continue;
    g.la.push_back(la);
    g.D.push_back(rom.diffusion(chem.solver()));
  }
  return g;
}

// What the checks share: the full model, the mesh and the reduced parts.
struct Reduced {
  const Parameters& p;
  LocalModel& full;
  const Mesh& mesh;
  const ChemistryRom& rom;
  const ReducedChemistry& red;
  const LambdaAreaMap& map;
  const DiffusionGrid& grid;
  double pm, dt;
};

// One unseen schedule, reduced against full: prints the largest errors over its slow steps.
void check_schedule(const Reduced& R, const Points& s) {
  const Parameters& p = R.p;
  const Mesh& mesh = R.mesh;
  ChemistryState st = R.full.steady_state({s.front().second, R.pm, Pathology::Healthy});
  ReducedChemistryState rs = R.rom.project(fields_of(R.full, st), s.front().second);
  double e_area = 0, e_a0 = 0, e_la = 0, e_no = 0, e_ros = 0, e_la_only_map = 0;
  int outside = 0, n = 0;
  for (double t = R.dt; t <= s.back().first * 60 + 1e-9; t += R.dt) {
    const double N = at(s, t);
    ChemistryState e;
    const LocalResponse r = R.full.advance(st, {N, R.pm, Pathology::Healthy}, R.dt, &e);
    st = e;
    const double la_start = media_mean(mesh, lambda_field(p, mesh, R.red.element_no_ratio(rs)));
    R.red.advance(rs, N, R.dt, p.chemistry.time_step, R.grid.at(la_start));
    const std::vector<double> la = lambda_field(p, mesh, R.red.element_no_ratio(rs));
    const LambdaAreaMap::Answer a = R.map.evaluate(la);
    const Eigen::VectorXd ref = areas_of(p, r);
    e_area = std::max(e_area, (a.values.array() / ref.array() - 1).abs().maxCoeff());
    e_a0 = std::max(e_a0, std::abs(a.values[0] / ref[0] - 1));
    e_la_only_map = std::max(e_la_only_map, (R.map.evaluate(R.full.active_stretch(e)).values.array() / ref.array() - 1).abs().maxCoeff());
    e_la = std::max(e_la, std::abs(media_mean(mesh, la) - r.media.lambda_a));
    e_no = std::max(e_no, std::abs(R.red.media_no_ratio(rs) / r.media.no_ratio - 1));
    e_ros = std::max(e_ros, std::abs(R.red.media_ros_ratio(rs) / r.media.ros_ratio - 1));
    outside += a.inside ? 0 : 1;
    ++n;
  }
  std::printf("schedule");
  for (const auto& [tm, N] : s) std::printf(" %g:%g", tm, N);
  std::printf("\n  A(p) max %.2f %% (map on the full field %.2f %%), A(0) %.2f %%, lambda_a mean %.4f, media NO %.3f %%, "
              "ROS %.3f %%, outside the envelope %d of %d steps\n",
              100 * e_area, 100 * e_la_only_map, 100 * e_a0, e_la, 100 * e_no, 100 * e_ros, outside, n);
}

// Cost of one reduced slow step (60 s: chemistry in 10-s steps, lambda_a field, map), side by side with one
// full-model step of the same kind.
void time_one_step(const Reduced& R) {
  const Parameters& p = R.p;
  ReducedChemistryState rs = R.rom.project(fields_of(R.full, R.full.steady_state({1.0, R.pm, Pathology::Healthy})), 1.0);
  const ReducedDiffusion D = R.grid.at(p.tone.lambda_basal);
  const int reps = 200;
  const auto t0 = std::chrono::steady_clock::now();
  double sink = 0;
  for (int k = 0; k < reps; ++k) {
    ReducedChemistryState s = rs;
    R.red.advance(s, 1.1, 60.0, p.chemistry.time_step, D);
    sink += R.map.evaluate(lambda_field(p, R.mesh, R.red.element_no_ratio(s))).values[0];
  }
  const double reduced = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps;
  ChemistryState st = R.full.steady_state({1.0, R.pm, Pathology::Healthy});
  const auto t1 = std::chrono::steady_clock::now();
  R.full.advance(st, {1.1, R.pm, Pathology::Healthy}, 60.0, nullptr);
  const double fe = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  std::printf("one 60-s slow step N 1 -> 1.1: reduced %.3f ms, full %.3f s, ratio %.0f (checksum %.3g)\n", 1e3 * reduced, fe,
              fe / reduced, sink);
}

}  // namespace

int main(int argc, char** argv) {
  const int no_modes = argc > 1 ? std::atoi(argv[1]) : 15, map_modes = argc > 2 ? std::atoi(argv[2]) : 4;
  const Parameters p = load_parameters("", {"coupling.full_model_threads=1"});
  const double pm = 100 * units::mmHg, dt = 30.0;
  auto full = make_full_local_model(p);
  CrossSectionModel model(p);
  WallChemistry chem(p, model, pm);
  const Mesh& mesh = chem.mesh();
  std::vector<int> media;
  for (int e = 0; e < mesh.num_elements(); ++e)
    if (mesh.tissue[e] == Tissue::Media) media.push_back(e);
  const std::vector<Points> training = {
      {{0, 1}, {2, 1.75}, {6, 1.75}},           {{0, 1}, {2, 0.25}, {6, 0.25}},
      {{0, 1}, {6, 1.3}, {8, 1.3}},             {{0, 1}, {1, 1.1}, {3, 1.1}, {4, 0.95}, {7, 0.95}},
      {{0, 1}, {3, 1.05}, {5, 1.05}, {6, 1.2}, {8, 1.2}}, {{0, 1.2}, {2, 0.9}, {6, 0.9}},
      {{0, 0.8}, {4, 1.6}, {7, 1.6}},           {{0, 1}, {6, 2.5}, {8, 2.5}},
      {{0, 1.1}, {1, 1.0}, {2, 1.03}, {3, 1.0}, {5, 1.08}, {7, 1.08}}, {{0, 1.5}, {3, 1.0}, {5, 1.0}, {6, 1.3}, {8, 1.3}}};
  const std::vector<Points> unseen = {{{0, 1}, {1, 1.15}, {2.5, 0.9}, {4, 1.05}, {7, 1.05}},
                                      {{0, 1}, {4, 1.5}, {5, 1.5}, {7, 1.0}, {9, 1.0}},
                                      {{0, 1}, {0.5, 1.4}, {1.5, 0.7}, {3, 1.2}, {6, 1.2}},
                                      {{0, 1}, {2, 1.55}, {6, 1.55}}, {{0, 1}, {2, 0.45}, {6, 0.45}}};
  const TrainingData d = collect_training(*full, p, pm, dt, training);
  PodOptions po;
  po.max_modes = no_modes;
  po.relative_singular_value = 0;
  const ChemistryRom rom = build_chemistry_rom(chem, d.snaps, po);
  const ReducedChemistry red(rom.basis);
  LambdaAreaFitOptions mo;
  mo.modes = map_modes;
  const LambdaAreaMap map = fit_lambda_area_map(media, d.fields, d.outputs, mo);
  const DiffusionGrid grid = diffusion_grid(chem, rom);
  std::printf("default mesh, %zu training pairs, chemistry modes %d + %d, map modes %d\n", d.fields.size(),
              rom.basis.r_u(), rom.basis.r_v(), map.num_modes());
  const Reduced R{p, *full, mesh, rom, red, map, grid, pm, dt};
  for (const Points& s : unseen) check_schedule(R, s);
  time_one_step(R);
  return 0;
}
