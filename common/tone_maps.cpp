#include "common/tone_maps.h"

#include <algorithm>
#include <cmath>

namespace vasotone {

double endothelial_no_production(const Parameters& p, double tau, double tau_basal, double alpha_dys) {
  const double slope = p.derived().endothelial_slope;
  const double basal = p.chemistry.no_basal_production;
  switch (p.endothelium.dysfunction) {
    case Dysfunction::TotalProduction: return std::max(0.0, (1.0 - alpha_dys) * (basal + slope * (tau - tau_basal)));
    case Dysfunction::ShearResponse: break;
  }
  return std::max(0.0, basal + (1.0 - alpha_dys) * slope * (tau - tau_basal));
}

EndothelialLevels endothelial_levels(const Parameters& p, double production_no) {
  const auto d = p.derived();
  const auto& c = p.chemistry;
  const double production_ros = d.ros_basal_production * production_no / c.no_basal_production;
  const double no = (production_no - production_ros) / c.no_decay_rate;
  // C_ROS,e = P_ROS,e eta / (K (P_NO,e - P_ROS,e)) = C_ROS^b whenever P_NO,e > 0 (Sect. 2.2.3).
  const double ros = production_no > 0 ? production_ros * c.no_decay_rate / (c.rns_rate * (production_no - production_ros))
                                       : d.ros_basal_concentration;
  return {no, ros};
}

double endothelial_no_ratio(const Parameters& p, double tau, double tau_basal, double alpha_dys) {
  return endothelial_levels(p, endothelial_no_production(p, tau, tau_basal, alpha_dys)).no /
         p.chemistry.no_basal_concentration;
}

double active_stretch(const Parameters& p, double c_no) {
  const auto d = p.derived();
  const double x = c_no / p.chemistry.no_basal_concentration - 1.0;
  return d.a_lambda + 2.0 * d.b_lambda * (1.0 / (d.c_lambda + std::exp(-p.tone.k_lambda * x)) - 0.5);
}

double active_stretch_derivative(const Parameters& p, double c_no) {
  const auto d = p.derived();
  const double x = c_no / p.chemistry.no_basal_concentration - 1.0;
  const double e = std::exp(-p.tone.k_lambda * x);
  if (!(e < 1e150)) return 0.0;  // deep in the lower plateau
  const double den = d.c_lambda + e;
  return 2.0 * d.b_lambda * e * p.tone.k_lambda / (den * den) / p.chemistry.no_basal_concentration;
}

}  // namespace vasotone
