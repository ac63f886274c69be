#pragma once
// The local-model table: its grid, its per-point results and its HDF5 file format (schema in
// docs/tables.md). Shared by the offline builder (offline/tables) and the runtime interpolation
// (runtime/local/table_interpolator.h); plain HDF5 C API, readable with h5dump or h5py without vasotone.
//
// A table is a tensor grid over
//   variant v  = (pathology, tone regulation on/off)             (categorical)
//   p_mean     = cycle-mean segment pressure at which the chemistry's configuration is taken, Pa
//   N          = C_NO,e / C_NO^b, the endothelial NO ratio (Eq. 24a), increasing, non-uniform
// with the flat point index  i = (v * n_p + j_p) * n_N + j_N  (N fastest). Each point holds the steady
// chemistry (nodal C_NO, C_ROS), the element lambda_a, lambda_s, the pressure sweep (p_k, A_k), the
// Eq. 27 fit and its residual, media means and solver statistics.
//
// Files are written whole (write_table) under a temporary name and renamed by the caller; every
// dataset carries a `units` attribute ("1" for dimensionless).
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "common/local_state.h"
#include "common/parameters.h"
#include "common/surrogate.h"

namespace vasotone::table {

// Version of the file layout. Readers refuse other versions (InputError naming both).
inline constexpr int kSchemaVersion = 2;  // 2: /data_checksum required, sweep of SweepParams::pressure (graded)

// ---- parameters and their hash ---------------------------------------------------------------------
// Config sections that determine the local model at a given N (and p_mean, variant): geometry, media,
// adventitia, tone, chemistry, calcification, sweep. Not hashed: blood, heart, network, integration,
// coupling (global model only) and endothelium (it maps TAWSS to N through Eq. 24b/29 at runtime, so
// alpha_dys needs no axis). The axis-controlled keys calcification.enabled and tone.regulation are
// reset to false / true before hashing (the variant axis sets them per point).
const std::vector<std::string>& hashed_sections();
std::string hashed_canonical(const Parameters& p);   // the text that is hashed
std::string parameter_hash(const Parameters& p);     // FNV-1a 64 of hashed_canonical, 16 hex digits

// ---- integrity (common/table/table_checksum.cpp) ----------------------------------------------------------
// Every table writer (write_table: the builder, its checkpoints and merge) stores data_checksum(file) as the
// root string attribute /data_checksum; every read (read_table, read_point_field) and `tables info`
// recompute it and refuse a mismatch. The stored /parameter_hash is recomputed from /parameters/hashed.
inline constexpr const char* kChecksumAttribute = "data_checksum";
inline constexpr unsigned long long kMaxDatasetBytes = 1ULL << 30;  // larger datasets are refused (crafted files)
// THE place where a table without /data_checksum would be accepted: false since schema 2 (it is required).
bool accept_table_without_checksum();

// ---- grid -----------------------------------------------------------------------------------------
struct Variant {
  Pathology pathology = Pathology::Healthy;  // /grid/variant_pathology: "healthy" | "calcified"
  bool regulation = true;                    // tone.regulation
  std::string name() const;           // "healthy", "calcified", "calcified/no-regulation"
  bool operator==(const Variant& o) const { return pathology == o.pathology && regulation == o.regulation; }
};

// A grid's pathology name: InputError "grid: pathology must be "healthy" or "calcified", got "x"" otherwise.
Pathology grid_pathology(const std::string& name);

struct Grid {
  std::vector<double> no_ratio;       // N, strictly increasing, >= 0
  std::vector<double> mean_pressure;  // Pa, strictly increasing, > 0 (one entry: no p_mean dependence)
  std::vector<Variant> variants;      // distinct
  int num_points() const { return static_cast<int>(variants.size() * mean_pressure.size() * no_ratio.size()); }
  int index(int v, int jp, int jn) const {
    return (v * static_cast<int>(mean_pressure.size()) + jp) * static_cast<int>(no_ratio.size()) + jn;
  }
  int variant_of(int i) const { return i / static_cast<int>(mean_pressure.size() * no_ratio.size()); }
  int pressure_of(int i) const { return (i / static_cast<int>(no_ratio.size())) % static_cast<int>(mean_pressure.size()); }
  int no_of(int i) const { return i % static_cast<int>(no_ratio.size()); }
  void validate() const;              // InputError naming the axis
  std::string canonical() const;      // exact text of the axes (hashing, comparisons)
};

// Grid file (`vasotone tables build GRID.toml`), TOML, top-level keys:
//   no_ratio = [0.0, 0.5, 0.9, 1.0, ...]        # required, increasing
//   mean_pressure_mmHg = [70, 100, 130]          # required, increasing (mmHg, converted to Pa)
//   pathology = ["healthy", "calcified"]         # default ["healthy"]
//   regulation = [true, false]                   # default [true]; variants = pathology x regulation
//   variants = ["healthy", "calcified/no-regulation"]   # instead of pathology/regulation: an explicit list
//   set = ["sweep.max_pressure_mmHg=350", ...]   # parameter overrides applied before the CLI's --set
//   regulated_step_responses = false             # default true: skip the lag fits of the regulated variants
//                                                # (only the lag model uses them; `tables train` replaces it)
//   [training]                                   # `tables train` of this grid (docs/tables.md section 7.1)
//   chemistry_pressures_mmHg = [100, 200]        # p_mean nodes (nearest) with schedule snapshots; default all
//   mechanics_pressures_mmHg = [150]             # p_mean nodes (nearest) of the mechanics runs; default 100, 200
//   schedules = [0, 1, 2]                        # indices into the default training schedules; default all
// Unknown keys are errors.
struct TrainingGrid {
  std::vector<double> chemistry_pressures;  // Pa; empty: every p_mean node
  std::vector<double> mechanics_pressures;  // Pa; empty: the trainer's default
  std::vector<int> schedules;               // empty: every default schedule
};
struct GridFile {
  Grid grid;
  std::vector<std::string> overrides;
  bool regulated_step_responses = true;
  TrainingGrid training;
};
GridFile parse_grid_toml(const std::string& text, const std::string& origin);
GridFile read_grid_file(const std::string& path);

// ---- data -----------------------------------------------------------------------------------------
struct TableMesh {
  Eigen::Matrix2Xd nodes;                  // reference coordinates, m
  Eigen::Matrix4Xi elements;               // node indices, counter-clockwise
  std::vector<std::vector<int>> tissue;    // per variant, per element: 0 media, 1 adventitia, 2 calcified
  std::vector<int> intima_nodes;           // ordered around the lumen
  int n_circumferential = 0, n_radial = 0, n_radial_media = 0;
  int num_nodes() const { return static_cast<int>(nodes.cols()); }
  int num_elements() const { return static_cast<int>(elements.cols()); }
};

// Solver statistics of one point (deterministic counts only; /points/stats columns).
using PointStats = LocalSolverStats;
inline constexpr int kStatsColumns = 4;

// Slow-time transients from the table (docs/tables.md, runtime/local/table_interpolator.h): the NO response of
// the chemistry to a step in N is fitted, at two points per (variant, p_mean) line (the N nodes closest to
// 1 and to 1.2; older tables: one, at N ~ 1), by sums of first-order lags with these fixed rates (1/s) and
// non-negative weights that sum to 1: once for the media-mean NO, and once per radial row of media elements
// (the deep rows lag the ones at the intima). At runtime the lags filter N(t); the media means use
// N_eff = sum w_k x_k of the N ~ 1.2 fit (tone saturated: the chemistry's own response), and each media
// element takes the tabulated lambda_a at the N_eff of the N ~ 1 row fits interpolated at its depth: the
// transient lambda_a field, whose mean picks the tabulated steady state that stands in for the mechanics
// (docs/tables.md section 7).
inline constexpr int kTransientRates = 10;
inline constexpr int kMaxTransientRows = 32;  // radial media element rows with their own lag weights
const std::vector<double>& transient_rates();  // 1e-3 .. 10 1/s, log-spaced

// One grid point: the local steady state (common/local_state.h, what solve_local_steady returns; fields empty when read
// without fields) and, at the transient points, the step-response fit.
struct PointData : LocalSteadyState {
  bool has_transient = false;                // the step-response fit below was computed at this point
  double transient_weights[kTransientRates] = {};  // weights of transient_rates() (sum 1)
  double transient_rms = 0;                  // rms misfit of the normalised step response (1)
  int transient_rows = 0;                    // radial media rows fitted (<= kMaxTransientRows)
  double transient_row_weights[kMaxTransientRows][kTransientRates] = {};  // per row j (j = 0 at the intima)
};

// One (variant, p_mean node) line of the Eq. 27 coefficient grid the runtime interpolates (docs/tables.md,
// "Surrogate lines"). The constrained fit (c > 0) has a kink in N where b reaches 0 (the sigmoid's centre
// reaches p = 0; offline/tables/surrogate_grid.h): the line holds the FE nodes plus nodes refined from
// PCHIP-interpolated FE sweep areas (refit = 1), including a node exactly at each kink, and the runtime
// interpolates each side of a kink separately.
struct SurrogateLine {
  std::vector<double> no_ratio;              // increasing
  std::vector<Eq27::SlopeForm> coef;         // a (m^2), b (1), s = b/c (1/Pa), d (m^2)
  std::vector<std::uint8_t> refit;           // 0 = FE node (the full model's own fit), 1 = refined node
  std::vector<int> kinks;                    // node indices where b switches to its bound
};

struct TableData {
  int schema_version = kSchemaVersion;
  std::string vasotone_version;
  std::string build_time;             // UTC, ISO 8601
  std::string parameter_hash;         // parameter_hash(p) of the build
  std::string hashed_canonical;       // the hashed text
  std::string parameters_canonical;   // all sections (config units), reproduces the build
  std::string parameters_json;        // same as JSON
  std::string shard;                  // "" or "K/N" (a shard file of a sharded build)
  Grid grid;
  TableMesh mesh;
  int n_sweep = 0;                    // sweep points per grid point (n_p + 1)
  std::vector<PointData> points;      // grid.num_points()
  std::vector<std::uint8_t> done;     // 1 = point computed
  std::vector<SurrogateLine> lines;   // variant * n_p + jp; built when the table is complete
  std::vector<double> point_seconds;  // wall time per point (not reproducible; /build group)
  double build_seconds = 0;           // wall time of the whole build (not reproducible)
  int points_done() const;
  bool complete() const { return points_done() == grid.num_points(); }
};

// Write the whole table to `path` (overwrites). Throws InputError if the file cannot be created.
void write_table(const std::string& path, const TableData& t);
// Read a table. with_fields = false skips the nodal/element fields (the runtime needs the rest only).
// Throws InputError with the file name and what is wrong: not an HDF5 file / truncated, schema version,
// missing dataset or attribute, inconsistent sizes.
TableData read_table(const std::string& path, bool with_fields = true);
// One per-point field dataset ("/points/lambda_a", ...) as n_points x columns, row-major (InputError if
// missing or of another shape).
std::vector<double> read_point_field(const std::string& path, const std::string& name, int n_points, int columns);
// write_table to a fresh temporary beside path (common/atomic_file.h), then rename: a file under the final name
// is always whole, and a planted PATH.partial* file or symlink is never written through.
void write_table_atomic(const std::string& path, const TableData& t);

// The lines with the FE nodes only (kinks where the stored fit's b changes branch, no refinement): what a
// table has before offline::refine_surrogate_lines; also used by tests.
std::vector<SurrogateLine> coarse_surrogate_lines(const TableData& t, double b_bound = 1e-6);

// Joins tables (shards, or partial builds) of the same build into `out` (written atomically).
// InputError if they differ in parameter hash, grid, mesh or sweep size, or if a point present in two
// inputs differs. `finalize` runs on the joined table when it is complete (the surrogate lines).
TableData merge_tables(const std::string& out, const std::vector<std::string>& inputs,
                       const std::function<void(TableData&)>& finalize);

// UTC time, ISO 8601 ("2026-01-31T12:00:00Z").
std::string utc_now();

}  // namespace vasotone::table
