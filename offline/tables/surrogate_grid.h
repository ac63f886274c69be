#pragma once
// The Eq. 27 coefficient lines of a complete table (common/table/table_io.h SurrogateLine), refined offline
// from the FE data so the runtime's interpolation of the coefficients matches the full model.
//
// Why: the full model's fit (offline/sweep fit_surrogate, c > 0 enforced) is continuous in N but kinked
// where b reaches its bound (the sigmoid centre c = b/s reaches p = 0 as the wall relaxes; see
// docs/tables.md section 6, "the c > 0 kink"). Between FE nodes that straddle the kink the coefficients of the two
// nodes belong to different branches and a spline between them errs by several percent in A(p), although
// A(p) itself and the FE sweep areas vary smoothly with N (lambda_a does).
//
// What: per (variant, p_mean node) line, the FE sweep areas A_k(N) are interpolated in N (PCHIP, as the
// runtime does for smooth quantities), and fit_surrogate is applied to them at new N:
//   1. kinks: in every interval whose end nodes lie on different branches, bisection for the switch N*
//      (to 1e-7 relative in N); a node at N* splits the line's interpolation into one-sided pieces;
//   2. refinement: every interval whose midpoint prediction (coefficient PCHIP, A(p) at the sweep
//      pressures) differs from the refit there by more than `tolerance` gets that midpoint as a node,
//      repeated up to max_rounds.
// Deterministic (fixed order, no randomness): independent of the order or ranks of the build.
#include "common/table/table_io.h"

namespace vasotone::offline {

struct RefineOptions {
  double tolerance = 5e-4;  // max |A_pred / A_refit - 1| at interval midpoints
  int max_rounds = 8;       // halvings of the worst intervals
  double b_bound = 1e-6;    // b below this: the fit sits on the c > 0 boundary (fit_surrogate's bound is 1e-8)
  int kink_bisections = 16;  // N* to 2^-16 of the FE node spacing
};

struct RefineReport {
  int refits = 0;           // fits of interpolated areas
  int kinks = 0;
  int nodes_added = 0;
  double max_midpoint_error = 0;  // at the last round's midpoints (below tolerance unless max_rounds hit)
};

// Replaces t.lines (t must be complete).
RefineReport refine_surrogate_lines(table::TableData& t, const RefineOptions& o = {});
// One line (variant v, p_mean node jp) of a complete table; adds to *report.
table::SurrogateLine refine_surrogate_line(const table::TableData& t, int v, int jp, const RefineOptions& o,
                                           RefineReport* report);

}  // namespace vasotone::offline
