// Closed-form maps: Eq. 27 derivatives, Eq. 25 limits (25c), Eq. 28 and Eq. 24a steady states.
#include <catch2/catch.hpp>

#include <cmath>

#include "common/parameters.h"
#include "common/surrogate.h"
#include "common/tone_maps.h"

using namespace vasotone;

TEST_CASE("Eq. 27: first and second derivatives match central differences", "[surrogate]") {
  for (const Surrogate& s : {Surrogate::table4_basal(), Surrogate::from_paper_units(1.483, 2.696, 95.625, 0.306),
                            Surrogate::from_paper_units(3.463, 0.013, 0.748, -0.765)}) {
    for (double p_mmHg : {0.0, 40.0, 94.0, 180.0, 250.0}) {
      const double p = p_mmHg * units::mmHg, h = 1e-3 * units::mmHg;
      const double d1 = (s.area(p + h) - s.area(p - h)) / (2 * h);
      const double d2 = (s.darea_dp(p + h) - s.darea_dp(p - h)) / (2 * h);
      REQUIRE(s.darea_dp(p) == Approx(d1).epsilon(1e-7));
      REQUIRE(s.d2area_dp2(p) == Approx(d2).epsilon(1e-6).margin(1e-12 * std::fabs(s.darea_dp(p)) / units::mmHg));
    }
  }
}

TEST_CASE("Eq. 25: corrected coefficients and the three limits of Eq. 25c", "[tone]") {
  Parameters p;
  const auto d = p.derived();
  REQUIRE(d.a_lambda == Approx(0.69327).epsilon(1e-5));
  REQUIRE(d.b_lambda == Approx(0.10327).epsilon(1e-4));
  REQUIRE(d.c_lambda == Approx(0.29091).epsilon(1e-4));
  const double Cb = p.chemistry.no_basal_concentration;
  REQUIRE(active_stretch(p, Cb) == Approx(p.tone.lambda_basal).epsilon(1e-14));
  p.tone.k_lambda = 1e4;  // k -> infinity
  REQUIRE(active_stretch(p, 1e3 * Cb) == Approx(p.tone.lambda_max).epsilon(1e-12));
  REQUIRE(active_stretch(p, 0.0) == Approx(p.tone.lambda_min).epsilon(1e-12));
  // Derivative against a central difference at the default sensitivity.
  Parameters q;
  for (double ratio : {0.95, 1.0, 1.004, 1.02}) {
    const double c = ratio * Cb, h = 1e-6 * Cb;
    const double fd = (active_stretch(q, c + h) - active_stretch(q, c - h)) / (2 * h);
    REQUIRE(active_stretch_derivative(q, c) == Approx(fd).epsilon(1e-6));
  }
}

TEST_CASE("Eq. 28: the basal pair makes the homogeneous reactions of Eq. 22 vanish", "[chemistry]") {
  Parameters p;
  const auto d = p.derived();
  const auto& c = p.chemistry;
  REQUIRE(d.ros_basal_concentration / units::nM == Approx(1.9975).epsilon(1e-12));
  REQUIRE(d.ros_basal_production / units::nM_per_s == Approx(79.9).epsilon(1e-12));
  const double Cno = c.no_basal_concentration, Cros = d.ros_basal_concentration;
  const double r_no = -c.no_decay_rate * Cno - c.rns_rate * Cno * Cros + c.no_basal_production;
  const double r_ros = -c.rns_rate * Cno * Cros + d.ros_basal_production;
  REQUIRE(std::fabs(r_no) < 1e-12 * c.no_basal_production);
  REQUIRE(std::fabs(r_ros) < 1e-12 * d.ros_basal_production);
}

TEST_CASE("Eq. 24a: endothelial levels solve the intima steady state, ROS stays basal", "[chemistry]") {
  Parameters p;
  const auto d = p.derived();
  const auto& c = p.chemistry;
  const double tau_b = 1.74;
  for (double tau : {0.87, 1.74, 2.61, 4.0}) {
    const double P_no = endothelial_no_production(p, tau, tau_b, 0.0);
    const double P_ros = d.ros_basal_production * P_no / c.no_basal_production;
    const auto e = endothelial_levels(p, P_no);
    REQUIRE(std::fabs(-c.no_decay_rate * e.no - c.rns_rate * e.no * e.ros + P_no) < 1e-10 * P_no);
    REQUIRE(std::fabs(-c.rns_rate * e.no * e.ros + P_ros) < 1e-10 * P_ros);
    REQUIRE(e.ros == Approx(d.ros_basal_concentration).epsilon(1e-12));
  }
  REQUIRE(endothelial_no_ratio(p, tau_b, tau_b, 0.0) == Approx(1.0).epsilon(1e-12));  // 80 - 79.9: cancellation
  // Eq. 29: a fully dysfunctional endothelium does not respond.
  REQUIRE(endothelial_no_ratio(p, 3.0, tau_b, 1.0) == Approx(1.0).epsilon(1e-12));
  const double r_half = endothelial_no_ratio(p, 3.0, tau_b, 0.5) - 1, r_full = endothelial_no_ratio(p, 3.0, tau_b, 0.0) - 1;
  REQUIRE(r_half == Approx(0.5 * r_full).epsilon(1e-12));
}

TEST_CASE("Eq. 29: endothelium.dysfunction chooses where alpha_dys acts", "[chemistry]") {
  Parameters p;
  const double tau_b = 1.74, slope = p.derived().endothelial_slope, Pb = p.chemistry.no_basal_production;
  REQUIRE(p.endothelium.dysfunction == Dysfunction::ShearResponse);  // the default is the printed Eq. 29
  for (double tau : {1.0, 1.74, 3.0}) {
    for (double alpha : {0.0, 0.5, 0.9}) {
      // Default: only the shear term is reduced (the numbers of every run before the switch).
      REQUIRE(endothelial_no_production(p, tau, tau_b, alpha) == Approx(Pb + (1 - alpha) * slope * (tau - tau_b)));
      Parameters q = p;
      q.endothelium.dysfunction = Dysfunction::TotalProduction;
      // Alternative: the whole production is reduced, so N_e = (1 - alpha) N_e(healthy).
      REQUIRE(endothelial_no_production(q, tau, tau_b, alpha) == Approx((1 - alpha) * (Pb + slope * (tau - tau_b))));
      REQUIRE(endothelial_no_ratio(q, tau, tau_b, alpha) ==
              Approx((1 - alpha) * endothelial_no_ratio(p, tau, tau_b, 0.0)).epsilon(1e-9));
    }
  }
  // The two readings differ at the basal TAWSS unless the endothelium is sound.
  Parameters q = p;
  q.endothelium.dysfunction = Dysfunction::TotalProduction;
  REQUIRE(endothelial_no_ratio(q, tau_b, tau_b, 0.0) == Approx(1.0).epsilon(1e-12));
  REQUIRE(endothelial_no_ratio(q, tau_b, tau_b, 0.9) == Approx(0.1).epsilon(1e-9));
  REQUIRE(endothelial_no_ratio(p, tau_b, tau_b, 0.9) == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("Eq. 31b: heart.held_constant chooses the stroke volume at another heart rate", "[heart]") {
  Parameters p;
  REQUIRE(p.heart.held_constant == HeldConstant::StrokeVolume);  // the default: V_h held, the mean flow follows the rate
  const double V = p.heart.stroke_volume, f0 = p.heart.rate;
  REQUIRE(p.heart.stroke_volume_at(3 * f0) == V);
  p.heart.held_constant = HeldConstant::CardiacOutput;  // V_h f_h held at its value at rate_bpm
  REQUIRE(p.heart.stroke_volume_at(f0) == Approx(V).epsilon(1e-15));
  REQUIRE(p.heart.stroke_volume_at(3 * f0) == Approx(V / 3).epsilon(1e-15));
  REQUIRE(p.heart.stroke_volume_at(2 * f0) * 2 * f0 == Approx(V * f0).epsilon(1e-15));
}
