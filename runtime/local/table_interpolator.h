#pragma once
// Interpolation of a local-model table (common/table/table_io.h) for the runtime (runtime/local/local_model.h): the
// steady quantities and the transient lag weights (runtime/local/table_interpolator.cpp), the element lambda_a
// fields (runtime/local/table_lambda_fields.cpp). The table part of the composed local model, TableSteadyModel
// (runtime/local/local_model_table.h), holds one.
//
// What is interpolated, and how (docs/tables.md):
//   the Eq. 27 coefficients as a, b, s = b/c, d (A = a / (1 + exp(b - s p)) + d): near lambda_a = 1.3
//     the fit has b -> 0 and c -> 0 (Table 4: b = 0.013, c = 0.748 mmHg; vasotone's FE wall reaches the
//     bound b = 1e-8), so c alone is ill-conditioned while the slope s = b/c stays smooth. They come from
//     the table's surrogate lines (common/table/table_io.h SurrogateLine): per variant and p_mean node, the FE
//     nodes plus offline-refined nodes, split at the kink where the c > 0 constraint becomes active
//     (offline/tables/surrogate_grid.h); each side of a kink is interpolated separately;
//   on the FE grid: media means of C_NO/C_NO^b, C_ROS/C_ROS^b and lambda_a, unloaded radius
//     sqrt(A(0)/pi), fit rms;
//   in N: monotone piecewise-cubic Hermite (PCHIP, Fritsch-Butland slopes), C^1 (except at the fit's own
//         kink), no overshoot at the sharp lambda_a(N) transition around N = 1 (k_lambda = 100 in
//         Eq. 25a), so the Aitken-Steffensen iteration of the coupling sees no spurious kinks;
//   in p_mean: cubic Hermite with three-point (parabola) slopes, linear in the data, so the result stays
//         C^1 in N for every p_mean (two nodes: linear; one node: constant).
// A query is a bracket search in each axis and a few dozen flops per quantity (bench/table_query_bench).
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "common/pchip.h"
#include "common/table/table_io.h"
#include "runtime/local/local_model.h"

namespace vasotone {

class TableInterpolator {
 public:
  enum Quantity : int { A, B, S, D, NoMean, RosMean, LambdaMean, UnloadedRadius, FitRms, kQuantities };

  explicit TableInterpolator(const table::TableData& t);  // t may be read without fields

  int num_variants() const { return static_cast<int>(variants_.size()); }
  // Variant index for (pathology, regulation), -1 if not tabulated.
  int variant(Pathology pathology, bool regulation) const;
  const table::Variant& variant_info(int v) const { return variants_[v]; }
  const std::vector<double>& no_axis() const { return no_; }
  const std::vector<double>& pressure_axis() const { return pm_; }
  double max_sweep_pressure() const { return p_max_; }
  bool covers_no(double N) const { return N >= no_.front() && N <= no_.back(); }
  // One p_mean node means the table was built for one configuration: every p_mean is "covered".
  bool covers_pressure(double p) const { return pm_.size() == 1 || (p >= pm_.front() && p <= pm_.back()); }

  // All quantities at (v, p_mean, N), N and p_mean inside the axes (clamped otherwise).
  void evaluate(int v, double p_mean, double N, double out[kQuantities]) const;
  double evaluate(int v, double p_mean, double N, Quantity q) const;
  // The LocalResponse at (v, p_mean, N). pchip_law (surrogate.law = "pchip"): the response's lumen law is the PCHIP
  // in p of the sweep areas interpolated at (p_mean, N) (each sweep pressure's area PCHIP in N and three-point
  // Hermite in p_mean, as the other quantities; exact at the FE points); otherwise the Eq. 27 coefficients alone.
  LocalResponse response(int v, double p_mean, double N, bool pchip_law = false) const;
  const std::vector<double>& sweep_pressures() const { return sweep_p_; }
  // The sweep areas at (v, p_mean, N), m^2, one per sweep pressure (made non-decreasing in p).
  std::vector<double> sweep_areas(int v, double p_mean, double N) const;
  // N with media-mean NO ratio m (inverse of the monotone N -> m map, bisection on the interpolant),
  // clamped to the axis; used to map a state of another model onto the table.
  double no_ratio_for_media_mean(int v, double p_mean, double m) const;

  // Transient filter (common/table/table_io.h: kTransientRates lags): media-mean weights at p_mean (linear in
  // p_mean between the fitted lines), from each line's step-response point with the highest N (N ~ 1.2
  // in tables built since 2026-12-14, docs/tables.md section 7). false if the table has no fit for v.
  bool has_transient(int v) const { return !weights_[v].empty(); }
  std::array<double, table::kTransientRates> transient_weights(int v, double p_mean) const;

  // Transient lambda_a field (needs the tabulated element lambda_a: load_lambda_fields). Every healthy
  // media element takes lambda_a of the tabulated steady states at its own effective N_e = sum_k w_ek x_k
  // (PCHIP in N per element), w_e the row fits of the line's step-response point closest to N = 1,
  // interpolated at the element's depth below the lumen; their area-weighted mean is returned (linear
  // in p_mean between the bracketing nodes). With x_k = N for all k it is the steady mean at N.
  void load_lambda_fields(const table::TableData& t, const std::vector<double>& lambda_a);
  bool has_lambda_fields(int v) const { return v < static_cast<int>(fields_.size()) && !fields_[v].empty(); }
  double transient_lambda_mean(int v, double p_mean, const double* x) const;
  // The field itself on p_mean node jp: (element index, lambda_a) of every healthy media element, the values
  // whose area-weighted mean transient_lambda_mean takes (for diagnostics and output; empty if not loaded).
  std::vector<std::pair<int, double>> transient_lambda_field(int v, int jp, const double* x) const;
  // Whether every p_mean line of v has the per-element lags (tables with intima nodes in /mesh): what the
  // two functions below need.
  bool has_element_fields(int v) const;
  // The same field at any p_mean (linear between the bracketing nodes, as transient_lambda_mean) as one
  // value per mechanics element (n_elements of them; 1 where the table has no lambda_a: no SMC). With
  // every x_k = N it is the tabulated steady field at N. Empty without has_element_fields(v).
  std::vector<double> transient_lambda_elements(int v, double p_mean, const double* x, int n_elements) const;
  // Max-norm departure of a lambda_a field (one value per mechanics element, e.g. the above or the full
  // model's) from the tabulated steady field at p_mean with the same healthy-media mean (area-weighted, as
  // transient_lambda_mean); that steady state's N in *N_steady (N_fallback where lambda_a does not vary with
  // N: the departure is then from that constant field). 0 and N_fallback without has_element_fields(v).
  // InputError if lambda_a has fewer values than the table's elements.
  double departure_from_steady(int v, double p_mean, const std::vector<double>& lambda_a, double N_fallback,
                               double* N_steady) const;
  // N whose steady state has the same mean as a transient lambda_a field (bisection on the same
  // element-wise mean, so a steady state maps onto itself); N_fallback if lambda_a does not vary with N.
  double no_ratio_for_lambda_mean(int v, double p_mean, double lambda_mean, double N_fallback) const;

 private:
  // index of the interval [x_k, x_k+1] containing x (clamped)
  static int bracket(const std::vector<double>& x, double v);
  double value_in_n(int v, int q, int jp, int jn, double N) const;
  // Combine per-p-node values f(jp) (array of m) into out at p_mean (three-point cubic Hermite).
  template <int M, class F>
  void combine_in_p(double p_mean, const F& f, double* out) const;
  // Eq. 27 coefficients (a, b, s, d) of line (v, jp) at N.
  struct Line {
    std::vector<double> x;
    std::vector<Eq27::SlopeForm> y, d_left, d_right;  // slopes at node k for the interval ending / starting there
  };
  Eq27::SlopeForm line_value(const Line& L, double N) const;
  void coefficients(int v, double p_mean, double N, double out[4]) const;

  std::vector<table::Variant> variants_;
  std::vector<double> no_, pm_;
  double p_max_ = 0;
  std::vector<double> sweep_p_;  // the sweep pressures, Pa (the same at every point)
  // area_[v][(k * n_p + jp) * n_N + jn]: sweep area k at the grid point, area_slope_ its PCHIP slope in N
  std::vector<std::vector<double>> area_, area_slope_;
  // Weights of the p_mean nodes jp0 - 1 .. jp0 + 2 in the three-point Hermite combination (linear in the data).
  void p_weights(double p_mean, int& jp0, double w[4]) const;
  void load_sweep_areas(const table::TableData& t);
  // values_[v][(q * n_p + jp) * n_N + jn], slopes_ the PCHIP slopes in N of the same
  std::vector<std::vector<double>> values_, slopes_;
  // weights_[v][jp * K + k] (empty: none)
  std::vector<std::vector<double>> weights_;
  std::vector<std::vector<Line>> lines_;  // [v][jp]
  struct ElementField {                   // one (variant, p_mean node) line of healthy media elements
    std::vector<int> elem;                // mesh element index
    std::vector<int> row;                 // radial row of each element
    std::vector<double> weight;           // area / total area
    std::vector<double> y, d;             // lambda_a and its PCHIP slope in N: [element * n_N + jn]
    std::vector<double> row_w;            // [row * K + k]
    std::vector<double> depth;            // element centroid's distance below the lumen, m (reference)
    std::vector<double> elem_w;           // [element * K + k]: row fits interpolated at the element's depth
    int rows = 0;
  };
  std::vector<std::vector<ElementField>> fields_;  // [v][jp], empty: not loaded / no row fits
  double lambda_mean_at(const ElementField& F, const double* n_rows) const;
  double lambda_mean_elements(const ElementField& F, const double* x) const;
  double element_lambda(const ElementField& F, std::size_t q, const double* x) const;
};

// Exact update of one first-order lag x' = r (N(t) - x) over dt with N ramping linearly from n0 to n1.
double lag_update(double x, double r, double n0, double n1, double dt);

}  // namespace vasotone
