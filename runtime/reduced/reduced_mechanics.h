#pragma once
// Reduced map from a lambda_a field of the wall to the lumen areas of its pressure sweep (issue 14): the
// FE sweep (offline/sweep/pressure_sweep.h) of a wall whose active stretch field is non-uniform and moving,
// as while the tone switches, without the FE at runtime.
//
//   field (lambda_a on the elements that carry SMC) -> POD coefficients xi = V' (field - mean), m modes
//   -> areas(xi) = sum_c w_c phi(|xi - xi_c| / L) + p0 + p' xi / L,  phi(r) = r^2 log r (thin-plate spline)
// fitted to training pairs (field, FE sweep areas) computed offline (smoothing s: (K + s I) w + P p = A,
// P' w = 0). Chosen by measurement against POD + linear regression and against the tabulated steady state
// with the same lambda_a mean (docs/tables.md section 7).
//
// Training envelope (the a-posteriori indicator): a field is inside when its distance to the POD subspace
// (max abs, lambda_a units) is at most `residual_factor` times the largest of the training fields', and the
// distance of xi to the nearest training centre at most `distance_factor` times the largest nearest-neighbour
// distance among the centres. Outside, the caller should use the full model.
#include <vector>

#include <Eigen/Dense>

namespace vasotone {

struct LambdaAreaMap {
  std::vector<int> elements;     // mechanics element indices of the field's entries
  Eigen::VectorXd mean;          // n_e
  Eigen::MatrixXd modes;         // n_e x m, orthonormal columns
  Eigen::MatrixXd centers;       // n_c x m (scaled by 1 / length_scale)
  Eigen::MatrixXd rbf_weights;   // n_c x n_out
  Eigen::MatrixXd poly_weights;  // (m + 1) x n_out
  double length_scale = 1;
  double max_training_residual = 0;  // largest distance of a training field to the POD subspace
  double max_center_spacing = 0;     // largest nearest-neighbour distance among the centres (scaled)
  double residual_factor = 2, distance_factor = 1.5;

  struct Answer {
    Eigen::VectorXd values;      // n_out (the sweep areas, m^2)
    double residual = 0;         // the field's distance to the POD subspace
    double center_distance = 0;  // scaled distance of xi to the nearest centre
    bool inside = true;          // within the training envelope
  };
  // `field` holds one lambda_a per MECHANICS element (only `elements` are read). InputError if too short.
  Answer evaluate(const std::vector<double>& field) const;
  int num_modes() const { return static_cast<int>(modes.cols()); }
};

struct LambdaAreaFitOptions {
  int modes = 4;            // POD modes of the lambda_a fields
  double smoothing = 1e-10; // RBF smoothing (relative to the kernel's scale)
  double duplicate_tolerance = 1e-9;  // training fields closer than this (max abs) count once
};
// Fits the map to training fields (one lambda_a per mechanics element each) and their outputs. InputError
// if there are fewer distinct fields than modes + 2.
LambdaAreaMap fit_lambda_area_map(const std::vector<int>& elements, const std::vector<std::vector<double>>& fields,
                                  const std::vector<Eigen::VectorXd>& outputs, const LambdaAreaFitOptions& o = {});

}  // namespace vasotone
