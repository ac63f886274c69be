#pragma once
// Training of a table's reduced transient model (runtime/reduced/reduced_transient_data.h, docs/tables.md section 7.1),
// the stage `vasotone tables train` runs on a complete table.
//
// For every variant with tone regulation:
//   1. chemistry: at every p_mean node, the full chemistry (WallChemistry, deformation at each slow step's start
//      as the full LocalModel steps it) along the training schedules, a snapshot after every chemistry step; and
//      the steady state at every N node (its configuration and fields);
//   2. mechanics: at the nodes of `mechanics_pressures`, the full LocalModel along the same schedules: the
//      (lambda_a field, sweep areas) pair of every slow step, plus the table's own steady points;
//   3. the POD-Galerkin chemistry from the pooled snapshots (offline/local/chemistry_rom.h), its reduced
//      diffusion and projected steady state at every grid point, and the lambda_a -> area map.
// Jobs of 1 and 2 run on `threads` threads; every job builds its own models from the basal state, so the result
// does not depend on the number of threads.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "common/parameters.h"
#include "common/table/table_io.h"
#include "runtime/reduced/reduced_transient_data.h"

namespace vasotone::offline {

// N(t): piecewise linear through (t s, N) points, held after the last; starts from the steady state at N(0).
struct TrainingSchedule {
  std::vector<std::pair<double, double>> points;
  double at(double t) const;
  double duration() const { return points.back().first; }
  double last_change() const;  // time of the last point where N changes, s
};
// Ramps up and down across the tone switch, slow and fast, reversals within the switching time, starts away from
// basal (docs/tables.md section 7.1).
std::vector<TrainingSchedule> default_training_schedules();

struct ReducedTrainingOptions {
  int chemistry_modes = 30;              // per species (a run may use the leading ones only)
  int map_modes = 4;
  double mechanics_step = 30.0;          // s, slow steps of the mechanics training
  double chemistry_step = 60.0;          // s, slow steps of the chemistry training (snapshots every chemistry step)
  double mechanics_hold = 150.0;         // s after a schedule's last change: the mechanics runs end there (the
                                         // table's steady points stand for the settled fields)
  double chemistry_hold = 480.0;         // s after the last change: the chemistry runs at least this long (its
                                         // slow relaxation; the steady states stand for its end)
  std::vector<double> mechanics_pressures_mmHg = {100.0, 200.0};  // nearest p_mean nodes are used
  std::vector<double> chemistry_pressures_mmHg;  // nearest p_mean nodes run the schedules (the POD snapshots);
                                                 // the others only their steady states; empty: every node
  int threads = 2;
  std::vector<TrainingSchedule> schedules = default_training_schedules();
  std::function<void(const std::string&)> log;  // progress lines with ETA; empty: silent
};

// `t` read with its fields (read_table(path, true)); `p` its parameters (hash checked by the caller).
std::vector<ReducedVariant> train_reduced(const Parameters& p, const std::string& table_path, const table::TableData& t,
                                          const ReducedTrainingOptions& o);

}  // namespace vasotone::offline
