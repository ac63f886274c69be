#pragma once
// The model's parameters: one struct per config section, SI values inside, defaults from the paper
// (Tables 2-3) with the corrections of docs/model.md. Each struct lists its config keys in
// describe(): the key name carries the unit the config uses, and the registry converts to SI once (the key
// types and their operations: common/schema.h).
// docs/parameters.md is generated from these descriptions (`vasotone params --markdown`).
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "common/choices.h"
#include "common/schema.h"
#include "common/units.h"

namespace vasotone {

struct BloodParams {
  double viscosity = 4.0 * units::mPa_s;  // mu_b, dynamic (docs/model.md §1, §2)
  double density = 1060.0;                // rho_b; enters only via rho_b K_R = 8 pi mu_b
  void describe(KeyList& k);
};

struct HeartParams {
  double rate = 60.0 * units::bpm;                       // f_h (Table 3)
  double stroke_volume = 5.6 * units::L / 60.0;          // V_h = 5.6 L/min at 60 bpm (docs/model.md §1)
  std::string waveform_csv;                              // optional periodic inflow Q(t) from a CSV file
  // What a heart-rate schedule holds (Eq. 31b): "stroke_volume" (default, Q_a = 4 f_h V_h: the mean flow
  // follows the rate) | "cardiac_output" (V_h f_h held at its value at rate_bpm: the stroke volume falls).
  HeldConstant held_constant = HeldConstant::StrokeVolume;
  // Stroke volume at heart rate f (Hz) under held_constant.
  double stroke_volume_at(double f) const {
    switch (held_constant) {
      case HeldConstant::StrokeVolume: return stroke_volume;
      case HeldConstant::CardiacOutput: return stroke_volume * rate / f;
    }
    return stroke_volume;
  }
  void describe(KeyList& k);
};

// One vessel segment of the 0D network (Eq. 1-2): compliance at its upstream node, then resistance.
struct SegmentParams {
  std::string name;
  std::string from;  // upstream node
  std::string to;    // downstream node
  double resistance = 0.0;   // Pa s/m^3 (passive segments)
  double compliance = 0.0;   // m^3/Pa (passive segments)
  bool active = false;       // A(p) from the local model (Eq. 27 surrogate or tables)
  double length = 0.30;      // l_s, m (active segments)
  // length_cm was given (config or --set). On a network file an active vessel without it takes the file's own
  // vessel_length (runtime/global/file_network.h), and the canonical text and JSON leave the key out.
  bool length_given = false;
  Pathology pathology = Pathology::Healthy;  // "healthy" | "calcified" (active segments)
  // The segment's own artery (active segments; docs/arteries.md): a TOML file of local-model sections
  // (local_model_sections()) applied over the run's parameters, then the inline overrides
  // [network.segments.NAME.SECTION] as "section.key=value" (config units), in order. Both empty: the run's
  // parameters. Not KeyList keys: written to the canonical text and JSON only when set (common/config.cpp).
  std::string local;
  std::vector<std::string> local_overrides;
  void describe(KeyList& k);
};

struct NetworkParams {
  std::string inlet_node = "heart";
  std::string outlet_node = "venous";
  double outlet_pressure = 0.0;  // P_out (docs/model.md §2)
  // A network in svZeroDSolver's format instead of the segments' TOML network (docs/network.md "Studies on a
  // network file"): the file's path (relative to the config file that names it), the units of its numbers; the
  // segments then name the file's vessels that are active (active, length_cm, pathology, local only).
  std::string file;
  NetworkFileUnits file_units = NetworkFileUnits::MmHgMlS;
  // Pa per file pressure unit and m^3/s per file flow unit (time is in s in every choice).
  double file_pressure_unit() const;
  double file_flow_unit() const;
  double file_length_unit() const;  // m per file length unit (vessel_length): cm unless SI (1 mL = 1 cm^3)
  std::map<std::string, SegmentParams> segments = default_segments();
  static std::map<std::string, SegmentParams> default_segments();  // Table 3 / Sect. 2.4.2
  void describe(KeyList& k);   // scalar keys only; segments are [network.segments.NAME] tables
};

struct IntegrationParams {
  IntegrationMethod method = IntegrationMethod::Cvode;  // "cvode" (SUNDIALS BDF) | "backward-euler" (paper) | "sdirk3"
                                                        // | "radau-iia" (network files only)
  int steps_per_beat = 2000;              // backward Euler steps per heartbeat
  int sdirk_steps_per_beat = 100;         // SDIRK3 steps per heartbeat
  int radau_steps_per_beat = 100;         // Radau IIA steps per heartbeat on a network file (plus the inputs' kinks)
  int samples_per_beat = 100;             // output/quadrature samples per beat (both methods)
  double relative_tolerance = 1e-6;       // CVODE
  double absolute_tolerance = 1e-6 * units::mmHg;  // CVODE, on pressures
  double periodic_tolerance = 1e-5;       // max cycle-to-cycle change of node pressures / max node pressure
  PeriodicAcceleration periodic_acceleration = PeriodicAcceleration::Anderson;  // "anderson" | "none" (plain
                                                                               // beat-after-beat, the paper's)
  int max_beats = 200;                    // preliminary beats allowed before giving up
  int physical_beats = 3;                 // n_h (Sect. 2.4.2)
  void describe(KeyList& k);
};

struct GeometryParams {
  SectionShape shape = SectionShape::Lobed;         // "lobed" (Appendix A) | "circular"
  double inner_radius = 5.55 * units::mm;           // R_{s,0}^i
  double intima_media_thickness = 0.8 * units::mm;  // Delta^IM
  double adventitia_thickness = 0.4 * units::mm;    // Delta^A
  double length = 30.0 * units::cm;                 // l_s of the active segment
  double axial_stretch = 1.3;                       // lambda_z
  double eta_I = 0.25, eta_M = 0.25, eta_A = 0.25;  // Appendix A
  double gamma_I = 4, gamma_M = 3, gamma_A = 3;
  double theta_I = 0.0, theta_M = units::pi / 3, theta_A = units::pi / 6;  // rad
  int mesh_circumferential = 96;       // elements around
  int mesh_radial_media = 10;          // elements across the media
  int mesh_radial_adventitia = 6;      // elements across the adventitia
  int mesh_refinement = 1;             // multiplies all three counts (2 = 4x elements)
  void describe(KeyList& k);
};

// Passive ECM of one layer (Eq. 11) plus the bulk modulus; SMC constants used in the media only.
struct LayerParams {
  double elastin_shear_modulus = 10.0 * units::kPa;  // mu
  double collagen_k1 = 10.0 * units::kPa;            // k_{1,j}
  double collagen_k2 = 2.5;                          // k_{2,j}
  double collagen_angle = units::pi / 4;             // phi_{c,j} = +-45 deg from e_theta
  double bulk_modulus = 100.0 * units::MPa;          // kappa
  double smc_stiffness = 100.0 * units::kPa;         // C_smc (media)
  double smc_max_stress = 35.0 * units::kPa;         // P_smc^max (media)
  bool smc = true;                                   // SMC present (media true, adventitia false)
  void describe(KeyList& k);
};

// How the wall laws are read (docs/model.md "Reading of the wall laws", docs/model.md §4). The defaults reproduce
// the paper's Table 4 and basal TAWSS; the literal reading of the printed text is the preset
// pipelines/presets/literal.toml (elastin_energy = "half", lumen_load = "current_thickness").
struct MechanicsParams {
  ElastinEnergy elastin_energy = ElastinEnergy::C10;  // "c10": W = mu (Ibar1 - 3) | "half": W = mu/2 (Ibar1 - 3)
                                                      // (Eq. 11 as printed)
  LumenLoad lumen_load = LumenLoad::UnitThickness;    // "unit_thickness": p per unit current length of the 2-D
                                                      // section | "current_thickness": p on a wall of current
                                                      // thickness lambda_z
  double elastin_factor() const {  // multiplies mu/2 (Ibar1 - 3)
    switch (elastin_energy) {
      case ElastinEnergy::C10: return 2.0;
      case ElastinEnergy::Half: return 1.0;
    }
    return 2.0;
  }
  void describe(KeyList& k);
};

struct ToneParams {
  double lambda_min = 0.59;    // lambda^{a,-} (Table 2 label typo, docs/model.md §1)
  double lambda_basal = 0.75;  // lambda^{a,b}
  double lambda_max = 1.3;     // lambda^{a,+}
  double k_lambda = 100.0;     // NO-stretch sensitivity
  double xi_c = 0.15;          // collagen inelastic stretch fraction (Eq. 26)
  bool regulation = true;      // false: lambda_a held at lambda_basal (no tone regulation, Sect. 3.2.2)
  void describe(KeyList& k);
};

struct ChemistryParams {
  double no_diffusivity = 848.0 * units::um2_per_s;     // D_NO
  double ros_diffusivity = 848.0 * units::um2_per_s;    // D_ROS
  double no_decay_rate = 0.01;                          // eta_NO, 1/s (docs/model.md §1)
  double no_basal_production = 80.0 * units::nM_per_s;  // P_NO^b
  double no_basal_concentration = 10.0 * units::nM;     // C_NO^b
  double rns_rate = 4.0 * units::per_nM_per_s;          // K_RNS
  RosBasal ros_basal = RosBasal::Derived;               // "derived" (Eq. 28) | "printed" (Table 2 pair)
  DiffusionConfiguration diffusion_configuration = DiffusionConfiguration::Current;  // "current" | "reference"
  double time_step = 10.0;                              // s, internal step of slow-time transients
  int intima_sublayers = 8;            // the chemistry splits the first media element row into this many
  double intima_sublayer_ratio = 1.4;  //   graded layers (growth ratio) to resolve the ~4 um NO-ROS layer
  double lambda_tolerance = 1e-6;      // chemistry <-> mechanics fixed point: max |delta lambda_a|
  int max_coupling_iterations = 50;
  void describe(KeyList& k);
};

struct EndotheliumParams {
  double no_max_production = 75.0 * units::nM_per_s_per_Pa;  // R_NO^max
  double oxygen_partial_pressure = 90.0 * units::mmHg;       // P_O2
  double michaelis_menten = 5.5 * units::mmHg;               // K_m
  double alpha_dys = 0.0;                                    // Eq. 29
  // Where alpha_dys acts: "shear_response" (Eq. 29 as printed, default: P_NO,e = P_NO^b + (1 - alpha) s
  // (tau - tau_b)) | "total_production" (P_NO,e = (1 - alpha) (P_NO^b + s (tau - tau_b)): the whole
  // endothelial production reduced, so a dysfunctional endothelium sits below basal NO even at tau_b).
  Dysfunction dysfunction = Dysfunction::ShearResponse;
  void describe(KeyList& k);
};

struct CalcificationParams {
  bool enabled = false;
  double span = 2.0 * units::pi / 3;  // angular span of the sector, rad (docs/model.md §2)
  double center = 0.0;                // sector centre, rad
  double radial_start = 0.0;          // fraction of media thickness from the intima
  double radial_end = 1.0;
  double diffusivity_factor = 1e-3;   // epsilon
  double yeoh_c1 = 302.0 * units::kPa, yeoh_c2 = -228.0 * units::kPa, yeoh_c3 = 261.0 * units::kPa;
  void describe(KeyList& k);
};

// The pressure sweep p_0 = 0 < p_1 < ... < p_n = p_max (n = steps): geometric intervals growing by the factor
// `grading` from the first to the last (1: the paper's equal steps), so the points are densest at low pressure
// where A(p) bends most. Defaults chosen by measurement (docs/model.md "Pressure-area law").
struct SweepParams {
  double max_pressure = 400.0 * units::mmHg;  // p_max (the paper: 250 mmHg; 180 bpm reaches ~335 mmHg)
  int steps = 20;                              // n_p (the paper: 10)
  double grading = 8.0;                        // last interval / first interval (the paper: 1, equal steps)
  double pressure(int k) const;                // p_k, Pa (k = 0..steps; exact p_max * k / steps at grading 1)
  void describe(KeyList& k);
};

// The runtime pressure-area law of active segments (common/surrogate.h) and what happens when a segment's
// pressure over a beat leaves the range the law was built on (runtime only: not in the table hash).
struct SurrogateParams {
  SurrogateLaw law = SurrogateLaw::Pchip;       // "pchip" (interpolant of the FE sweep points) | "eq27" (the
                                                // paper's fit)
  OutOfRange out_of_range = OutOfRange::Error;  // "error": the run stops naming segment, pressure, range | "note": it
                                                // goes on with the extrapolated law and records a note per segment
  void describe(KeyList& k);
};

struct CouplingParams {
  double tolerance = 1e-4;        // Eq. 33 (the paper: 1e-3; docs/benchmarks.md 2026-12-25 item 6)
  int max_iterations = 50;
  double slow_time_step = 60.0;   // delta t_k, s
  int full_model_threads = 2;     // threads of the full local model's sweep (not physics: not in the table hash)
  // Largest departure of a transient lambda_a field from the tabulated steady field with the same mean that
  // the table model answers; beyond it the step runs on the full FE model until the state has settled
  // (runtime only: not in the table hash; docs/tables.md section 7).
  double table_transient_tolerance = 0.005;
  // Table path: POD modes per species of the reduced chemistry a run uses (the leading ones of the table's;
  // 0: all). Runtime only: not in the table hash (docs/tables.md section 7.1).
  int reduced_chemistry_modes = 0;
  // The fixed point's update (runtime/coupling/fixed_point.h): Aitken-Steffensen (two evaluations an update) or the
  // secant with the slope carried from update to update and from step to step (one evaluation an update).
  FixedPointMethod fixed_point = FixedPointMethod::Secant;
  // Where each evaluation's periodic solve starts: the previous slow step's accepted orbit (step) or the latest
  // evaluation's of this step (evaluation: same heart rate, nearby lumen laws, so fewer preliminary beats).
  PeriodicWarmStart periodic_warm_start = PeriodicWarmStart::Evaluation;
  // Physical beats of the fixed point's iterates (their TAWSS and p_mean only); the accepted evaluation has
  // integration.physical_beats. 0: integration.physical_beats for all.
  int iterate_physical_beats = 1;
  // Table path: the reduced chemistry's substep, s (runtime only: not in the table hash). 0: chemistry.time_step_s.
  double reduced_chemistry_time_step = 0;
  void describe(KeyList& k);
};

// A slow-time study (paper Sect. 3): what is prescribed over the slow time t. Piecewise-linear schedules are
// given as parallel lists of times and values; the value is held constant outside the listed times.
struct ScenarioParams {
  std::string name = "basal";
  ScenarioMode mode = ScenarioMode::Coupled;  // "coupled" (global-local, Sect. 3.2-3.3) | "local" (prescribed TAWSS,
                                              // Sect. 3.1)
  double duration = 0.0;                   // s; 0 = the equilibrium at t = 0 only
  std::vector<double> heart_rate_times;    // s
  std::vector<double> heart_rate_values;   // Hz; empty = heart.rate_bpm throughout
  std::vector<double> tawss_ratio_times;   // s (local mode)
  std::vector<double> tawss_ratio_values;  // TAWSS / tau_b (local mode)
  void describe(KeyList& k);
};

// Values that follow from the parameters (never typed in).
struct DerivedParams {
  double ros_basal_concentration;  // C_ROS^b, Eq. 28 (or the printed preset)
  double ros_basal_production;     // P_ROS^b
  double a_lambda, b_lambda, c_lambda;  // Eq. 25b with docs/model.md's corrected a_lambda
  double endothelial_slope;        // R_NO^max P_O2 / (K_m + P_O2), mol/(m^3 s Pa)
};

struct Parameters {
  BloodParams blood;
  HeartParams heart;
  NetworkParams network;
  IntegrationParams integration;
  GeometryParams geometry;
  LayerParams media;
  LayerParams adventitia = adventitia_defaults();
  MechanicsParams mechanics;
  ToneParams tone;
  ChemistryParams chemistry;
  EndotheliumParams endothelium;
  CalcificationParams calcification;
  SweepParams sweep;
  SurrogateParams surrogate;
  CouplingParams coupling;
  ScenarioParams scenario;

  static LayerParams adventitia_defaults();
  DerivedParams derived() const;
};

// Sections in config order, each with its key list bound to p's fields.
std::vector<std::pair<std::string, std::vector<KeySpec>>> describe_sections(Parameters& p);
// Key list of one network segment, bound to s's fields.
std::vector<KeySpec> describe_segment(SegmentParams& s);

// Cross-key checks (lambda ordering, network topology, ...). Throws InputError naming the key.
void validate(const Parameters& p);
// The sections an active segment may set for its own local model (SegmentParams::local, local_overrides):
// geometry, media, adventitia, mechanics, tone, chemistry, endothelium, calcification, sweep.
const std::vector<std::string>& local_model_sections();
bool is_local_model_section(const std::string& section);

}  // namespace vasotone
