#pragma once
// The reduced transient model of a table (issue 14, docs/tables.md section 7.1): what `vasotone tables train`
// adds to a complete table as the optional group /reduced, and what the runtime's ReducedTransientModel reads.
// One entry per table variant with tone regulation (the walls whose lambda_a field moves): the POD-Galerkin
// chemistry (runtime/reduced/reduced_chemistry.h) with its modes on the chemistry mesh (to map a full-model state onto
// it), the reduced diffusion and the projected steady state at every grid point of the variant, and the
// lambda_a-field -> sweep-area map (runtime/reduced/reduced_mechanics.h).
//
// File layout (HDF5, SI, every dataset with "units"): /reduced attribute reduced_version = 1; per variant v a
// group /reduced/v<v> with attributes variant, r_u, r_v, map_modes and the datasets named below (row-major).
// A table without /reduced is still a valid table: its transients use the lag model (section 7).
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "common/table/table_io.h"
#include "runtime/reduced/reduced_chemistry.h"
#include "runtime/reduced/reduced_mechanics.h"

namespace vasotone {

inline constexpr int kReducedVersion = 1;

struct ReducedVariant {
  int variant = -1;                 // table variant index
  ReducedChemistryBasis basis;
  Eigen::MatrixXd Phi, Psi;         // chemistry nodes x r_u / r_v
  Eigen::VectorXd mass;             // lumped mass of the chemistry nodes, 0 on the intima (the projection)
  Eigen::VectorXd lift;             // 1 on the intima nodes
  std::vector<ReducedDiffusion> diffusion;  // per grid point of the variant: [jp * n_N + jn]
  std::vector<Eigen::VectorXd> steady;      // the same points' steady states projected, (a, b) stacked
  LambdaAreaMap map;                // areas at the table's sweep pressures
  Eigen::VectorXd media_weight;     // per mechanics element: area fraction of the healthy media (0 elsewhere)
  int training_steps = 0;           // full-model slow steps behind the map (for the record)
  double training_seconds = 0;      // wall time of the training (machine dependent)
};

// Writes `variants` as /reduced of the complete table at `path` (replacing an earlier /reduced), recomputes the
// data checksum and replaces the file atomically. IoError / InputError naming the file.
void write_reduced(const std::string& path, const std::vector<ReducedVariant>& variants);
// The same model with the leading r_u, r_v chemistry modes only (a Galerkin model of the smaller basis: POD modes
// are nested, so every reduced operator is the leading block of the larger one). r >= the stored count: unchanged.
ReducedVariant truncate_chemistry(const ReducedVariant& r, int r_u, int r_v);
// Reads /reduced (empty when absent). InputError naming the file and dataset when it is damaged.
std::vector<ReducedVariant> read_reduced(const std::string& path);

// The values of `reduced` checked for what they must be against the table they belong to (t: read_table(path), its
// points' media means): shapes against the grid and mesh; positive constants and masses; Phi, Psi orthonormal in the
// lumped-mass inner product and the map's modes orthonormal (to kReducedOrthonormalTolerance); media weights >= 0,
// exactly on the variant's healthy media (/mesh/tissue) and summing to 1; the map on the same elements; the map's
// training envelope as the training writes it (centres scaled to 1, the centre spacing recomputed, thresholds in
// range); variants regulated and in increasing order; the projected steady states' media-mean NO within
// kReducedSteadyTolerance of /points/no_media_mean (another variant's data, or its points in another order, fail).
// InputError "table PATH: /reduced/vK/DATASET: what" naming the file and dataset. Run once per read (table_cache.h).
inline constexpr double kReducedOrthonormalTolerance = 1e-6;
inline constexpr double kReducedSteadyTolerance = 0.02;  // relative
void validate_reduced(const table::TableData& t, const std::vector<ReducedVariant>& reduced, const std::string& path);
// Equal models (every dataset bit for bit but the wall time of the training): `tables merge` keeps one /reduced.
bool same_reduced(const std::vector<ReducedVariant>& a, const std::vector<ReducedVariant>& b);

}  // namespace vasotone
