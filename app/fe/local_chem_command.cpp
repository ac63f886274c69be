// `vasotone local chem` — NO/ROS reaction-diffusion in the wall and its control of tone (issue 4; paper
// Sect. 2.2.3-2.2.4, 3.1, Fig. 7).
//
//   vasotone local chem [--tawss-ratio R | --no-ratio N] [--ramp-min T] [--duration-min T] [--steady]
//                       [--tau-basal-Pa T] [--table F] [--mean-pressure-mmHg P] [--profile-times-min t1,t2,...]
//                       [--profile-theta-deg TH] [--element-fields] [--vtu DIR] [--config F] [--set k=v] [--json]
//
// From the basal state (C = C^b, lambda_a = lambda_b), the endothelial TAWSS goes to R tau_b (Eq. 24, 29) or
// the endothelial NO ratio to N (ROS at basal, Eq. 24a) linearly over --ramp-min, then is held until
// --duration-min; --steady solves the steady state at the target directly. The wall deformation the
// diffusion uses is the FE state at --mean-pressure-mmHg (docs/model.md §2, default 94 mmHg, the paper's basal
// segment mean). tau_b is the global model's basal TAWSS by default (the basal periodic solve as `run` does it,
// on the table path: local_tau_basal.h; --table picks the table), --tau-basal-Pa T overrides it; the output
// says which.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "common/config.h"
#include "common/errors.h"
#include "common/units.h"
#include "offline/chemistry/wall_chemistry.h"
#include "offline/fe/cross_section_model.h"
#include "offline/mesh/mesh.h"
#include "offline/sweep/vtu.h"
#include "app/commands.h"
#include "app/fe/local_tau_basal.h"

namespace vasotone::cli {

namespace {

struct ChemOptions {
  double tawss_ratio = std::numeric_limits<double>::quiet_NaN();
  double no_ratio = std::numeric_limits<double>::quiet_NaN();
  double ramp_min = 2.0;
  double duration_min = 30.0;
  bool steady = false;
  TauBasalOptions tau_basal;
  double mean_pressure_mmHg = 94.0;
  std::vector<double> profile_times_min;
  double profile_theta_deg = 0.0;
  bool element_fields = false;
  std::string vtu_dir;
  bool allow_long = false;
};

std::string fmt(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

Json array_json(const std::vector<double>& v) {
  Json a = Json::array();
  for (double x : v) a.push_back(x);
  return a;
}

Json profile_json(const offline::RadialProfile& pr) {
  Json j = Json::object();
  j["theta_deg"] = pr.theta / units::pi * 180.0;
  j["depth_mm"] = array_json(pr.depth_mm);
  j["depth_fraction"] = array_json(pr.depth_fraction);
  j["no_ratio"] = array_json(pr.no_ratio);
  j["ros_ratio"] = array_json(pr.ros_ratio);
  j["interface_depth_mm"] = pr.depth_mm[pr.interface_index];  // media-adventitia interface on this line
  j["interface_fraction"] = pr.depth_fraction[pr.interface_index];
  return j;
}

void summary_json(Json& j, const offline::WallSummary& s) {
  j["media_mean_no_ratio"] = s.media_mean_no_ratio;
  j["media_mean_ros_ratio"] = s.media_mean_ros_ratio;
  j["media_mean_lambda_a"] = s.media_mean_lambda_a;
  j["media_min_no_ratio"] = s.media_min_no_ratio;
  j["media_max_no_ratio"] = s.media_max_no_ratio;
  j["media_min_ros_ratio"] = s.media_min_ros_ratio;
  j["media_max_ros_ratio"] = s.media_max_ros_ratio;
  j["media_min_lambda_a"] = s.media_min_lambda_a;
  j["media_max_lambda_a"] = s.media_max_lambda_a;
  j["wall_mean_no_ratio"] = s.wall_mean_no_ratio;
  j["wall_mean_ros_ratio"] = s.wall_mean_ros_ratio;
  j["calcified_elements"] = s.calcified_elements;
  j["calcified_mean_no_ratio"] = s.calcified_mean_no_ratio;   // null without calcification
  j["calcified_mean_ros_ratio"] = s.calcified_mean_ros_ratio;
}

// Refusals before anything runs (the option values CLI11 does not check, a transient far too long).
void check_chem_options(const ChemOptions& co, const Parameters& p) {
  if (!(co.ramp_min >= 0) || !std::isfinite(co.ramp_min)) throw InputError("--ramp-min must be >= 0");
  if (!(co.duration_min > 0) || !std::isfinite(co.duration_min)) throw InputError("--duration-min must be > 0");
  // Measured: 30 min of transient in ~2.6 s on one core (0.09 s per simulated minute at the default steps).
  const double estimate_s = co.steady ? 0 : 0.09 * co.duration_min * (10.0 / p.chemistry.time_step);
  if (estimate_s > 3600 && !co.allow_long) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "--duration-min %g: estimated %.3g CPU hours (%.3g chemistry steps); give "
                  "--allow-long to run it anyway", co.duration_min, estimate_s / 3600,
                  co.duration_min * 60 / p.chemistry.time_step);
    throw InputError(buf);
  }
  if (!(co.mean_pressure_mmHg >= 0)) throw InputError("--mean-pressure-mmHg must be >= 0");
  if (!std::isnan(co.tawss_ratio) && !(co.tawss_ratio >= 0)) throw InputError("--tawss-ratio must be >= 0");
}

// Endothelial target, and its description for the JSON (jt).
// tau_b (only with a TAWSS target): from the global model unless --tau-basal-Pa.
offline::EndothelialState chem_target(const CommonOptions& o, const Parameters& p, const ChemOptions& co, Json& jt,
                                      TauBasal& tau_b_from) {
  offline::EndothelialState target;
  if (!std::isnan(co.no_ratio)) {
    target = offline::endothelium_for_no_ratio(co.no_ratio);
    jt["no_ratio"] = co.no_ratio;
  } else {
    const double R = std::isnan(co.tawss_ratio) ? 1.0 : co.tawss_ratio;
    tau_b_from = tau_basal(o, p, co.tau_basal);
    const double tau_b = tau_b_from.value;
    target = offline::endothelium_for_tawss(p, R * tau_b, tau_b);
    jt["tawss_ratio"] = R;
    jt["tau_basal_Pa"] = tau_b;
    jt["tau_basal_source"] = tau_b_from.source;
  }
  jt["endothelial_no_ratio"] = target.no_ratio;
  jt["endothelial_ros_ratio"] = target.ros_ratio;
  return target;
}

// The wall: mechanics when the diffusion needs the deformation or VTU output is asked for.
struct ChemWall {
  std::unique_ptr<offline::CrossSectionModel> model;  // null without mechanics
  std::unique_ptr<offline::WallChemistry> wc;
};
ChemWall make_chem_wall(const Parameters& p, const ChemOptions& co, double p_mean, bool current) {
  ChemWall w;
  if (current || !co.vtu_dir.empty()) {
    w.model = std::make_unique<offline::CrossSectionModel>(p);
    w.wc = std::make_unique<offline::WallChemistry>(p, *w.model, p_mean);
  } else {
    w.wc = std::make_unique<offline::WallChemistry>(p, offline::build_mesh(p.geometry, p.calcification));
  }
  return w;
}

std::string chem_description(const Parameters& p, const ChemOptions& co, const offline::WallChemistry& wc,
                             const offline::EndothelialState& target, const TauBasal& tau_b_from, bool current) {
  std::ostringstream os;
  os << "local chem: " << p.geometry.shape << " wall" << (p.calcification.enabled ? " with calcification" : "")
     << ", " << wc.mesh().num_elements() << " elements (chemistry mesh " << wc.chemistry_mesh().mesh.num_elements()
     << "), diffusion in the " << p.chemistry.diffusion_configuration << " configuration"
     << (current ? " at " + fmt(co.mean_pressure_mmHg) + " mmHg" : "") << "; endothelial NO ratio -> "
     << target.no_ratio;
  if (std::isnan(co.no_ratio))
    os << " (tau_b = " << tau_b_from.value << " Pa from " << tau_b_from.source << ")";
  return os.str();
}

// The chemistry run: media means over time, the profiles at the requested times, the solver counts.
struct ChemRun {
  std::vector<double> ts, s_en, s_no, s_ros, s_la, s_wall;
  Json series = Json::object();
  Json profiles = Json::array();
  offline::ChemCouplingReport rep;
};

ChemRun run_chem_transient(offline::WallChemistry& wc, const ChemOptions& co, const offline::EndothelialState& target,
                           double theta) {
  ChemRun run;
  const double T = co.duration_min * units::minute;
  wc.set_endothelium(offline::linear_ramp({1.0, 1.0}, target, 0.0, co.ramp_min * units::minute));
  auto record = [&](const offline::WallChemistry& w) {
    const offline::WallSummary s = w.summary();
    run.ts.push_back(w.time() / units::minute);
    run.s_en.push_back(w.endothelium(w.time()).no_ratio);
    run.s_no.push_back(s.media_mean_no_ratio);
    run.s_ros.push_back(s.media_mean_ros_ratio);
    run.s_la.push_back(s.media_mean_lambda_a);
    run.s_wall.push_back(s.wall_mean_no_ratio);
  };
  record(wc);
  // Integrate piecewise so that the requested profile times are hit exactly.
  std::vector<double> stops;
  for (double tm : co.profile_times_min)
    if (tm > 0 && tm * units::minute < T) stops.push_back(tm * units::minute);
  std::sort(stops.begin(), stops.end());
  stops.push_back(T);
  for (double stop : stops) {
    const offline::ChemCouplingReport r = wc.advance(stop, record);
    run.rep.iterations += r.iterations;
    run.rep.newton_iterations += r.newton_iterations;
    run.rep.mechanics_solves += r.mechanics_solves;
    run.rep.chemistry_seconds += r.chemistry_seconds;
    run.rep.mechanics_seconds += r.mechanics_seconds;
    if (stop < T) {
      Json pj = profile_json(wc.profile(theta));
      pj["t_min"] = stop / units::minute;
      run.profiles.push_back(pj);
    }
  }
  run.series["t_min"] = array_json(run.ts);
  run.series["endothelial_no_ratio"] = array_json(run.s_en);
  run.series["media_mean_no_ratio"] = array_json(run.s_no);
  run.series["media_mean_ros_ratio"] = array_json(run.s_ros);
  run.series["media_mean_lambda_a"] = array_json(run.s_la);
  run.series["wall_mean_no_ratio"] = array_json(run.s_wall);
  return run;
}

void write_chem_vtu(const Parameters& p, const std::string& vtu_dir, const offline::WallChemistry& wc,
                    const offline::CrossSectionModel& model) {
  std::error_code ec;
  std::filesystem::create_directories(vtu_dir, ec);
  if (ec) throw InputError("--vtu: cannot create directory '" + vtu_dir + "': " + ec.message());
  offline::VtuExtraFields x;
  const Eigen::VectorXd no = wc.node_no_ratio(), ros = wc.node_ros_ratio();
  const double nb = p.chemistry.no_basal_concentration, rb_c = p.derived().ros_basal_concentration;
  std::vector<double> c_no(no.size()), c_ros(no.size()), d_no(no.size()), d_ros(no.size());
  for (int a = 0; a < no.size(); ++a) {
    c_no[a] = no[a] * nb / units::nM;
    c_ros[a] = ros[a] * rb_c / units::nM;
    d_no[a] = no[a] - 1.0;  // Delta NO = C_NO / C_NO^b - 1 (Fig. 8)
    d_ros[a] = ros[a] - 1.0;
  }
  x.point_scalars["C_NO_nM"] = c_no;
  x.point_scalars["C_ROS_nM"] = c_ros;
  x.point_scalars["dNO"] = d_no;
  x.point_scalars["dROS"] = d_ros;
  const Eigen::VectorXd eno = wc.element_no_ratio(), eros = wc.element_ros_ratio();
  x.cell_scalars["element_no_ratio"] = std::vector<double>(eno.data(), eno.data() + eno.size());
  x.cell_scalars["element_ros_ratio"] = std::vector<double>(eros.data(), eros.data() + eros.size());
  x.cell_scalars["lambda_a_chemistry"] = wc.element_lambda_a();
  offline::write_vtu((std::filesystem::path(vtu_dir) / "chem.vtu").string(), model, x);
}

// --element-fields: reference mesh, per-element centroids, tissue, lambda_a, NO and ROS ratios (for plots).
Json element_fields_json(const offline::WallChemistry& wc) {
  const offline::Mesh& mesh = wc.mesh();
  Json ef = Json::object();
  std::vector<double> cx, cy, la = wc.element_lambda_a(), tissue;
  const Eigen::VectorXd eno = wc.element_no_ratio(), eros = wc.element_ros_ratio();
  for (int e = 0; e < mesh.num_elements(); ++e) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (int a = 0; a < 4; ++a) c += 0.25 * mesh.nodes.col(mesh.elements(a, e));
    cx.push_back(c.x() / units::mm);
    cy.push_back(c.y() / units::mm);
    tissue.push_back(static_cast<int>(mesh.tissue[e]));
  }
  ef["x_mm"] = array_json(cx);
  ef["y_mm"] = array_json(cy);
  ef["tissue"] = array_json(tissue);  // 0 media, 1 adventitia, 2 calcified
  ef["lambda_a"] = array_json(la);
  ef["no_ratio"] = array_json(std::vector<double>(eno.data(), eno.data() + eno.size()));
  ef["ros_ratio"] = array_json(std::vector<double>(eros.data(), eros.data() + eros.size()));
  // Reference mesh for patch plots: node coordinates and 4 node indices per element (counter-clockwise).
  std::vector<double> nx, ny, conn;
  for (int a = 0; a < mesh.num_nodes(); ++a) {
    nx.push_back(mesh.nodes(0, a) / units::mm);
    ny.push_back(mesh.nodes(1, a) / units::mm);
  }
  for (int e = 0; e < mesh.num_elements(); ++e)
    for (int a = 0; a < 4; ++a) conn.push_back(mesh.elements(a, e));
  ef["nodes_x_mm"] = array_json(nx);
  ef["nodes_y_mm"] = array_json(ny);
  ef["element_nodes"] = array_json(conn);
  ef["n_circumferential"] = mesh.n_circumferential;
  ef["n_radial"] = mesh.n_radial;
  return ef;
}

// What a chemistry run reports, apart from its formatting.
struct ChemReport {
  const Parameters& p;
  const ChemOptions& co;
  const ChemWall& wall;
  const offline::EndothelialState& target;
  const TauBasal& tau_b;
  const Json& jt;
  const ChemRun& run;
  const offline::WallSummary& s;
  const offline::RadialProfile& pr;
  double r_basal, r_end, seconds;
};

Json chem_json(const ChemReport& R) {
  const Parameters& p = R.p;
  const ChemOptions& co = R.co;
  const offline::WallChemistry& wc = *R.wall.wc;
  Json j = Json::object();
  j["mode"] = co.steady ? "steady" : "transient";
  j["target"] = R.jt;
  if (!co.steady) {
    j["ramp_min"] = co.ramp_min;
    j["duration_min"] = co.duration_min;
    j["time_step_s"] = p.chemistry.time_step;
    j["deformation_update_min"] = p.coupling.slow_time_step / units::minute;
  }
  j["diffusion_configuration"] = p.chemistry.diffusion_configuration;
  j["mean_pressure_mmHg"] = co.mean_pressure_mmHg;
  j["mean_pressure_source"] = "--mean-pressure-mmHg (default 94 mmHg, the paper's basal segment mean)";
  j["means"] = "area-weighted over the healthy media elements in the reference configuration";
  summary_json(j, R.s);
  j["profile"] = profile_json(R.pr);
  if (!co.steady) {
    j["time_series"] = R.run.series;
    if (!co.profile_times_min.empty()) j["profiles"] = R.run.profiles;
  }
  j["lumen_radius_basal_mm"] = R.r_basal / units::mm;  // sqrt(A / pi) at p_mean (null without mechanics)
  j["lumen_radius_mm"] = R.r_end / units::mm;
  if (co.element_fields) j["element_fields"] = element_fields_json(wc);
  const offline::ChemCouplingReport& rep = R.run.rep;
  j["coupling_iterations"] = rep.iterations;
  j["newton_iterations"] = rep.newton_iterations;
  j["mechanics_solves"] = rep.mechanics_solves + (R.wall.model ? 2 : 0);
  j["chemistry_seconds"] = rep.chemistry_seconds;
  j["mechanics_seconds"] = rep.mechanics_seconds;
  j["elements"] = wc.mesh().num_elements();
  j["chemistry_elements"] = wc.chemistry_mesh().mesh.num_elements();
  j["seconds"] = R.seconds;
  if (!co.vtu_dir.empty()) j["vtu"] = (std::filesystem::path(co.vtu_dir) / "chem.vtu").string();
  j["parameters"] = parameters_to_json(p);
  return j;
}

std::string chem_text(const ChemReport& R) {
  const ChemOptions& co = R.co;
  const ChemRun& run = R.run;
  const offline::WallSummary& s = R.s;
  std::string human;
  char buf[320];
  std::snprintf(buf, sizeof buf, "local chem (%s): endothelial NO ratio %.4f, ROS ratio %.4f\n",
                co.steady ? "steady" : "transient", R.target.no_ratio, R.target.ros_ratio);
  human += buf;
  if (std::isnan(co.no_ratio)) {
    std::snprintf(buf, sizeof buf, "tau_b %.4f Pa from ", R.tau_b.value);
    human += buf + R.tau_b.source + "\n";
  }
  if (!co.steady && !run.ts.empty()) {
    human += "  t [min]   media NO/NO_b   media ROS/ROS_b   media lambda_a\n";
    const double every = std::max(1.0, co.duration_min / 15.0);
    double next = 0;
    for (std::size_t k = 0; k < run.ts.size(); ++k)
      if (run.ts[k] >= next - 1e-9 || k + 1 == run.ts.size()) {
        std::snprintf(buf, sizeof buf, "  %7.2f   %13.5f   %15.5f   %14.5f\n", run.ts[k], run.s_no[k], run.s_ros[k],
                      run.s_la[k]);
        human += buf;
        next = run.ts[k] + every;
      }
  }
  std::snprintf(buf, sizeof buf,
                "media means (healthy media, reference area): NO %.5f, ROS %.5f, lambda_a %.5f [%.4f, %.4f]\n",
                s.media_mean_no_ratio, s.media_mean_ros_ratio, s.media_mean_lambda_a, s.media_min_lambda_a,
                s.media_max_lambda_a);
  human += buf;
  if (s.calcified_elements > 0) {
    std::snprintf(buf, sizeof buf, "calcified sector (%d elements): NO %.5f, ROS %.5f\n", s.calcified_elements,
                  s.calcified_mean_no_ratio, s.calcified_mean_ros_ratio);
    human += buf;
  }
  if (R.wall.model) {
    std::snprintf(buf, sizeof buf, "lumen radius at %.1f mmHg: basal %.4f mm, now %.4f mm (%+.2f %%)\n",
                  co.mean_pressure_mmHg, R.r_basal / units::mm, R.r_end / units::mm, 100 * (R.r_end / R.r_basal - 1));
    human += buf;
  }
  std::snprintf(buf, sizeof buf, "%d chemistry Newton iterations, %d mechanics solves; chemistry %.3f s, total %.3f s\n",
                run.rep.newton_iterations, run.rep.mechanics_solves + (R.wall.model ? 2 : 0), run.rep.chemistry_seconds,
                R.seconds);
  human += buf;
  if (!co.vtu_dir.empty()) human += "VTU: " + (std::filesystem::path(co.vtu_dir) / "chem.vtu").string() + "\n";
  return human;
}

// Lumen radius sqrt(A / pi) of the wall at p_mean with the current lambda_a field (NaN without mechanics).
double chem_lumen_radius(ChemWall& w) {
  if (!w.model) return std::numeric_limits<double>::quiet_NaN();
  w.wc->update_mechanics();
  return std::sqrt(w.model->lumen_area() / units::pi);
}

void run_local_chem(const CommonOptions& o, const ChemOptions& co) {
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  const Parameters p = o.load();
  check_chem_options(co, p);
  const double p_mean = co.mean_pressure_mmHg * units::mmHg;
  const bool current = p.chemistry.diffusion_configuration == "current";
  Json jt = Json::object();
  TauBasal tau_b_from;
  const offline::EndothelialState target = chem_target(o, p, co, jt, tau_b_from);
  ChemWall wall = make_chem_wall(p, co, p_mean, current);
  offline::WallChemistry& wc = *wall.wc;
  note(o, chem_description(p, co, wc, target, tau_b_from, current));

  // Basal state: C = C^b everywhere, lambda_a = lambda_b (Eq. 25c), the wall at p_mean. It is an exact
  // steady state of the healthy wall (Eq. 28); with a calcification (no production there) it is where
  // the transient starts.
  wc.reset_to_basal(0.0);
  const double r_basal = chem_lumen_radius(wall);
  const double theta = co.profile_theta_deg * units::pi / 180.0;
  ChemRun run;
  if (co.steady) {
    wc.set_endothelium(target);
    run.rep = wc.solve_steady();
  } else {
    run = run_chem_transient(wc, co, target, theta);
  }
  const double r_end = chem_lumen_radius(wall);  // the wall at p_mean with the final lambda_a field
  const offline::WallSummary s = wc.summary();
  const offline::RadialProfile pr = wc.profile(theta);
  if (!co.vtu_dir.empty()) write_chem_vtu(p, co.vtu_dir, wc, *wall.model);
  const double seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
  const ChemReport R{p, co, wall, target, tau_b_from, jt, run, s, pr, r_basal, r_end, seconds};
  const Json j = chem_json(R);
  emit(o, j, chem_text(R));
}

}  // namespace

void register_local_chem(CLI::App* local) {
  auto* sub = local->add_subcommand("chem", "NO/ROS reaction-diffusion in the wall and tone (Eq. 22-26), transient or steady");
  static CommonOptions o;
  static ChemOptions co;
  add_common_options(sub, o);
  auto* tr = sub->add_option("--tawss-ratio", co.tawss_ratio, "endothelial TAWSS target as a multiple of tau_b (Eq. 24b, 29)");
  auto* nr = sub->add_option("--no-ratio", co.no_ratio, "endothelial NO target C_NO,e / C_NO^b (ROS at basal, Eq. 24a)");
  tr->excludes(nr);
  sub->add_option("--ramp-min", co.ramp_min, "linear ramp from basal to the target, min (default 2, paper Sect. 3.1)");
  sub->add_option("--duration-min", co.duration_min, "end time of the transient, min (default 30)");
  sub->add_flag("--steady", co.steady, "solve the steady state at the target directly");
  sub->add_flag("--allow-long", co.allow_long, "run a transient estimated to take over an hour anyway");
  sub->add_option("--tau-basal-Pa", co.tau_basal.given_Pa,
                  "basal TAWSS tau_b of Eq. 24b, Pa (default: the global model's basal TAWSS; the paper's is 1.74)");
  sub->add_option("--table", co.tau_basal.table,
                  "local-model table of the basal periodic solve that gives tau_b (default: the shipped table)");
  sub->add_option("--mean-pressure-mmHg", co.mean_pressure_mmHg,
                  "cycle-mean lumen pressure of the wall state the diffusion uses (default 94, the paper's basal "
                  "segment mean; MODEL.md §2)");
  sub->add_option("--profile-times-min", co.profile_times_min, "also report the radial profile at these times, min")
      ->delimiter(',');
  sub->add_option("--profile-theta-deg", co.profile_theta_deg, "polar angle of the radial profile line (default 0)");
  sub->add_flag("--element-fields", co.element_fields,
                "JSON: reference mesh, per-element centroids, tissue, lambda_a, NO and ROS ratios (for plots)");
  sub->add_option("--vtu", co.vtu_dir, "write the wall at the mean pressure with C_NO, C_ROS, dNO, dROS, lambda_a (VTU)");
  sub->callback([] { run_local_chem(o, co); });
}

}  // namespace vasotone::cli
