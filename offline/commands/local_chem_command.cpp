#include "offline/commands/local_chem_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "common/config.h"
#include "common/errors.h"
#include "common/stopwatch.h"
#include "common/units.h"
#include "offline/mesh/mesh.h"
#include "offline/sweep/vtu.h"

namespace vasotone::commands {

namespace {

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
  j["media_mean_no_ratio"] = s.media.no_ratio;
  j["media_mean_ros_ratio"] = s.media.ros_ratio;
  j["media_mean_lambda_a"] = s.media.lambda_a;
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
void check_chem_options(const LocalChemOptions& co, const Parameters& p) {
  if (!(co.ramp_min >= 0) || !std::isfinite(co.ramp_min)) throw InputError("--ramp-min must be >= 0");
  if (!(co.duration_min > 0) || !std::isfinite(co.duration_min)) throw InputError("--duration-min must be > 0");
  // Measured: 30 min of transient in ~2.6 s on one core (0.09 s per simulated minute at the default steps).
  const double estimate_s = co.steady ? 0 : 0.09 * co.duration_min * (10.0 / p.chemistry.time_step);
  if (estimate_s > 3600 && !co.allow_long)
    throw InputError(fmt::format("--duration-min {:g}: estimated {:.3g} CPU hours ({:.3g} chemistry steps); give "
                                 "--allow-long to run it anyway",
                                 co.duration_min, estimate_s / 3600, co.duration_min * 60 / p.chemistry.time_step));
  if (!(co.mean_pressure_mmHg >= 0)) throw InputError("--mean-pressure-mmHg must be >= 0");
  if (!std::isnan(co.tawss_ratio) && !(co.tawss_ratio >= 0)) throw InputError("--tawss-ratio must be >= 0");
}

// Endothelial target, and its description for the JSON (jt).
// tau_b (only with a TAWSS target): from the global model unless --tau-basal-Pa.
offline::EndothelialState chem_target(const Parameters& p, const LocalChemOptions& co, Json& jt, TauBasal& tau_b_from) {
  offline::EndothelialState target;
  if (!std::isnan(co.no_ratio)) {
    target = offline::endothelium_for_no_ratio(co.no_ratio);
    jt["no_ratio"] = co.no_ratio;
  } else {
    const double R = std::isnan(co.tawss_ratio) ? 1.0 : co.tawss_ratio;
    tau_b_from = tau_basal(p, co.tau_basal, co.full_factory, co.note);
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

ChemWall make_chem_wall(const Parameters& p, const LocalChemOptions& co, double p_mean, bool current) {
  ChemWall w;
  if (current || !co.vtu_dir.empty()) {
    w.model = std::make_unique<offline::CrossSectionModel>(p);
    w.wc = std::make_unique<offline::WallChemistry>(p, *w.model, p_mean);
  } else {
    w.wc = std::make_unique<offline::WallChemistry>(p, offline::build_mesh(p.geometry, p.calcification));
  }
  return w;
}

std::string chem_description(const Parameters& p, const LocalChemOptions& co, const offline::WallChemistry& wc,
                             const offline::EndothelialState& target, const TauBasal& tau_b_from, bool current) {
  std::string s = fmt::format(
      "local chem: {} wall{}, {} elements (chemistry mesh {}), diffusion in the {} configuration{}; endothelial NO "
      "ratio -> {:g}",
      to_string(p.geometry.shape), p.calcification.enabled ? " with calcification" : "", wc.mesh().num_elements(),
      wc.chemistry_mesh().mesh.num_elements(), to_string(p.chemistry.diffusion_configuration),
      current ? fmt::format(" at {:g} mmHg", co.mean_pressure_mmHg) : "", target.no_ratio);
  if (std::isnan(co.no_ratio)) s += fmt::format(" (tau_b = {:g} Pa from {})", tau_b_from.value, tau_b_from.source);
  return s;
}

ChemRun run_chem_transient(offline::WallChemistry& wc, const LocalChemOptions& co, const offline::EndothelialState& target,
                           double theta) {
  ChemRun run;
  const double T = co.duration_min * units::minute;
  wc.set_endothelium(offline::linear_ramp({1.0, 1.0}, target, 0.0, co.ramp_min * units::minute));
  auto record = [&](const offline::WallChemistry& w) {
    const offline::WallSummary s = w.summary();
    run.ts.push_back(w.time() / units::minute);
    run.s_en.push_back(w.endothelium(w.time()).no_ratio);
    run.s_no.push_back(s.media.no_ratio);
    run.s_ros.push_back(s.media.ros_ratio);
    run.s_la.push_back(s.media.lambda_a);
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

// Lumen radius sqrt(A / pi) of the wall at p_mean with the current lambda_a field (NaN without mechanics).
double chem_lumen_radius(ChemWall& w) {
  if (!w.model) return std::numeric_limits<double>::quiet_NaN();
  w.wc->update_mechanics();
  return std::sqrt(w.model->lumen_area() / units::pi);
}

}  // namespace

LocalChemResult run_local_chem(const LocalChemOptions& co) {
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  LocalChemResult R;
  R.options = co;
  R.parameters = co.input.load_wall("local chem");
  const Parameters& p = R.parameters;
  check_chem_options(co, p);
  const double p_mean = co.mean_pressure_mmHg * units::mmHg;
  const bool current = p.chemistry.diffusion_configuration == DiffusionConfiguration::Current;
  R.target = chem_target(p, co, R.target_json, R.tau_b);
  R.wall = make_chem_wall(p, co, p_mean, current);
  offline::WallChemistry& wc = *R.wall.wc;
  if (co.note) co.note(chem_description(p, co, wc, R.target, R.tau_b, current));

  // Basal state: C = C^b everywhere, lambda_a = lambda_b (Eq. 25c), the wall at p_mean. It is an exact
  // steady state of the healthy wall (Eq. 28); with a calcification (no production there) it is where
  // the transient starts.
  wc.reset_to_basal(0.0);
  R.r_basal = chem_lumen_radius(R.wall);
  const double theta = co.profile_theta_deg * units::pi / 180.0;
  if (co.steady) {
    wc.set_endothelium(R.target);
    R.run.rep = wc.solve_steady();
  } else {
    R.run = run_chem_transient(wc, co, R.target, theta);
  }
  R.r_end = chem_lumen_radius(R.wall);  // the wall at p_mean with the final lambda_a field
  R.summary = wc.summary();
  R.profile = wc.profile(theta);
  if (!co.vtu_dir.empty()) write_chem_vtu(p, co.vtu_dir, wc, *R.wall.model);
  R.seconds = seconds_since(t_start);
  return R;
}

Json local_chem_json(const LocalChemResult& R) {
  const Parameters& p = R.parameters;
  const LocalChemOptions& co = R.options;
  const offline::WallChemistry& wc = *R.wall.wc;
  Json j = Json::object();
  j["mode"] = co.steady ? "steady" : "transient";
  j["target"] = R.target_json;
  if (!co.steady) {
    j["ramp_min"] = co.ramp_min;
    j["duration_min"] = co.duration_min;
    j["time_step_s"] = p.chemistry.time_step;
    j["deformation_update_min"] = p.coupling.slow_time_step / units::minute;
  }
  j["diffusion_configuration"] = to_string(p.chemistry.diffusion_configuration);
  j["mean_pressure_mmHg"] = co.mean_pressure_mmHg;
  j["mean_pressure_source"] = "--mean-pressure-mmHg (default 94 mmHg, the paper's basal segment mean)";
  j["means"] = "area-weighted over the healthy media elements in the reference configuration";
  summary_json(j, R.summary);
  j["profile"] = profile_json(R.profile);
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

std::string local_chem_text(const LocalChemResult& R) {
  const LocalChemOptions& co = R.options;
  const ChemRun& run = R.run;
  const offline::WallSummary& s = R.summary;
  std::string h = fmt::format("local chem ({}): endothelial NO ratio {:.4f}, ROS ratio {:.4f}\n",
                              co.steady ? "steady" : "transient", R.target.no_ratio, R.target.ros_ratio);
  if (std::isnan(co.no_ratio)) h += fmt::format("tau_b {:.4f} Pa from {}\n", R.tau_b.value, R.tau_b.source);
  if (!co.steady && !run.ts.empty()) {
    h += "  t [min]   media NO/NO_b   media ROS/ROS_b   media lambda_a\n";
    const double every = std::max(1.0, co.duration_min / 15.0);
    double next = 0;
    for (std::size_t k = 0; k < run.ts.size(); ++k)
      if (run.ts[k] >= next - 1e-9 || k + 1 == run.ts.size()) {
        h += fmt::format("  {:7.2f}   {:13.5f}   {:15.5f}   {:14.5f}\n", run.ts[k], run.s_no[k], run.s_ros[k],
                         run.s_la[k]);
        next = run.ts[k] + every;
      }
  }
  h += fmt::format("media means (healthy media, reference area): NO {:.5f}, ROS {:.5f}, lambda_a {:.5f} [{:.4f}, "
                   "{:.4f}]\n",
                   s.media.no_ratio, s.media.ros_ratio, s.media.lambda_a, s.media_min_lambda_a,
                   s.media_max_lambda_a);
  if (s.calcified_elements > 0)
    h += fmt::format("calcified sector ({} elements): NO {:.5f}, ROS {:.5f}\n", s.calcified_elements,
                     s.calcified_mean_no_ratio, s.calcified_mean_ros_ratio);
  if (R.wall.model)
    h += fmt::format("lumen radius at {:.1f} mmHg: basal {:.4f} mm, now {:.4f} mm ({:+.2f} %)\n", co.mean_pressure_mmHg,
                     R.r_basal / units::mm, R.r_end / units::mm, 100 * (R.r_end / R.r_basal - 1));
  h += fmt::format("{} chemistry Newton iterations, {} mechanics solves; chemistry {:.3f} s, total {:.3f} s\n",
                   run.rep.newton_iterations, run.rep.mechanics_solves + (R.wall.model ? 2 : 0),
                   run.rep.chemistry_seconds, R.seconds);
  if (!co.vtu_dir.empty()) h += "VTU: " + (std::filesystem::path(co.vtu_dir) / "chem.vtu").string() + "\n";
  return h;
}

}  // namespace vasotone::commands
