#pragma once
// The offline table builder (issue 5): runs a point solver over every grid point of a table::Grid and
// writes the HDF5 table (common/table/table_io.h, docs/tables.md).
//
//  - Checkpoints: every finished point is appended to <out>.ckpt.<rank> (offline/tables/checkpoint.h);
//    the same command started again skips the points found there, so a killed build resumes and ends
//    with the same table. The table is written to <out>.partial and renamed to <out> only when all the
//    points of the build are done; then the checkpoints are removed.
//  - Shards: --shard K/N takes the points with index % N == K (job arrays); the shard file is marked
//    incomplete (attribute complete = 0, shard = "K/N") and table::merge_tables joins shards.
//  - Ranks: under MPI the points still to do are dealt round-robin to the ranks; rank 0 reports progress
//    and writes the file. The point solver must be deterministic and must not depend on which points were
//    solved before in the same process: then serial, resumed and parallel builds are bitwise equal.
#include <functional>
#include <string>
#include <vector>

#include "common/parameters.h"
#include "common/table/table_io.h"
#include "offline/tables/parallel.h"

namespace vasotone::offline {

struct PointSpec {
  int index = 0;            // flat point index
  int variant_index = 0;
  table::Variant variant;
  double no_ratio = 1.0;    // N
  double mean_pressure = 0; // Pa
  bool transient = false;   // also fit the step response (PointData::transient_weights): the N nodes
                            // closest to N = 1 and to N = 1.2 of each (variant, p_mean) line
};
// Solves one grid point with the parameters of its variant (variant_parameters). Throws SolverError
// when it cannot.
using PointSolver = std::function<table::PointData(const Parameters& variant_params, const PointSpec& point)>;

// The parameters of one variant: calcification.enabled = (pathology == "calcified"), tone.regulation.
Parameters variant_parameters(const Parameters& p, const table::Variant& v);

// The mesh block of a table (nodes, elements, tissue tags per variant) from p's geometry.
table::TableMesh table_mesh(const Parameters& p, const table::Grid& g);

struct BuildOptions {
  std::string out;                              // final table path
  int shard = 0, shards = 1;                    // this build takes index % shards == shard
  bool fresh = false;                           // discard existing checkpoints first
  std::function<void(const std::string&)> log;  // progress lines and notes (rank 0 only); empty: silent
  double progress_interval = 2.0;               // s between progress lines (0: after every point)
  bool regulated_step_responses = true;         // false: step responses of the unregulated variants only
};

struct BuildSummary {
  int total = 0;         // grid points
  int shard_points = 0;  // points of this build (shard)
  int resumed = 0;       // found in checkpoints
  int computed = 0;      // computed in this run, all ranks
  double seconds = 0;    // wall time of this run
  bool complete = false; // the written table holds every grid point
};

// Collective over comm. Throws SolverError (with the point) if a point fails on any rank, after the
// other points of the run are checkpointed; InputError for unusable options or files.
BuildSummary build_table(const Parameters& p, const table::Grid& g, const PointSolver& solve, const BuildOptions& o,
                         Communicator& comm);

// "K/N" -> (K, N), 0 <= K < N; InputError otherwise.
std::pair<int, int> parse_shard(const std::string& text);

}  // namespace vasotone::offline
