// The reduced lambda_a-field -> sweep-area map (runtime/reduced/reduced_mechanics.h) against FE sweeps of the full
// model's own transient fields (offline/local/full_local_model.h), coarse test mesh, healthy wall, p_mean =
// 100 mmHg, slow steps of 30 s. Trained on ten N schedules, checked on three it has not seen (up-down-up,
// up-then-back, a fast up-down) against the FE, and against the mapping onto the steady state with the same
// lambda_a mean (what the lag model of the table does, docs/tables.md section 7). Then the envelope
// indicator: quiet on the training fields, triggered by a field no schedule makes (contracted at the
// intima, relaxed outside: NO comes from the lumen, so this ordering never occurs).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#include "common/config.h"
#include "common/units.h"
#include "offline/local/full_local_model.h"
#include "offline/mesh/mesh.h"
#include "runtime/local/local_model.h"
#include "runtime/reduced/reduced_mechanics.h"

using namespace vasotone;

namespace {
struct Sample {
  std::vector<double> field;
  Eigen::VectorXd areas;
  double lambda_mean = 0;
};
using Points = std::vector<std::pair<double, double>>;  // (t min, N)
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
std::vector<Sample> run(const Parameters& p, LocalModel& full, const Points& s, double dt) {
  const double pm = 100 * units::mmHg;
  std::vector<Sample> out;
  ChemistryState st = full.steady_state({s.front().second, pm, Pathology::Healthy});
  for (double t = dt; t <= s.back().first * 60 + 1e-9; t += dt) {
    ChemistryState e;
    const LocalResponse r = full.advance(st, {at(s, t), pm, Pathology::Healthy}, dt, &e);
    out.push_back({full.active_stretch(e), areas_of(p, r), r.media.lambda_a});
    st = e;
  }
  return out;
}
}  // namespace

TEST_CASE("reduced mechanics: lambda_a field -> sweep areas on unseen transients, and its envelope") {
  const Parameters p = load_parameters("", {"geometry.mesh_circumferential=32", "geometry.mesh_radial_media=4",
                                            "geometry.mesh_radial_adventitia=2", "coupling.full_model_threads=1"});
  const offline::Mesh mesh = offline::build_mesh(p.geometry, p.calcification);
  std::vector<int> media;
  for (int e = 0; e < mesh.num_elements(); ++e)
    if (mesh.tissue[e] == offline::Tissue::Media) media.push_back(e);
  auto full = offline::make_full_local_model(p);
  const double dt = 30.0;
  const std::vector<Points> training = {
      {{0, 1}, {2, 1.75}, {6, 1.75}},           {{0, 1}, {2, 0.25}, {6, 0.25}},
      {{0, 1}, {6, 1.3}, {8, 1.3}},             {{0, 1}, {1, 1.1}, {3, 1.1}, {4, 0.95}, {7, 0.95}},
      {{0, 1}, {3, 1.05}, {5, 1.05}, {6, 1.2}, {8, 1.2}}, {{0, 1.2}, {2, 0.9}, {6, 0.9}},
      {{0, 0.8}, {4, 1.6}, {7, 1.6}},           {{0, 1}, {6, 2.5}, {8, 2.5}},
      {{0, 1.1}, {1, 1.0}, {2, 1.03}, {3, 1.0}, {5, 1.08}, {7, 1.08}}, {{0, 1.5}, {3, 1.0}, {5, 1.0}, {6, 1.3}, {8, 1.3}}};
  const std::vector<Points> unseen = {{{0, 1}, {1, 1.15}, {2.5, 0.9}, {4, 1.05}, {7, 1.05}},
                                      {{0, 1}, {4, 1.5}, {5, 1.5}, {7, 1.0}, {9, 1.0}},
                                      {{0, 1}, {0.5, 1.4}, {1.5, 0.7}, {3, 1.2}, {6, 1.2}}};
  std::vector<std::vector<double>> fields;
  std::vector<Eigen::VectorXd> outputs;
  for (const Points& s : training)
    for (const Sample& x : run(p, *full, s, dt)) {
      fields.push_back(x.field);
      outputs.push_back(x.areas);
    }
  // Steady states on an N grid: the mapping by lambda_a mean (linear between them).
  std::vector<double> st_mean;
  std::vector<Eigen::VectorXd> st_areas;
  for (double N : {0.0, 0.5, 0.8, 0.9, 0.95, 0.975, 1.0, 1.0125, 1.025, 1.0375, 1.05, 1.0625, 1.075, 1.1, 1.15, 1.2, 1.5, 2.5}) {
    const LocalResponse r = full->steady({N, 100 * units::mmHg, Pathology::Healthy});
    if (!st_mean.empty() && r.media.lambda_a <= st_mean.back() + 1e-9) continue;
    st_mean.push_back(r.media.lambda_a);
    st_areas.push_back(areas_of(p, r));
  }
  auto by_mean = [&](double m) {
    std::size_t k = 0;
    while (k + 2 < st_mean.size() && st_mean[k + 1] < m) ++k;
    const double w = std::clamp((m - st_mean[k]) / (st_mean[k + 1] - st_mean[k]), 0.0, 1.0);
    return ((1 - w) * st_areas[k] + w * st_areas[k + 1]).eval();
  };
  std::printf("reduced mechanics: %zu training pairs\n", fields.size());
  double worst[3] = {0, 0, 0}, worst_mean = 0;
  int flagged = 0, answered = 0;
  const int modes[3] = {2, 4, 6};
  std::vector<LambdaAreaMap> maps;
  for (int m : modes) {
    LambdaAreaFitOptions o;
    o.modes = m;
    maps.push_back(fit_lambda_area_map(media, fields, outputs, o));
  }
  for (const Points& s : unseen)
    for (const Sample& x : run(p, *full, s, dt)) {
      for (int k = 0; k < 3; ++k) {
        const LambdaAreaMap::Answer a = maps[k].evaluate(x.field);
        worst[k] = std::max(worst[k], (a.values.array() / x.areas.array() - 1).abs().maxCoeff());
        if (k == 1) {
          ++answered;
          flagged += a.inside ? 0 : 1;
        }
      }
      worst_mean = std::max(worst_mean, (by_mean(x.lambda_mean).array() / x.areas.array() - 1).abs().maxCoeff());
    }
  std::printf("  unseen schedules, max relative area error over the sweep: map with 2 / 4 / 6 modes %.2f / %.2f / %.2f %%,"
              " steady state with the same mean %.2f %%; envelope flagged %d of %d fields\n",
              100 * worst[0], 100 * worst[1], 100 * worst[2], 100 * worst_mean, flagged, answered);
  // Measured 2026-12-17 (coarse mesh): see the printout; the map must beat the mapping by lambda_a mean by far.
  CHECK(worst[1] < 0.3 * worst_mean);
  CHECK(worst[1] < 0.02);
  // The envelope: quiet on the training fields, triggered by a field no schedule makes.
  for (std::size_t k = 0; k < fields.size(); k += 7) CHECK(maps[1].evaluate(fields[k]).inside);
  std::vector<double> reversed = fields.front();
  {
    // lambda_a 0.59 (contracted) in the inner half of the media, 1.3 (relaxed) in the outer half, by radial row.
    const int rows = p.geometry.mesh_radial_media;
    for (int e : media) reversed[static_cast<std::size_t>(e)] = (mesh.element_j(e) < rows / 2) ? 0.59 : 1.3;
  }
  const LambdaAreaMap::Answer out = maps[1].evaluate(reversed);
  std::printf("  reversed field: residual %.3f (training max %.3f), centre distance %.3f (spacing max %.3f)\n", out.residual,
              maps[1].max_training_residual, out.center_distance, maps[1].max_center_spacing);
  CHECK_FALSE(out.inside);
}
