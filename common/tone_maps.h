#pragma once
// The closed-form maps of the chemo-mechano-biology: endothelial production and levels (Eq. 24, 29),
// NO -> active stretch (Eq. 25), active -> collagen inelastic stretch (Eq. 26), basal ROS (Eq. 28).
#include "common/parameters.h"

namespace vasotone {

// Eq. 24b with Eq. 29: endothelial NO production for a TAWSS tau, clamped at >= 0 (a production rate
// cannot be negative; the clamp only acts for tau far below tau_b). With endothelium.dysfunction =
// "total_production" alpha_dys scales the whole production instead of its shear term.
double endothelial_no_production(const Parameters& p, double tau, double tau_basal, double alpha_dys);
// Eq. 24a with P_ROS,e = P_ROS^b P_NO,e / P_NO^b: endothelial NO and ROS concentrations.
struct EndothelialLevels {
  double no;   // C_NO,e, mol/m^3
  double ros;  // C_ROS,e, mol/m^3
};
EndothelialLevels endothelial_levels(const Parameters& p, double production_no);
// C_NO,e / C_NO^b for a TAWSS tau (Eq. 24a-b, 29).
double endothelial_no_ratio(const Parameters& p, double tau, double tau_basal, double alpha_dys);

// Eq. 25a: active stretch for an NO concentration C_NO (mol/m^3).
double active_stretch(const Parameters& p, double c_no);
double active_stretch_derivative(const Parameters& p, double c_no);  // d lambda_a / d C_NO
// Eq. 26.
inline double collagen_inelastic_stretch(double xi_c, double lambda_a) { return 1.0 + xi_c * (lambda_a - 1.0); }

}  // namespace vasotone
