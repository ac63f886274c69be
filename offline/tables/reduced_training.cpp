#include "offline/tables/reduced_training.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "common/errors.h"
#include "common/stopwatch.h"
#include "common/units.h"
#include "common/worker_threads.h"
#include "offline/chemistry/wall_chemistry.h"
#include "offline/fe/cross_section_model.h"
#include "offline/local/chemistry_rom.h"
#include "offline/local/full_local_model.h"
#include "offline/mesh/mesh.h"
#include "offline/tables/builder.h"
#include "runtime/local/local_model.h"

namespace vasotone::offline {

double TrainingSchedule::at(double t) const {
  if (t <= points.front().first) return points.front().second;
  for (std::size_t k = 1; k < points.size(); ++k)
    if (t <= points[k].first) {
      const double f = (t - points[k - 1].first) / (points[k].first - points[k - 1].first);
      return points[k - 1].second + f * (points[k].second - points[k - 1].second);
    }
  return points.back().second;
}

double TrainingSchedule::last_change() const {
  for (std::size_t k = points.size() - 1; k > 0; --k)
    if (points[k].second != points[k - 1].second) return points[k].first;
  return 0.0;
}

std::vector<TrainingSchedule> default_training_schedules() {
  const double m = 60.0;  // the schedules below in (min, N)
  const std::vector<std::vector<std::pair<double, double>>> in = {
      {{0, 1}, {2, 1.75}, {6, 1.75}},       {{0, 1}, {2, 0.25}, {6, 0.25}},
      {{0, 1}, {6, 1.3}, {8, 1.3}},         {{0, 1}, {1, 1.1}, {3, 1.1}, {4, 0.95}, {7, 0.95}},
      {{0, 1}, {3, 1.05}, {5, 1.05}, {6, 1.2}, {8, 1.2}}, {{0, 1.2}, {2, 0.9}, {6, 0.9}},
      {{0, 0.8}, {4, 1.6}, {7, 1.6}},       {{0, 1}, {6, 2.5}, {8, 2.5}},
      {{0, 1.1}, {1, 1.0}, {2, 1.03}, {3, 1.0}, {5, 1.08}, {7, 1.08}}, {{0, 1.5}, {3, 1.0}, {5, 1.0}, {6, 1.3}, {8, 1.3}},
      {{0, 1}, {0.5, 0.6}, {1.5, 1.3}, {3, 1.0}, {5, 1.0}},  // fast reversals within the switching time
      {{0, 1}, {1, 1.6}, {1.5, 0.9}, {4, 0.9}},
      {{0, 1}, {0.5, 1.9}, {1.5, 0.35}, {3, 1.0}, {5, 1.0}},  // large fast reversals, both ways
      {{0, 1}, {0.5, 0.4}, {1.5, 1.8}, {3, 1.0}, {5, 1.0}},
      {{0, 1}, {0.75, 1.5}, {1.5, 0.6}, {2.5, 1.4}, {4, 0.9}, {6, 0.9}},
      {{0, 1}, {1, 2.0}, {2, 0.5}, {3.5, 1.2}, {5.5, 1.2}}};
  std::vector<TrainingSchedule> out;
  for (const auto& s : in) {
    TrainingSchedule t;
    for (const auto& [tm, N] : s) t.points.emplace_back(tm * m, N);
    out.push_back(t);
  }
  return out;
}

namespace {
using Clock = std::chrono::steady_clock;

struct ChemJob {  // one (variant, p_mean node)
  ChemistrySnapshots snaps;
  std::vector<Eigen::Matrix2Xd> config;  // per N node: the chemistry mesh's configuration at p_mean
  std::vector<ChemFields> steady;        // per N node
};
struct MechJob {  // one (variant, p_mean, schedule)
  std::vector<std::vector<double>> fields;
  std::vector<Eigen::VectorXd> areas;
};

void steady_at(WallChemistry& chem, double N) {
  chem.set_endothelium(endothelium_for_no_ratio(N));
  try {
    chem.solve_steady();  // warm: from the last state
  } catch (const SolverError&) {
    chem.reset_to_basal(0.0);
    chem.solve_steady();
  }
}

ChemJob chemistry_job(const Parameters& vp, double pm, const std::vector<double>& no_nodes,
                      const std::vector<TrainingSchedule>& S, double dt, double hold) {
  CrossSectionModel model(vp);
  WallChemistry chem(vp, model, pm);
  ChemJob J;
  for (const TrainingSchedule& s : S) {
    chem.reset_to_basal(0.0);
    steady_at(chem, s.at(0));
    J.snaps.add(chem.fields(), s.at(0));
    const double end = std::max(s.duration(), s.last_change() + hold);
    for (double t = 0; t < end - 1e-9; t += dt) {
      const ChemFields f = chem.fields();
      chem.set_fields(f, 0.0);
      chem.set_endothelium(linear_ramp(endothelium_for_no_ratio(s.at(t)), endothelium_for_no_ratio(s.at(t + dt)), 0.0, dt));
      chem.update_mechanics();
      int step = 0;  // every second chemistry step (20 s with the default 10-s steps): enough for the POD
      chem.advance(dt, [&](const WallChemistry& c) {
        if (++step % 2 == 0) J.snaps.add(c.fields(), s.at(t + c.time()));
      });
    }
  }
  chem.reset_to_basal(0.0);
  for (double N : no_nodes) {
    steady_at(chem, N);
    J.config.push_back(chem.chemistry_mesh().interpolate(model.current_nodes()));
    J.steady.push_back(chem.fields());
    J.snaps.add(chem.fields(), N);
  }
  return J;
}

MechJob mechanics_job(const Parameters& vp, Pathology path, double pm, const TrainingSchedule& s, double dt, double hold) {
  Parameters q = vp;
  q.coupling.full_model_threads = 1;
  q.surrogate.law = SurrogateLaw::Pchip;  // the law through the sweep points: the areas themselves
  auto full = make_full_local_model(q);
  MechJob J;
  ChemistryState st = full->steady_state({s.at(0), pm, path});
  const double end = std::min(s.duration(), s.last_change() + hold);
  for (double t = dt; t <= end + 1e-9; t += dt) {
    ChemistryState e;
    const LocalResponse r = full->advance(st, {s.at(t), pm, path}, dt, &e);
    Eigen::VectorXd a(q.sweep.steps + 1);
    for (int k = 0; k <= q.sweep.steps; ++k) a[k] = r.surrogate.area(q.sweep.pressure(k));
    J.fields.push_back(full->active_stretch(e));
    J.areas.push_back(a);
    st = e;
  }
  return J;
}

// Runs jobs on `threads` threads; a failure ends the queue, and run_on_threads rethrows it once all have stopped.
void run_jobs(std::vector<std::function<void()>>& jobs, int threads, const std::function<void(const std::string&)>& log) {
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex m;
  const auto t0 = Clock::now();
  auto worker = [&] {
    for (std::size_t k; (k = next++) < jobs.size();) {
      try {
        jobs[k]();
      } catch (...) {
        next = jobs.size();  // the other threads take no new job
        throw;
      }
      const std::size_t d = ++done;
      if (log) {
        const double el = seconds_since(t0);
        const std::string line = fmt::format("tables train: {}/{} training jobs, {:.0f} s, ETA {:.0f} s", d, jobs.size(),
                                             el, el / static_cast<double>(d) * static_cast<double>(jobs.size() - d));
        std::lock_guard<std::mutex> lock(m);
        log(line);
      }
    }
  };
  run_on_threads(
      std::max(1, threads), [&](int) { worker(); },
      [&](const std::string& line) {
        std::lock_guard<std::mutex> lock(m);
        if (log) log("tables train: " + line);
      });
}

int nearest_node(const std::vector<double>& axis, double x) {
  int best = 0;
  for (std::size_t k = 1; k < axis.size(); ++k)
    if (std::abs(axis[k] - x) < std::abs(axis[best] - x)) best = static_cast<int>(k);
  return best;
}
}  // namespace

namespace {
// What the jobs of one regulated variant produced.
struct VariantJobs {
  int variant = -1;
  std::vector<ChemJob> chem;  // per p_mean node
  std::vector<MechJob> mech;  // per (mechanics node, schedule)
};

// The reduced chemistry, its per-point diffusion and steady states, and the map of one variant.
ReducedVariant finish_variant(const Parameters& p, const table::Grid& g, const VariantJobs& J, const std::vector<double>& la,
                              const std::vector<double>& sa, int n_el, const ReducedTrainingOptions& o) {
  const int v = J.variant, nN = static_cast<int>(g.no_ratio.size()), nP = static_cast<int>(g.mean_pressure.size());
  const Parameters vp = variant_parameters(p, g.variants[static_cast<std::size_t>(v)]);
  CrossSectionModel model(vp);
  WallChemistry wc(vp, model, g.mean_pressure.front());
  ChemistrySnapshots pooled;
  for (const ChemJob& c : J.chem)
    for (std::size_t k = 0; k < c.snaps.size(); ++k) pooled.add({c.snaps.u[k], c.snaps.v[k]}, c.snaps.no_ratio[k]);
  PodOptions po;
  po.relative_singular_value = 0;
  po.max_modes = o.chemistry_modes;
  const ChemistryRom rom = build_chemistry_rom(wc, pooled, po);
  ReducedVariant rv;
  rv.variant = v;
  rv.basis = rom.basis;
  rv.Phi = rom.Phi;
  rv.Psi = rom.Psi;
  rv.mass = rom.mass;
  rv.lift = rom.g;
  const ReducedChemistry red(rv.basis);
  int unpolished = 0;
  for (int jp = 0; jp < nP; ++jp)
    for (int jn = 0; jn < nN; ++jn) {
      const double N = g.no_ratio[static_cast<std::size_t>(jn)];
      wc.solver().use_current_configuration(J.chem[static_cast<std::size_t>(jp)].config[static_cast<std::size_t>(jn)]);
      rv.diffusion.push_back(rom.diffusion(wc.solver()));
      ReducedChemistryState s = rom.project(J.chem[static_cast<std::size_t>(jp)].steady[static_cast<std::size_t>(jn)], N);
      ReducedChemistryState polished = s;
      try {  // the reduced model's own rest state next to the projection (the runtime polishes the same way)
        red.solve_steady(polished, N, rv.diffusion.back());
        s = polished;
      } catch (const SolverError&) {
        ++unpolished;
      }
      Eigen::VectorXd ab(s.a.size() + s.b.size());
      ab << s.a, s.b;
      rv.steady.push_back(ab);
    }
  // The map: training pairs plus the table's own steady points of this variant.
  std::vector<std::vector<double>> fields;
  std::vector<Eigen::VectorXd> areas;
  for (const MechJob& m : J.mech) {
    fields.insert(fields.end(), m.fields.begin(), m.fields.end());
    areas.insert(areas.end(), m.areas.begin(), m.areas.end());
    rv.training_steps += static_cast<int>(m.fields.size());
  }
  const int n_sweep = p.sweep.steps + 1;
  for (int jp = 0; jp < nP; ++jp)
    for (int jn = 0; jn < nN; ++jn) {
      const auto i = static_cast<std::size_t>(g.index(v, jp, jn));
      fields.emplace_back(la.begin() + static_cast<std::ptrdiff_t>(i * n_el), la.begin() + static_cast<std::ptrdiff_t>((i + 1) * n_el));
      areas.push_back(Eigen::Map<const Eigen::VectorXd>(sa.data() + i * static_cast<std::size_t>(n_sweep), n_sweep));
    }
  std::vector<int> media;
  rv.media_weight = Eigen::VectorXd::Zero(n_el);
  for (int e = 0; e < n_el; ++e)
    if (wc.mesh().tissue[e] == Tissue::Media) {
      media.push_back(e);
      rv.media_weight[e] = wc.mesh().element_area(e);
    }
  rv.media_weight /= rv.media_weight.sum();
  LambdaAreaFitOptions mo;
  mo.modes = o.map_modes;
  rv.map = fit_lambda_area_map(media, fields, areas, mo);
  if (o.log)
    o.log("tables train: " + g.variants[static_cast<std::size_t>(v)].name() + ": chemistry modes " +
          std::to_string(rv.basis.r_u()) + " + " + std::to_string(rv.basis.r_v()) + " from " + std::to_string(pooled.size()) +
          " snapshots, map " + std::to_string(rv.map.num_modes()) + " modes on " + std::to_string(rv.map.centers.rows()) +
          " distinct fields" +
          (unpolished ? "; " + std::to_string(unpolished) + " steady states kept as projected (Newton failed)" : ""));
  return rv;
}

// A job's solver failure names the job (its variant, p_mean and schedule): a failed `tables train` said only what
// failed, not where (the femoral preset's calcified wall, 2026-12-25).
std::function<void()> named_job(std::string name, std::function<void()> job) {
  return [name = std::move(name), job = std::move(job)] {
    try {
      job();
    } catch (const SolverError& e) {
      throw SolverError("training job " + name + ": " + e.what());
    }
  };
}

// The training jobs of every regulated variant: the chemistry jobs (the longest) first, then the mechanics, so that
// the last jobs to finish are short ones.
std::vector<std::function<void()>> training_jobs(const Parameters& p, const table::Grid& g, const std::vector<int>& mech_nodes,
                                                 const ReducedTrainingOptions& o, std::vector<VariantJobs>& out) {
  std::vector<std::function<void()>> jobs;
  std::vector<bool> with_schedules(g.mean_pressure.size(), o.chemistry_pressures_mmHg.empty());
  for (double pm : o.chemistry_pressures_mmHg)
    with_schedules[static_cast<std::size_t>(nearest_node(g.mean_pressure, pm * units::mmHg))] = true;
  static const std::vector<TrainingSchedule> kNone;
  for (bool schedules : {true, false})  // the nodes with schedules (long jobs) first
    for (VariantJobs& J : out) {
      const Parameters vp = variant_parameters(p, g.variants[static_cast<std::size_t>(J.variant)]);
      J.chem.resize(g.mean_pressure.size());
      for (std::size_t jp = 0; jp < g.mean_pressure.size(); ++jp) {
        if (with_schedules[jp] != schedules) continue;
        const std::vector<TrainingSchedule>& S = schedules ? o.schedules : kNone;
        const std::string name = fmt::format("{} (variant {}, chemistry at p_mean {:g} mmHg{})", jobs.size() + 1,
                                             g.variants[static_cast<std::size_t>(J.variant)].name(),
                                             g.mean_pressure[jp] / units::mmHg, schedules ? ", with schedules" : "");
        jobs.push_back(named_job(name, [&g, &o, &J, &S, vp, jp] {
          J.chem[jp] = chemistry_job(vp, g.mean_pressure[jp], g.no_ratio, S, o.chemistry_step, o.chemistry_hold);
        }));
      }
    }
  for (VariantJobs& J : out) {
    const Parameters vp = variant_parameters(p, g.variants[static_cast<std::size_t>(J.variant)]);
    const Pathology path = g.variants[static_cast<std::size_t>(J.variant)].pathology;
    J.mech.resize(mech_nodes.size() * o.schedules.size());
    for (std::size_t m = 0; m < mech_nodes.size(); ++m)
      for (std::size_t s = 0; s < o.schedules.size(); ++s) {
        const double pm = g.mean_pressure[static_cast<std::size_t>(mech_nodes[m])];
        const std::size_t k = m * o.schedules.size() + s;
        const std::string name = fmt::format("{} (variant {}, mechanics at p_mean {:g} mmHg, schedule {})", jobs.size() + 1,
                                             g.variants[static_cast<std::size_t>(J.variant)].name(), pm / units::mmHg, s);
        jobs.push_back(named_job(name, [&o, &J, vp, path, pm, k, s] {
          J.mech[k] = mechanics_job(vp, path, pm, o.schedules[s], o.mechanics_step, o.mechanics_hold);
        }));
      }
  }
  return jobs;
}
}  // namespace

std::vector<ReducedVariant> train_reduced(const Parameters& p, const std::string& table_path, const table::TableData& t,
                                          const ReducedTrainingOptions& o) {
  const table::Grid& g = t.grid;
  std::vector<VariantJobs> variants;
  for (std::size_t v = 0; v < g.variants.size(); ++v)
    if (g.variants[v].regulation && p.media.smc) variants.push_back({static_cast<int>(v), {}, {}});
  std::vector<int> mech_nodes;
  for (double pm : o.mechanics_pressures_mmHg) {
    const int jp = nearest_node(g.mean_pressure, pm * units::mmHg);
    if (std::find(mech_nodes.begin(), mech_nodes.end(), jp) == mech_nodes.end()) mech_nodes.push_back(jp);
  }
  std::vector<std::function<void()>> jobs = training_jobs(p, g, mech_nodes, o, variants);
  const auto t0 = Clock::now();
  run_jobs(jobs, o.threads, o.log);
  const int n_el = t.mesh.num_elements(), n_pts = g.num_points();
  const std::vector<double> la = table::read_point_field(table_path, "/points/lambda_a", n_pts, n_el);
  const std::vector<double> sa = table::read_point_field(table_path, "/points/sweep_area", n_pts, p.sweep.steps + 1);
  std::vector<ReducedVariant> out(variants.size());
  std::vector<std::function<void()>> finish;  // one per variant, on the same threads
  for (std::size_t r = 0; r < variants.size(); ++r)
    finish.push_back([&, r] { out[r] = finish_variant(p, g, variants[r], la, sa, n_el, o); });
  run_jobs(finish, o.threads, {});
  const double seconds = seconds_since(t0);
  for (ReducedVariant& r : out) r.training_seconds = seconds;
  return out;
}

}  // namespace vasotone::offline
