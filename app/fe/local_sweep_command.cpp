// `vasotone local sweep` — pressure sweep of the FE cross-section and its Eq. 27 fit (issue 3; paper
// Sect. 2.3, 2.4.1, Fig. 4 / Table 4 runs).
//
//   vasotone local sweep [--lambda-a X | --tawss-ratio R | --no-ratio N] [--tau-basal-Pa T] [--table F]
//                        [--mean-pressure-mmHg P] [--vtu DIR] [--config F] [--set k=v ...] [--json]
//
// --lambda-a imposes a uniform SMC active stretch in the healthy media with lambda_s from Eq. 26
// (default: tone.lambda_basal). The element state is built by one function, sweep_element_state(), so
// other state sources (e.g. the chemistry's NO field) plug in there.
// --tawss-ratio / --no-ratio (chemistry, issue 4): the lambda_a field is the steady chemistry's (Eq. 22-26,
// offline/chemistry/wall_chemistry.h) for that endothelial level, with the diffusion in the wall state at
// --mean-pressure-mmHg (default 94 mmHg, the paper's basal segment mean); tau_b is the global model's basal
// TAWSS (the basal periodic solve as `run` does it, local_tau_basal.h; --table picks the table) unless
// --tau-basal-Pa T is given.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "common/config.h"
#include "common/errors.h"
#include "common/tone_maps.h"
#include "common/units.h"
#include "offline/chemistry/wall_chemistry.h"
#include "offline/fe/cross_section_model.h"
#include "offline/sweep/pressure_sweep.h"
#include "offline/sweep/vtu.h"
#include "app/commands.h"
#include "app/fe/local_tau_basal.h"

namespace vasotone::cli {

namespace {

struct SweepOptions {
  double lambda_a = std::numeric_limits<double>::quiet_NaN();  // NaN: tone.lambda_basal
  std::string vtu_dir;
  // Chemistry-determined lambda_a field (issue 4): NaN = not used.
  double tawss_ratio = std::numeric_limits<double>::quiet_NaN();
  double no_ratio = std::numeric_limits<double>::quiet_NaN();
  TauBasalOptions tau_basal;
  double mean_pressure_mmHg = 94.0;
};

// The per-element inelastic state of the sweep and how it was chosen (for the output).
struct SweepState {
  std::vector<offline::InelasticState> state;
  Json description = Json::object();
  std::string summary;
};

// --- chemistry state source (issue 4, owned by the chemistry) ---
// Steady chemistry <-> mechanics fixed point at the mean pressure; the sweep then runs on its lambda_a field.
SweepState chemistry_element_state(const CommonOptions& co, const Parameters& p, offline::CrossSectionModel& model,
                                   const SweepOptions& o) {
  if (!(o.mean_pressure_mmHg >= 0)) throw InputError("--mean-pressure-mmHg must be >= 0");
  if (!std::isnan(o.tawss_ratio) && !(o.tawss_ratio >= 0)) throw InputError("--tawss-ratio must be >= 0");
  const bool by_no = !std::isnan(o.no_ratio);
  TauBasal tau_b;
  if (!by_no) tau_b = tau_basal(co, p, o.tau_basal);
  const offline::EndothelialState e = by_no ? offline::endothelium_for_no_ratio(o.no_ratio)
                                            : offline::endothelium_for_tawss(p, o.tawss_ratio * tau_b.value, tau_b.value);
  offline::WallChemistry wc(p, model, o.mean_pressure_mmHg * units::mmHg);
  wc.set_endothelium(e);
  const offline::ChemCouplingReport r = wc.solve_steady();
  const offline::WallSummary sm = wc.summary();
  SweepState s;
  s.state = wc.element_state();
  s.description["source"] = "chemistry";
  if (by_no) {
    s.description["no_ratio"] = o.no_ratio;
  } else {
    s.description["tawss_ratio"] = o.tawss_ratio;
    s.description["tau_basal_Pa"] = tau_b.value;
    s.description["tau_basal_source"] = tau_b.source;
  }
  s.description["endothelial_no_ratio"] = e.no_ratio;
  s.description["endothelial_ros_ratio"] = e.ros_ratio;
  s.description["mean_pressure_mmHg"] = o.mean_pressure_mmHg;
  s.description["mean_pressure_source"] = "--mean-pressure-mmHg (default 94 mmHg, the paper's basal segment mean)";
  s.description["diffusion_configuration"] = p.chemistry.diffusion_configuration;
  s.description["media_mean_no_ratio"] = sm.media_mean_no_ratio;
  s.description["media_mean_ros_ratio"] = sm.media_mean_ros_ratio;
  s.description["media_mean_lambda_a"] = sm.media_mean_lambda_a;
  s.description["media_min_lambda_a"] = sm.media_min_lambda_a;
  s.description["media_max_lambda_a"] = sm.media_max_lambda_a;
  s.description["coupling_iterations"] = r.iterations;
  s.description["chemistry_seconds"] = r.chemistry_seconds;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "chemistry lambda_a field (endothelial NO ratio %.4g at %.4g mmHg): media mean lambda_a %.4g [%.4g, %.4g], "
                "NO ratio %.4g",
                e.no_ratio, o.mean_pressure_mmHg, sm.media_mean_lambda_a, sm.media_min_lambda_a, sm.media_max_lambda_a,
                sm.media_mean_no_ratio);
  s.summary = buf;
  if (!by_no) {
    std::snprintf(buf, sizeof buf, "; tau_b %.4f Pa from ", tau_b.value);
    s.summary += buf + tau_b.source;
  }
  return s;
}
// --- end chemistry state source ---

SweepState sweep_element_state(const CommonOptions& co, const Parameters& p, offline::CrossSectionModel& model,
                               const SweepOptions& o) {
  if (!std::isnan(o.tawss_ratio) || !std::isnan(o.no_ratio)) return chemistry_element_state(co, p, model, o);
  const double la = std::isnan(o.lambda_a) ? p.tone.lambda_basal : o.lambda_a;
  if (!(la > 0.0) || !std::isfinite(la)) throw InputError("--lambda-a must be a positive number");
  SweepState s;
  s.state = offline::uniform_active_state(p, model.mesh(), la);
  s.description["source"] = "uniform";
  s.description["lambda_a"] = la;
  s.description["lambda_s"] = collagen_inelastic_stretch(p.tone.xi_c, la);
  char buf[128];
  std::snprintf(buf, sizeof buf, "uniform lambda_a = %.4g in the healthy media (lambda_s = %.4g, Eq. 26)", la,
                collagen_inelastic_stretch(p.tone.xi_c, la));
  s.summary = buf;
  return s;
}

Json vector_json(const std::vector<double>& v, double scale) {
  Json a = Json::array();
  for (double x : v) a.push_back(x / scale);
  return a;
}

// ParaView collection of the sweep's VTU files: "time" = lumen pressure in mmHg.
void write_sweep_pvd(const std::string& vtu_dir, const std::vector<std::pair<double, std::string>>& vtu_files) {
  const std::string pvd = (std::filesystem::path(vtu_dir) / "sweep.pvd").string();
  std::ofstream f(pvd);
  if (!f) throw InputError("--vtu: cannot write '" + pvd + "'");
  f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [pm, name] : vtu_files)
    f << "    <DataSet timestep=\"" << pm << "\" part=\"0\" file=\"" << name << "\"/>\n";
  f << "  </Collection>\n</VTKFile>\n";
}

// What a sweep reports, apart from its formatting.
struct SweepReport {
  const Parameters& p;
  const SweepOptions& so;
  const offline::CrossSectionModel& model;
  const SweepState& st;
  const offline::SweepResult& r;
  std::vector<double> radius, fitted;  // at the sweep pressures: FE radius, Eq. 27 area
  double seconds = 0;
};

Json sweep_json(const SweepReport& R) {
  const Parameters& p = R.p;
  const offline::SweepResult& r = R.r;
  const Surrogate& s = r.fit.surrogate;
  const auto& stats = R.model.stats();
  Json j = Json::object();
  j["pressure_mmHg"] = vector_json(r.pressure, units::mmHg);
  j["area_cm2"] = vector_json(r.area, units::cm2);
  j["radius_mm"] = vector_json(R.radius, units::mm);
  j["fit_area_cm2"] = vector_json(R.fitted, units::cm2);
  // The runtime lumen law (surrogate.law) at the sweep pressures: the points themselves for "pchip".
  const Surrogate law = make_area_law(s, r.pressure, r.area, p.surrogate.law, "local sweep");
  std::vector<double> law_area;
  for (double pk : r.pressure) law_area.push_back(law.area(pk));
  j["surrogate_area_cm2"] = vector_json(law_area, units::cm2);
  Json sj = Json::object();
  sj["law"] = law.law_name();
  Json range = Json::array();
  range.push_back(Json(law.p_lo / units::mmHg));
  range.push_back(Json(law.p_hi / units::mmHg));
  sj["range_mmHg"] = range;
  j["surrogate"] = sj;
  Json fit = Json::object();
  fit["a_cm2"] = s.a / units::cm2;
  fit["b"] = s.b;
  fit["c_mmHg"] = s.c / units::mmHg;
  fit["d_cm2"] = s.d / units::cm2;
  fit["rms_cm2"] = r.fit.rms / units::cm2;
  // The slope b/c stays finite when the c > 0 bound is active (b, c -> 0 together, sigmoid centre at p <= 0).
  fit["slope_per_mmHg"] = s.b / (s.c / units::mmHg);
  fit["starts"] = r.fit.starts;
  j["fit"] = fit;
  j["state"] = R.st.description;
  j["shape"] = p.geometry.shape;
  j["calcified"] = p.calcification.enabled;
  j["elements"] = R.model.mesh().num_elements();
  j["newton_iterations"] = r.newton_iterations;
  j["factorizations"] = r.factorizations;
  j["lu_fallbacks"] = stats.lu_fallbacks;
  j["load_steps"] = stats.load_steps;
  j["step_cuts"] = stats.step_cuts;
  j["assembly_seconds"] = stats.assembly_seconds;
  j["factor_seconds"] = stats.factor_seconds;
  j["solve_seconds"] = stats.solve_seconds;
  j["fe_seconds"] = r.seconds;
  j["fit_seconds"] = r.fit_seconds;
  j["seconds"] = R.seconds;
  if (!R.so.vtu_dir.empty()) j["vtu_dir"] = R.so.vtu_dir;
  j["parameters"] = parameters_to_json(p);
  return j;
}

std::string sweep_text(const SweepReport& R) {
  const Parameters& p = R.p;
  const offline::SweepResult& r = R.r;
  const Surrogate& s = r.fit.surrogate;
  const auto& stats = R.model.stats();
  std::string human;
  char buf[256];
  std::snprintf(buf, sizeof buf, "local sweep: %s geometry%s, %d elements, ", p.geometry.shape.c_str(),
                p.calcification.enabled ? " with calcification" : "", R.model.mesh().num_elements());
  human += buf + R.st.summary + "\n";
  human += "  p [mmHg]   A [cm^2]   r [mm]   Eq.27 A [cm^2]\n";
  for (std::size_t k = 0; k < r.area.size(); ++k) {
    std::snprintf(buf, sizeof buf, "  %8.2f   %8.5f   %6.4f   %8.5f\n", r.pressure[k] / units::mmHg, r.area[k] / units::cm2,
                  R.radius[k] / units::mm, R.fitted[k] / units::cm2);
    human += buf;
  }
  std::snprintf(buf, sizeof buf, "Eq. 27 fit: a = %.4f cm^2, b = %.4f, c = %.4f mmHg, d = %.4f cm^2 (rms %.2e cm^2)\n",
                s.a / units::cm2, s.b, s.c / units::mmHg, s.d / units::cm2, r.fit.rms / units::cm2);
  human += buf;
  std::snprintf(buf, sizeof buf,
                "%d Newton iterations, %d factorizations; FE %.3f s (assembly %.3f, factorization %.3f), total %.3f s\n",
                r.newton_iterations, r.factorizations, r.seconds, stats.assembly_seconds, stats.factor_seconds,
                R.seconds);
  human += buf;
  if (!R.so.vtu_dir.empty()) human += "VTU files and sweep.pvd in " + R.so.vtu_dir + "\n";
  return human;
}

void run_local_sweep(const CommonOptions& o, const SweepOptions& so) {
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  const Parameters p = o.load();
  offline::CrossSectionModel model(p);
  const SweepState st = sweep_element_state(o, p, model, so);
  note(o, "local sweep: " + std::to_string(model.mesh().num_elements()) + " elements, " + st.summary);

  offline::SweepObserver observer;
  std::vector<std::pair<double, std::string>> vtu_files;
  if (!so.vtu_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(so.vtu_dir, ec);
    if (ec) throw InputError("--vtu: cannot create directory '" + so.vtu_dir + "': " + ec.message());
    observer = [&](int k, double pressure, const offline::CrossSectionModel& m) {
      char name[64];
      std::snprintf(name, sizeof name, "sweep_%03d.vtu", k);
      offline::write_vtu((std::filesystem::path(so.vtu_dir) / name).string(), m);
      vtu_files.emplace_back(pressure / units::mmHg, name);
    };
  }
  const offline::SweepResult r = offline::pressure_sweep(model, st.state, p.sweep, observer);
  if (!vtu_files.empty()) write_sweep_pvd(so.vtu_dir, vtu_files);
  SweepReport R{p, so, model, st, r, {}, {}, 0.0};
  R.seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
  for (std::size_t k = 0; k < r.area.size(); ++k) {
    R.radius.push_back(std::sqrt(r.area[k] / units::pi));  // Sect. 2.2.1: r = (A / pi)^(1/2)
    R.fitted.push_back(r.fit.surrogate.area(r.pressure[k]));
  }
  const Json j = sweep_json(R);
  emit(o, j, sweep_text(R));
}

}  // namespace

void register_local_sweep(CLI::App* local) {
  auto* sub = local->add_subcommand("sweep", "pressure sweep of the FE cross-section and its Eq. 27 fit");
  static CommonOptions o;
  static SweepOptions so;
  add_common_options(sub, o);
  sub->add_option("--lambda-a", so.lambda_a,
                  "uniform SMC active stretch in the healthy media, lambda_s from Eq. 26 (default: tone.lambda_basal)");
  sub->add_option("--vtu", so.vtu_dir, "write the deformed mesh at every sweep pressure to DIR (VTU + sweep.pvd)");
  // Chemistry-determined lambda_a (issue 4).
  auto* la_opt = sub->get_option("--lambda-a");
  auto* tr = sub->add_option("--tawss-ratio", so.tawss_ratio,
                             "lambda_a field from the steady chemistry at endothelial TAWSS R tau_b (Eq. 22-26)");
  auto* nr = sub->add_option("--no-ratio", so.no_ratio,
                             "lambda_a field from the steady chemistry at endothelial NO ratio N (ROS at basal)");
  tr->excludes(nr);
  tr->excludes(la_opt);
  nr->excludes(la_opt);
  sub->add_option("--tau-basal-Pa", so.tau_basal.given_Pa,
                  "tau_b of Eq. 24b for --tawss-ratio, Pa (default: the global model's basal TAWSS; the paper's is 1.74)");
  sub->add_option("--table", so.tau_basal.table,
                  "local-model table of the basal periodic solve that gives tau_b (default: the shipped table)");
  sub->add_option("--mean-pressure-mmHg", so.mean_pressure_mmHg,
                  "cycle-mean pressure of the wall state the chemistry diffuses in (default 94, the paper's basal mean)");
  sub->callback([] { run_local_sweep(o, so); });
}

}  // namespace vasotone::cli
