#include "common/parameters.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "common/errors.h"
#include "common/text.h"

namespace vasotone {

namespace {
constexpr double deg = units::pi / 180.0;
const std::string kT2 = "paper Table 2";
const std::string kT3 = "paper Table 3";
const std::string kAppA = "paper Appendix A";

}  // namespace

void BloodParams::describe(KeyList& k) {
  k.real("viscosity_mPa_s", viscosity, units::mPa_s, "dynamic blood viscosity mu_b (Eq. 1, 3)",
         "MODEL.md §2 (paper gives none)").positive();
  k.real("density_kg_per_m3", density, 1.0, "blood density rho_b (enters only as rho_b K_R = 8 pi mu_b)",
         "MODEL.md §2").positive();
}

void HeartParams::describe(KeyList& k) {
  // 10..600 bpm: below a human's slowest and up to a mouse's; 1e308 or 1e-300 failed as solver errors (probe
  // 2026-12-25, D11).
  k.real("rate_bpm", rate, units::bpm, "heart rate f_h (Eq. 31); 10..600 (a resting human 60, a mouse 600)", kT3)
      .range(10, 600);
  k.real("stroke_volume_mL", stroke_volume, units::mL,
         "stroke volume V_h, held constant when the rate changes (Eq. 31b)",
         "Table 3 cardiac output 5.6 L/min at 60 bpm (MODEL.md §1)").positive();
  k.text("waveform_csv", waveform_csv,
         "optional CSV file of one period of inflow (columns t_s, Q_mL_per_s); empty = Eq. 31 cosine pulse",
         "vasotone");
  k.choice("held_constant", held_constant,
         "what a heart-rate schedule holds: 'stroke_volume' V_h (Eq. 31b, Q_a = 4 f_h V_h: the mean flow follows the "
         "rate) or 'cardiac_output' V_h f_h at rate_bpm (the stroke volume falls as the rate rises)",
         "Eq. 31b / Table 3 (docs/results.md 0.2)");
}

void SegmentParams::describe(KeyList& k) {
  k.text("from", from, "upstream node name", "vasotone");
  k.text("to", to, "downstream node name", "vasotone");
  k.real("resistance_mmHg_s_per_mL", resistance, units::mmHg_s_per_mL, "constant resistance R_s (passive)", kT3)
      .non_negative();
  k.real("compliance_mL_per_mmHg", compliance, units::mL_per_mmHg, "constant compliance C_s (passive)", kT3)
      .non_negative();
  k.boolean("active", active, "A(p) from the local model (Eq. 1, 27) instead of constant R, C", "paper Sect. 2.4.2");
  k.real("length_cm", length, units::cm, "segment length l_s (active segments)", kT2).positive();
  k.choice("pathology", pathology, "local-model pathology of an active segment",
         "paper Sect. 2.4.1");
}

std::map<std::string, SegmentParams> NetworkParams::default_segments() {
  std::map<std::string, SegmentParams> m;
  SegmentParams up;
  up.name = "upstream";
  up.from = "heart";
  up.to = "active_inlet";
  up.resistance = 0.1 * units::mmHg_s_per_mL;
  up.compliance = 0.5 * units::mL_per_mmHg;
  SegmentParams act;
  act.name = "active";
  act.from = "active_inlet";
  act.to = "active_outlet";
  act.active = true;
  act.length = 0.30;
  SegmentParams down;
  down.name = "downstream";
  down.from = "active_outlet";
  down.to = "venous";
  down.resistance = 1.0 * units::mmHg_s_per_mL;
  down.compliance = 0.001 * units::mL_per_mmHg;
  m[up.name] = up;
  m[act.name] = act;
  m[down.name] = down;
  return m;
}

void NetworkParams::describe(KeyList& k) {
  k.text("inlet_node", inlet_node, "node that receives the heart inflow Q_h", "vasotone");
  k.text("outlet_node", outlet_node, "node held at the outlet pressure P_out", "vasotone");
  k.real("outlet_pressure_mmHg", outlet_pressure, units::mmHg, "outlet pressure P_out", "MODEL.md §2");
  k.text("file", file,
         "network in svZeroDSolver's JSON format instead of the [network.segments] network (path relative to the "
         "config file); [network.segments.NAME] then makes the file's vessel NAME active",
         "docs/network.md");
  k.choice("file_units", file_units,
           "units of the network file's numbers: 'mmHg-mL-s' (mmHg, mL/s, s: vasotone's), 'cgs' (dyn/cm^2, mL/s, s) or "
           "'SI' (Pa, m^3/s, s)",
           "docs/network.md");
}

double NetworkParams::file_pressure_unit() const {
  switch (file_units) {
    case NetworkFileUnits::MmHgMlS:
      return units::mmHg;
    case NetworkFileUnits::Cgs:
      return 0.1;  // 1 dyn/cm^2 = 0.1 Pa
    case NetworkFileUnits::Si:
      return 1.0;
  }
  return units::mmHg;
}

double NetworkParams::file_flow_unit() const { return file_units == NetworkFileUnits::Si ? 1.0 : units::mL_per_s; }

double NetworkParams::file_length_unit() const { return file_units == NetworkFileUnits::Si ? 1.0 : units::cm; }

void IntegrationParams::describe(KeyList& k) {
  k.choice("method", method,
         "fast-time integrator: SUNDIALS CVODE BDF, backward Euler (the paper's), fixed-step L-stable SDIRK3, or "
         "(network files only) fixed-step 3-stage Radau IIA of order 5",
         "vasotone / paper Sect. 2.4.2");
  k.integer("steps_per_beat", steps_per_beat, "backward Euler steps per heartbeat", "vasotone").range(10, 1e7);
  k.integer("sdirk_steps_per_beat", sdirk_steps_per_beat, "SDIRK3 steps per heartbeat (samples between steps from its cubic Hermite dense output)", "vasotone").range(4, 1e7);
  k.integer("radau_steps_per_beat", radau_steps_per_beat, "Radau IIA steps per heartbeat on a network file (rounded up to a multiple of samples_per_beat; the steps are also split at the kinks of the file's inflow)", "vasotone").range(10, 1e7);
  k.integer("samples_per_beat", samples_per_beat, "output and TAWSS quadrature samples per beat", "vasotone")
      .range(10, 1e7);
  k.real("relative_tolerance", relative_tolerance, 1.0, "CVODE relative tolerance", "vasotone").range(1e-14, 1e-2);
  k.real("absolute_tolerance_mmHg", absolute_tolerance, units::mmHg, "CVODE absolute tolerance on pressures",
         "vasotone").positive();
  // Lower bound: the round-off of the beat map (measured 4e-16 backward Euler, 1.1e-15 SDIRK3 on the default
  // network), with a margin for long beats of many steps; CVODE has its tolerance floors in validate().
  k.real("periodic_tolerance", periodic_tolerance, 1.0,
         "periodic steady state: max cycle-to-cycle change of node pressures, relative to the largest node pressure (floor 1 mmHg); >= 1e-12 (round-off of the beat map); with cvode not below relative_tolerance nor 1e-2 absolute_tolerance_mmHg",
         "MODEL.md §2").range(1e-12, 1e-1);
  k.choice("periodic_acceleration", periodic_acceleration,
         "start of each preliminary beat: Anderson mixing of earlier beats, or the previous beat's end (paper)",
         "vasotone");
  k.integer("max_beats", max_beats, "preliminary beats allowed before the periodic solve fails", "vasotone")
      .range(1, 1e6);
  k.integer("physical_beats", physical_beats, "n_h, beats averaged for TAWSS (Eq. 4)", "paper Sect. 2.4.2")
      .range(1, 1000);
}

void GeometryParams::describe(KeyList& k) {
  k.choice("shape", shape, "cross-section: Appendix A lobed or perfectly circular", kAppA);
  // Upper bound: no artery is wider (the aortic root's radius is about 15 mm); the FE mesh and the 0D law are
  // meaningless beyond it, and a typo of units (metres as mm) is caught.
  k.real("inner_radius_mm", inner_radius, units::mm, "unloaded mean internal radius R_{s,0}^i", kT2)
      .positive()
      .at_most(50);
  k.real("intima_media_thickness_mm", intima_media_thickness, units::mm, "unloaded mean intima-media thickness", kT2)
      .positive();
  k.real("adventitia_thickness_mm", adventitia_thickness, units::mm, "unloaded mean adventitia thickness", kT2)
      .positive();
  k.real("length_cm", length, units::cm, "vessel segment length l_s (default for active segments)", kT2).positive();
  k.real("axial_stretch", axial_stretch, 1.0, "axial pre-stretch lambda_z", kT2).positive();
  k.real("eta_I", eta_I, 1.0, "intima shape amplitude", kAppA).range(0, 0.99);
  k.real("eta_M", eta_M, 1.0, "media-adventitia shape amplitude", kAppA).range(0, 0.99);
  k.real("eta_A", eta_A, 1.0, "outer boundary shape amplitude", kAppA).range(0, 0.99);
  k.real("gamma_I", gamma_I, 1.0, "intima lobe number", kAppA).non_negative();
  k.real("gamma_M", gamma_M, 1.0, "media-adventitia lobe number", kAppA).non_negative();
  k.real("gamma_A", gamma_A, 1.0, "outer boundary lobe number", kAppA).non_negative();
  k.real("theta_I_deg", theta_I, deg, "intima phase", kAppA);
  k.real("theta_M_deg", theta_M, deg, "media-adventitia phase", kAppA);
  k.real("theta_A_deg", theta_A, deg, "outer boundary phase", kAppA);
  k.integer("mesh_circumferential", mesh_circumferential, "elements around the circumference", "vasotone (≈1500 elements, Sect. 2.4.1)")
      .range(8, 1e5);
  k.integer("mesh_radial_media", mesh_radial_media, "elements across the media", "vasotone").range(1, 1e4);
  k.integer("mesh_radial_adventitia", mesh_radial_adventitia, "elements across the adventitia", "vasotone")
      .range(1, 1e4);
  k.integer("mesh_refinement", mesh_refinement, "multiplies the three element counts (2 gives 4x elements)",
            "vasotone").range(1, 16);
}

void LayerParams::describe(KeyList& k) {
  k.real("elastin_shear_modulus_kPa", elastin_shear_modulus, units::kPa, "elastin shear modulus mu (Eq. 11)", kT2)
      .positive();
  k.real("collagen_k1_kPa", collagen_k1, units::kPa, "collagen k_1 (Eq. 11, corrected form)", kT2).non_negative();
  k.real("collagen_k2", collagen_k2, 1.0, "collagen k_2 (Eq. 11)", kT2).positive();
  k.real("collagen_angle_deg", collagen_angle, deg, "collagen helix angle from e_theta, families at +-angle", kT2)
      .range(0, 90);
  k.real("bulk_modulus_MPa", bulk_modulus, units::MPa, "bulk modulus kappa (Eq. 5, 18)", kT2).positive();
  k.real("smc_stiffness_kPa", smc_stiffness, units::kPa, "SMC stiffness C_smc (Eq. 16)", kT2).positive();
  k.real("smc_max_stress_kPa", smc_max_stress, units::kPa, "SMC maximum stress P_smc^max (Eq. 16)", kT2).positive();
  k.boolean("smc", smc, "layer carries smooth muscle (media: yes, adventitia: no)", "paper Eq. 5");
}

LayerParams Parameters::adventitia_defaults() {
  LayerParams a;
  a.smc = false;
  return a;
}

void MechanicsParams::describe(KeyList& k) {
  k.choice("elastin_energy", elastin_energy,
         "elastin energy: 'c10' W = mu (Ibar1 - 3) (the C10 convention of the paper's own Yeoh solid; reproduces "
         "Table 4) or 'half' W = mu/2 (Ibar1 - 3) (Eq. 11 as printed)",
         "docs/model.md (Table 4 reading)");
  k.choice("lumen_load", lumen_load,
         "lumen pressure on the 2-D section: 'unit_thickness' p per unit current length (reproduces Table 4; "
         "equivalent to every modulus x lambda_z) or 'current_thickness' p on a wall of current thickness lambda_z",
         "docs/model.md (Table 4 reading)");
}

void ToneParams::describe(KeyList& k) {
  k.real("lambda_min", lambda_min, 1.0, "minimum SMC active stretch lambda^{a,-}", "Table 2 (label typo, MODEL.md §1)")
      .positive();
  k.real("lambda_basal", lambda_basal, 1.0, "basal SMC active stretch lambda^{a,b}", kT2).positive();
  k.real("lambda_max", lambda_max, 1.0, "maximum SMC active stretch lambda^{a,+}", kT2).positive();
  // Upper bound 1e4, a hundred times Table 2's 100: Eq. 25a then switches the tone between lambda^{a,-} and
  // lambda^{a,+} within about 1e-4 of NO ratio 1, finer than any table's NO axis resolves; beyond it, a typo.
  k.real("k_lambda", k_lambda, 1.0, "NO-stretch sensitivity k_lambda (Eq. 25a)", kT2).positive().at_most(1e4);
  k.real("xi_c", xi_c, 1.0, "fraction of active stretch transferred to collagen (Eq. 26)", kT2).range(0, 1);
  k.boolean("regulation", regulation, "NO controls lambda_a (false: held at lambda_basal, Sect. 3.2.2)", "paper Sect. 3.2.2");
}

void ChemistryParams::describe(KeyList& k) {
  k.real("no_diffusivity_um2_per_s", no_diffusivity, units::um2_per_s, "NO diffusion constant D_NO", kT2).positive();
  k.real("ros_diffusivity_um2_per_s", ros_diffusivity, units::um2_per_s, "ROS diffusion constant D_ROS", kT2)
      .positive();
  k.real("no_decay_rate_per_s", no_decay_rate, 1.0, "NO first-order decay eta_NO", "Table 2 (unit corrected, MODEL.md §1)")
      .positive();
  k.real("no_basal_production_nM_per_s", no_basal_production, units::nM_per_s, "NO basal production P_NO^b", kT2)
      .positive();
  k.real("no_basal_concentration_nM", no_basal_concentration, units::nM, "NO basal concentration C_NO^b", kT2)
      .positive();
  k.real("rns_rate_per_nM_per_s", rns_rate, units::per_nM_per_s, "NO-ROS reaction constant K_RNS",
         "Table 2 (unit corrected, MODEL.md §1)").positive();
  k.choice("ros_basal", ros_basal,
         "C_ROS^b, P_ROS^b: 'derived' by Eq. 28 (default) or the 'printed' Table 2 pair (1.74 nM, 69.9 nM/s)",
         "MODEL.md §1");
  k.choice("diffusion_configuration", diffusion_configuration,
         "diffusion in the current (J C^-1, Eq. 22) or reference configuration", "MODEL.md §2");
  // Bounds: below 1 ms the substeps of a slow step (minutes) run into the millions (probe 2026-12-25, D1: 1e-8
  // overflowed the int substep count and ran one 30-s step), above an hour they are no transient.
  k.real("time_step_s", time_step, 1.0, "internal time step of slow-time chemistry transients", "vasotone")
      .range(1e-3, 3600);
  k.integer("intima_sublayers", intima_sublayers,
            "graded sub-layers the chemistry mesh puts into the first media element row (1 = none): the fast "
            "NO-ROS mode makes a ~4 um layer at the intima that the mechanics mesh does not resolve",
            "vasotone (docs/verification-chemistry.md)").range(1, 100);
  k.real("intima_sublayer_ratio", intima_sublayer_ratio, 1.0, "thickness growth ratio of those sub-layers from the intima",
         "vasotone").range(1, 10);
  k.real("lambda_tolerance", lambda_tolerance, 1.0,
         "chemistry <-> mechanics fixed point at the mean pressure: stop when the largest change of lambda_a is below this",
         "vasotone").positive();
  k.integer("max_coupling_iterations", max_coupling_iterations, "iterations allowed for that fixed point", "vasotone")
      .range(1, 10000);
}

void EndotheliumParams::describe(KeyList& k) {
  k.real("no_max_production_nM_per_s_per_Pa", no_max_production, units::nM_per_s_per_Pa,
         "R_NO^max (Eq. 24b)", "Table 2 (unit corrected, MODEL.md §1)").non_negative();
  k.real("oxygen_partial_pressure_mmHg", oxygen_partial_pressure, units::mmHg, "P_O2 (Eq. 24b)", kT2).positive();
  k.real("michaelis_menten_mmHg", michaelis_menten, units::mmHg, "K_m (Eq. 24b)", kT2).positive();
  k.real("alpha_dys", alpha_dys, 1.0, "endothelial dysfunction alpha_dys (Eq. 29)", "paper Sect. 2.4.1").range(0, 1);
  k.choice("dysfunction", dysfunction,
         "where alpha_dys acts: 'shear_response' P_NO,e = P_NO^b + (1 - alpha_dys) s (tau - tau_b) (Eq. 29 as printed) "
         "or 'total_production' P_NO,e = (1 - alpha_dys) (P_NO^b + s (tau - tau_b)) (reduced NO bioavailability; "
         "the dysfunctional endothelium is below basal NO at tau_b)",
         "paper Sect. 2.4.1 (docs/results.md 0.2)");
}

void CalcificationParams::describe(KeyList& k) {
  k.boolean("enabled", enabled, "calcified sector in the media", "paper Sect. 2.4.1");
  k.real("span_deg", span, deg, "angular span of the calcified sector", "MODEL.md §2 (one third)").range(0, 360)
      .positive();
  k.real("center_deg", center, deg, "centre angle of the sector", "MODEL.md §2");
  k.real("radial_start_fraction", radial_start, 1.0, "inner edge, fraction of media thickness from the intima",
         "MODEL.md §2").range(0, 1);
  k.real("radial_end_fraction", radial_end, 1.0, "outer edge, fraction of media thickness", "MODEL.md §2").range(0, 1);
  k.real("diffusivity_factor", diffusivity_factor, 1.0, "epsilon: diffusivity in the calcification is epsilon D",
         "MODEL.md §2").positive();
  k.real("yeoh_c1_kPa", yeoh_c1, units::kPa, "Yeoh c1", "Buckler et al. 2022 via paper Sect. 2.4.1");
  k.real("yeoh_c2_kPa", yeoh_c2, units::kPa, "Yeoh c2", "Buckler et al. 2022 via paper Sect. 2.4.1");
  k.real("yeoh_c3_kPa", yeoh_c3, units::kPa, "Yeoh c3", "Buckler et al. 2022 via paper Sect. 2.4.1");
}

void SweepParams::describe(KeyList& k) {
  k.real("max_pressure_mmHg", max_pressure, units::mmHg, "p_max of the pressure sweep", "paper Sect. 2.4.1")
      .positive();
  k.integer("steps", steps, "n_p load steps of the sweep", "paper Sect. 2.4.1").range(2, 10000);
  k.real("grading", grading, 1.0,
         "last sweep interval / first (geometric intervals, densest at low pressure; 1: equal steps as in the paper)",
         "vasotone (docs/model.md, pressure-area law)")
      .range(1, 1000);
}

double SweepParams::pressure(int k) const {
  if (grading == 1.0 || steps < 2) return max_pressure * k / steps;
  // h_j = h_0 r^j, r^(steps-1) = grading: p_k = p_max (r^k - 1) / (r^steps - 1)
  const double r = std::pow(grading, 1.0 / (steps - 1));
  if (k >= steps) return max_pressure;
  return max_pressure * (std::pow(r, k) - 1.0) / (std::pow(r, steps) - 1.0);
}

void SurrogateParams::describe(KeyList& k) {
  k.choice("law", law,
         "runtime lumen law A(p): 'pchip' the monotone C^1 interpolant of the FE sweep points, 'eq27' the paper's "
         "Eq. 27 fit (always fitted and reported)",
         "vasotone (docs/model.md, pressure-area law)");
  k.choice("out_of_range", out_of_range,
         "a segment's beat pressure outside its law's sweep range: 'error' stops the run naming segment, pressure "
         "and range; 'note' goes on extrapolating and records it (progress line, run --json notes, results.h5); "
         "--fallback error always stops",
         "vasotone");
}

void CouplingParams::describe(KeyList& k) {
  k.real("tolerance", tolerance, 1.0,
         "fixed-point tolerance on |C_{j+1}-C_j|/C_NO^b (Eq. 33; the paper's 1e-3, tightened with the secant update: "
         "docs/benchmarks.md)",
         "paper Sect. 2.4.3")
      .positive();
  k.integer("max_iterations", max_iterations, "fixed-point iterations allowed per slow step", "vasotone").range(1, 10000);
  k.real("slow_time_step_min", slow_time_step, units::minute, "slow-time step delta t_k", "MODEL.md §2").positive();
  k.integer("full_model_threads", full_model_threads,
            "threads of the full FE local model's pressure sweep (--full and the checks; 1: serial; same answers "
            "within the Newton tolerance)",
            "vasotone")
      .range(1, 64);
  k.real("table_transient_tolerance", table_transient_tolerance, 1.0,
         "table path: largest max-norm departure of the transient lambda_a field from the tabulated steady field "
         "with the same media mean that the table answers; beyond it the slow steps run on the full FE model until "
         "the state has settled (departure <= half of it and media-mean ROS within the same margin, or the field "
         "changing by <= a tenth of it per step; >= 1: never, the table's own lag model throughout; 0: every "
         "transient step of a regulated wall on the full model)",
         "vasotone (docs/tables.md section 7)")
      .non_negative();
  k.integer("reduced_chemistry_modes", reduced_chemistry_modes,
            "table path: POD modes per species of the reduced transient chemistry (the leading ones of the table's "
            "/reduced; 0: all of them)",
            "vasotone (docs/tables.md section 7.1)")
      .range(0, 1000);
  k.choice("fixed_point", fixed_point,
           "update of the TAWSS fixed point: 'aitken' (Aitken-Steffensen, Eq. 32: two evaluations an update) or "
           "'secant' (one evaluation an update, the slope dg/dtau carried from update to update and from slow step to "
           "slow step; Aitken where no usable slope is known); same stopping rule (Eq. 33)",
           "paper Sect. 2.4.3 / vasotone (docs/benchmarks.md)");
  k.choice("periodic_warm_start", periodic_warm_start,
           "start of each evaluation's periodic solve: 'step' the previous slow step's accepted orbit, 'evaluation' "
           "the latest evaluation's of the same slow step (fewer preliminary beats)",
           "vasotone (docs/benchmarks.md)");
  k.integer("iterate_physical_beats", iterate_physical_beats,
            "physical beats of the fixed point's iterates (only their TAWSS and p_mean are used); the accepted "
            "evaluation has integration.physical_beats; 0: integration.physical_beats for all",
            "vasotone (docs/benchmarks.md)")
      .range(0, 1000);
  k.real("reduced_chemistry_time_step_s", reduced_chemistry_time_step, 1.0,
         "table path: largest substep of the reduced transient chemistry (backward Euler, then BDF2); 0: "
         "chemistry.time_step_s (else at least 1 ms)",
         "vasotone (docs/benchmarks.md)")
      .range(0, 3600);
}

void ScenarioParams::describe(KeyList& k) {
  k.text("name", name, "study name (written into the outputs)", "vasotone");
  k.choice("mode", mode,
         "coupled: global-local fixed point each slow step; local: TAWSS prescribed (Sect. 3.1)", "paper Sect. 3");
  k.real("duration_min", duration, units::minute, "length of the slow-time run (0: the equilibrium at t = 0)",
         "paper Sect. 3").non_negative();
  k.real_list("heart_rate_times_min", heart_rate_times, units::minute, "times of the heart-rate schedule",
              "MODEL.md §2 (Fig. 10)").non_negative();
  k.real_list("heart_rate_bpm", heart_rate_values, units::bpm,
              "heart rate at those times (linear in between); 10..600 as heart.rate_bpm", "MODEL.md §2 (Fig. 10)")
      .range(10, 600);
  k.real_list("tawss_ratio_times_min", tawss_ratio_times, units::minute, "times of the prescribed TAWSS schedule",
              "paper Sect. 3.1").non_negative();
  k.real_list("tawss_ratio", tawss_ratio_values, 1.0, "prescribed TAWSS / tau_b at those times (local mode)",
              "paper Sect. 3.1").non_negative();
}

std::vector<std::pair<std::string, std::vector<KeySpec>>> describe_sections(Parameters& p) {
  std::vector<std::pair<std::string, std::vector<KeySpec>>> out;
  auto add = [&out](const std::string& name, auto& section) {
    KeyList k;
    section.describe(k);
    out.emplace_back(name, k.keys());
  };
  add("blood", p.blood);
  add("heart", p.heart);
  add("network", p.network);
  add("integration", p.integration);
  add("geometry", p.geometry);
  add("media", p.media);
  add("adventitia", p.adventitia);
  add("mechanics", p.mechanics);
  add("tone", p.tone);
  add("chemistry", p.chemistry);
  add("endothelium", p.endothelium);
  add("calcification", p.calcification);
  add("sweep", p.sweep);
  add("surrogate", p.surrogate);
  add("coupling", p.coupling);
  add("scenario", p.scenario);
  return out;
}

std::vector<KeySpec> describe_segment(SegmentParams& s) {
  KeyList k;
  s.describe(k);
  return k.keys();
}

DerivedParams Parameters::derived() const {
  DerivedParams d{};
  const auto& c = chemistry;
  switch (c.ros_basal) {
    case RosBasal::Printed:
      d.ros_basal_concentration = 1.74 * units::nM;
      d.ros_basal_production = 69.9 * units::nM_per_s;
      break;
    case RosBasal::Derived:
      d.ros_basal_concentration = (c.no_basal_production / c.no_basal_concentration - c.no_decay_rate) / c.rns_rate;
      d.ros_basal_production = c.rns_rate * d.ros_basal_concentration * c.no_basal_concentration;
      break;
  }
  const double lm = tone.lambda_min, lb = tone.lambda_basal, lp = tone.lambda_max;
  d.a_lambda = (lb * (lp - 3 * lm) + lm * (lp + lm)) / (2 * (lp - lb));  // docs/model.md §1 correction
  d.b_lambda = (lp - lm) * (lb - lm) / (2 * (lp - lb));
  d.c_lambda = (lb - lm) / (lp - lb);
  const auto& e = endothelium;
  d.endothelial_slope = e.no_max_production * e.oxygen_partial_pressure / (e.michaelis_menten + e.oxygen_partial_pressure);
  return d;
}

namespace {

constexpr double kMaxSlowSteps = 1e6;  // slow steps of one run (int counters, memory of the results)

// Names that become file names, HDF5 group names and CSV column prefixes: letters, digits, '_', '-' (and
// '.' inside, not first), at most 64 characters; segment names must not clash with the datasets beside them.
void check_name(const std::string& name, const std::string& key, bool segment) {
  const std::string shown = "\"" + name.substr(0, 64) + (name.size() > 64 ? "...\"" : "\"");
  if (name.empty() || name.size() > 64)
    throw InputError(key + ": " + shown + " must have 1 to 64 characters");
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || (c == '.' && !segment)))
      throw InputError(key + ": " + shown + " may only hold letters, digits, '_' and '-'" +
                       (segment ? "" : " and '.'") + " (it names files or HDF5 groups)");
  if (name[0] == '.' || name[0] == '-') throw InputError(key + ": " + shown + " must not start with '.' or '-'");
  if (segment)
    for (const char* reserved : {"t_min", "heart_rate_bpm", "iterations", "evaluations", "t_s"})
      if (name == reserved) throw InputError(key + ": " + shown + " is reserved (a dataset of the results file)");
}

// The slow-time grid: a whole number of steps (no trailing partial step), a bounded count; schedules that
// the mode uses.
void check_scenario(const Parameters& p) {
  const auto& sc = p.scenario;
  check_name(sc.name, "scenario.name", false);
  const double steps = sc.duration / p.coupling.slow_time_step;
  if (!std::isfinite(steps) || steps > kMaxSlowSteps)
    throw InputError("scenario.duration_min / coupling.slow_time_step_min = " + text::short_number(steps) +
                     " slow steps, more than " + text::short_number(kMaxSlowSteps) +
                     ": shorten the run or lengthen the step");
  if (std::fabs(steps - std::round(steps)) > 1e-9 * std::max(1.0, steps))
    throw InputError("scenario.duration_min (" + text::short_number(sc.duration / 60) +
                     ") is not a whole number of coupling.slow_time_step_min (" +
                     text::short_number(p.coupling.slow_time_step / 60) + "): the last step would be partial");
  if (sc.mode == ScenarioMode::Coupled && !sc.tawss_ratio_times.empty())
    throw InputError("scenario.tawss_ratio_times_min: a TAWSS schedule needs mode = \"local\" (a coupled run "
                     "computes the TAWSS from the network)");
}

}  // namespace

const std::vector<std::string>& local_model_sections() {
  static const std::vector<std::string> s = {"geometry",  "media",       "adventitia",    "mechanics", "tone",
                                             "chemistry", "endothelium", "calcification", "sweep"};
  return s;
}

bool is_local_model_section(const std::string& section) {
  for (const auto& s : local_model_sections())
    if (s == section) return true;
  return false;
}

namespace {
// The segments of a network read from a file (network.file): the file's vessels made active by name; their
// connections, R and C come from the file (the names are checked against the file when it is read).
void check_file_segments(const NetworkParams& net) {
  for (const auto& [name, s] : net.segments) {
    const std::string where = "network.segments." + name;
    check_name(name, "network.segments.NAME", true);
    const char* unused = !s.from.empty()       ? "from"
                         : !s.to.empty()       ? "to"
                         : s.resistance != 0.0 ? "resistance_mmHg_s_per_mL"
                         : s.compliance != 0.0 ? "compliance_mL_per_mmHg"
                                               : nullptr;
    if (unused)
      throw InputError(where + "." + unused +
                       ": not used with network.file (the file gives the vessel's connections, R "
                       "and C; a segment names an active vessel of the file: active, length_cm, pathology, local)");
    if (!s.active)
      throw InputError(where +
                       ".active: with network.file a segment names a vessel of the file to make active (set "
                       "active = true)");
  }
}
}  // namespace

namespace {
// Keys that were silently ignored or ran into undefined behaviour (probe 2026-12-25, D8 and D1).
void validate_segments_and_substeps(const Parameters& p) {
  for (const auto& [name, s] : p.network.segments)
    if (s.active && (s.resistance != 0 || s.compliance != 0))
      throw InputError("network.segments." + name + ": " +
                       (s.resistance != 0 ? "resistance_mmHg_s_per_mL" : "compliance_mL_per_mmHg") +
                       " has no effect on an active segment (its R and C come from its lumen law A(p)): remove it");
  const double h = p.coupling.reduced_chemistry_time_step;
  if (h > 0 && h < 1e-3)
    throw InputError("coupling.reduced_chemistry_time_step_s = " + text::short_number(h) +
                     ": 0 (chemistry.time_step_s) or at least 0.001 s (below it a slow step takes millions of substeps)");
}
}  // namespace

void validate(const Parameters& p) {
  if (!(p.tone.lambda_min < p.tone.lambda_basal && p.tone.lambda_basal < p.tone.lambda_max))
    throw InputError("tone: need lambda_min < lambda_basal < lambda_max, got " + std::to_string(p.tone.lambda_min) +
                     ", " + std::to_string(p.tone.lambda_basal) + ", " + std::to_string(p.tone.lambda_max));
  if (p.chemistry.no_basal_production / p.chemistry.no_basal_concentration <= p.chemistry.no_decay_rate)
    throw InputError(
        "chemistry: no_basal_production_nM_per_s / no_basal_concentration_nM must exceed no_decay_rate_per_s "
        "(else C_ROS^b of Eq. 28 is not positive)");
  auto check_schedule = [](const std::vector<double>& t, const std::vector<double>& v, const std::string& tk,
                           const std::string& vk) {
    if (t.size() != v.size())
      throw InputError("scenario." + tk + " and scenario." + vk + " must have the same length (" +
                       std::to_string(t.size()) + " vs " + std::to_string(v.size()) + ")");
    for (std::size_t i = 1; i < t.size(); ++i)
      if (!(t[i] > t[i - 1])) throw InputError("scenario." + tk + ": times must increase strictly");
  };
  check_schedule(p.scenario.heart_rate_times, p.scenario.heart_rate_values, "heart_rate_times_min", "heart_rate_bpm");
  check_schedule(p.scenario.tawss_ratio_times, p.scenario.tawss_ratio_values, "tawss_ratio_times_min", "tawss_ratio");
  // CVODE's beat map is only accurate to about its relative tolerance: a periodic tolerance below it makes the
  // cycle-to-cycle change stall at the integrator's noise (measured: rtol 1e-6 with periodic_tolerance 1e-7 never
  // converges, 1e-6 needs 38 beats instead of 5). The fixed-step integrators have a smooth beat map.
  validate_segments_and_substeps(p);
  const bool cvode = p.integration.method == IntegrationMethod::Cvode;
  if (cvode && p.integration.periodic_tolerance < p.integration.relative_tolerance)
    throw InputError("integration.periodic_tolerance (" + text::short_number(p.integration.periodic_tolerance) +
                     ") must not be below integration.relative_tolerance (" +
                     text::short_number(p.integration.relative_tolerance) +
                     ") with method \"cvode\": lower relative_tolerance too (10x below is the default ratio)");
  // CVODE's absolute tolerance sets a second floor: the beat map's noise is about 1e-2 absolute_tolerance_mmHg
  // relative to 1 mmHg (measured on the default network, docs/robustness.md: with 1e-6 mmHg the change
  // reaches 1e-8 and stalls above 1e-9 whatever relative_tolerance; with 1e-8 mmHg it reaches 1e-10).
  const double atol_floor = 1e-2 * p.integration.absolute_tolerance / units::mmHg;
  if (cvode && p.integration.periodic_tolerance < atol_floor * (1 - 1e-9))  // unit round-off
    throw InputError("integration.periodic_tolerance (" + text::short_number(p.integration.periodic_tolerance) +
                     ") cannot be reached by \"cvode\" with integration.absolute_tolerance_mmHg " +
                     text::short_number(p.integration.absolute_tolerance / units::mmHg) + ": the reachable range is " +
                     text::short_number(std::max(atol_floor, p.integration.relative_tolerance)) +
                     " .. 0.1 (>= relative_tolerance and >= 1e-2 absolute_tolerance_mmHg); lower "
                     "absolute_tolerance_mmHg too");
  check_scenario(p);
  if (p.calcification.radial_end <= p.calcification.radial_start)
    throw InputError("calcification: radial_end_fraction must be > radial_start_fraction");

  // Network topology: every segment named, nodes connected, compliance at every free node.
  const auto& net = p.network;
  if (net.file.empty() && p.integration.method == IntegrationMethod::RadauIIA)
    throw InputError("integration.method \"radau-iia\" runs only on a network file (network.file); the TOML "
                     "networks take cvode, backward-euler or sdirk3");
  if (!net.file.empty()) {
    if (!p.heart.waveform_csv.empty())
      throw InputError(
          "heart.waveform_csv: not used with network.file (the file's FLOW boundary conditions are the "
          "inflow)");
    check_file_segments(net);
    return;
  }
  if (net.segments.empty()) throw InputError("network: no segments");
  if (net.inlet_node == net.outlet_node) throw InputError("network: inlet_node and outlet_node must differ");
  std::set<std::string> starts, ends;
  for (const auto& [name, s] : net.segments) {
    const std::string where = "network.segments." + name;
    check_name(name, "network.segments.NAME", true);
    if (s.from.empty()) throw InputError(where + ".from: missing");
    if (s.to.empty()) throw InputError(where + ".to: missing");
    if (s.from == s.to) throw InputError(where + ": from and to are the same node '" + s.from + "'");
    if (s.from == net.outlet_node)
      throw InputError(where + ".from: segment starts at the outlet node '" + net.outlet_node + "'");
    if (s.to == net.inlet_node) throw InputError(where + ".to: segment flows back into the inlet node");
    if (!s.active) {
      if (!(s.resistance > 0)) throw InputError(where + ".resistance_mmHg_s_per_mL must be > 0 for a passive segment");
    }
    starts.insert(s.from);
    ends.insert(s.to);
  }
  if (!starts.count(net.inlet_node))
    throw InputError("network.inlet_node: no segment starts at '" + net.inlet_node + "'");
  if (!ends.count(net.outlet_node))
    throw InputError("network.outlet_node: no segment ends at '" + net.outlet_node + "'");
  for (const auto& [name, s] : net.segments) {
    if (s.to != net.outlet_node && !starts.count(s.to))
      throw InputError("network.segments." + name + ".to: node '" + s.to +
                       "' is a dead end (no segment leaves it and it is not the outlet node)");
    if (s.from != net.inlet_node && !ends.count(s.from))
      throw InputError("network.segments." + name + ".from: node '" + s.from +
                       "' receives no flow (no segment ends there and it is not the inlet node)");
  }
  // Each free node needs a positive total compliance (its ODE, Eq. 2).
  for (const auto& node : starts) {
    double c = 0;
    bool any_active = false;
    for (const auto& [name, s] : net.segments)
      if (s.from == node) {
        c += s.compliance;
        any_active = any_active || s.active;
      }
    if (!(c > 0) && !any_active)
      throw InputError("network: node '" + node + "' has zero compliance (give a segment starting there compliance_mL_per_mmHg > 0)");
  }
}

}  // namespace vasotone
