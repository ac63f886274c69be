#include "offline/commands/local_sweep_command.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>

#include "common/atomic_file.h"
#include "common/config.h"
#include "common/errors.h"
#include "common/stopwatch.h"
#include "common/tone_maps.h"
#include "common/units.h"
#include "offline/chemistry/wall_chemistry.h"
#include "offline/sweep/vtu.h"
#include "runtime/commands/surrogate_json.h"

namespace vasotone::commands {

namespace {

// --- chemistry state source (issue 4, owned by the chemistry) ---
// Steady chemistry <-> mechanics fixed point at the mean pressure; the sweep then runs on its lambda_a field.
SweepState chemistry_element_state(const Parameters& p, offline::CrossSectionModel& model, const LocalSweepOptions& o) {
  if (!(o.mean_pressure_mmHg >= 0)) throw InputError("--mean-pressure-mmHg must be >= 0");
  if (!std::isnan(o.tawss_ratio) && !(o.tawss_ratio >= 0)) throw InputError("--tawss-ratio must be >= 0");
  const bool by_no = !std::isnan(o.no_ratio);
  TauBasal tau_b;
  if (!by_no) tau_b = tau_basal(p, o.tau_basal, o.full_factory, o.note);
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
  s.description["diffusion_configuration"] = to_string(p.chemistry.diffusion_configuration);
  s.description["media_mean_no_ratio"] = sm.media.no_ratio;
  s.description["media_mean_ros_ratio"] = sm.media.ros_ratio;
  s.description["media_mean_lambda_a"] = sm.media.lambda_a;
  s.description["media_min_lambda_a"] = sm.media_min_lambda_a;
  s.description["media_max_lambda_a"] = sm.media_max_lambda_a;
  s.description["coupling_iterations"] = r.iterations;
  s.description["chemistry_seconds"] = r.chemistry_seconds;
  s.summary = fmt::format(
      "chemistry lambda_a field (endothelial NO ratio {:.4g} at {:.4g} mmHg): media mean lambda_a {:.4g} [{:.4g}, "
      "{:.4g}], NO ratio {:.4g}",
      e.no_ratio, o.mean_pressure_mmHg, sm.media.lambda_a, sm.media_min_lambda_a, sm.media_max_lambda_a,
      sm.media.no_ratio);
  if (!by_no) s.summary += fmt::format("; tau_b {:.4f} Pa from {}", tau_b.value, tau_b.source);
  return s;
}
// --- end chemistry state source ---

SweepState sweep_element_state(const Parameters& p, offline::CrossSectionModel& model, const LocalSweepOptions& o) {
  if (!std::isnan(o.tawss_ratio) || !std::isnan(o.no_ratio)) return chemistry_element_state(p, model, o);
  const double la = std::isnan(o.lambda_a) ? p.tone.lambda_basal : o.lambda_a;
  if (!(la > 0.0) || !std::isfinite(la)) throw InputError("--lambda-a must be a positive number");
  if (la < p.tone.lambda_min || la > p.tone.lambda_max)
    throw InputError(fmt::format("--lambda-a {:g} is outside the SMC's active stretch range [tone.lambda_min, "
                                 "tone.lambda_max] = [{:g}, {:g}] (Eq. 25a)",
                                 la, p.tone.lambda_min, p.tone.lambda_max));
  SweepState s;
  s.state = offline::uniform_active_state(p, model.mesh(), la);
  s.description["source"] = "uniform";
  s.description["lambda_a"] = la;
  s.description["lambda_s"] = collagen_inelastic_stretch(p.tone.xi_c, la);
  s.summary = fmt::format("uniform lambda_a = {:.4g} in the healthy media (lambda_s = {:.4g}, Eq. 26)", la,
                          collagen_inelastic_stretch(p.tone.xi_c, la));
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
  std::ostringstream f;
  f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [pm, name] : vtu_files)
    f << "    <DataSet timestep=\"" << pm << "\" part=\"0\" file=\"" << name << "\"/>\n";
  f << "  </Collection>\n</VTKFile>\n";
  write_file_atomically(pvd, "--vtu", f.str());
}

// --vtu DIR: an observer writing sweep_KKK.vtu at every sweep pressure (names and pressures into files).
offline::SweepObserver vtu_observer(const std::string& vtu_dir, std::vector<std::pair<double, std::string>>& files) {
  std::error_code ec;
  std::filesystem::create_directories(vtu_dir, ec);
  if (ec) throw InputError("--vtu: cannot create directory '" + vtu_dir + "': " + ec.message());
  return [vtu_dir, &files](int k, double pressure, const offline::CrossSectionModel& m) {
    const std::string name = fmt::format("sweep_{:03d}.vtu", k);
    offline::write_vtu((std::filesystem::path(vtu_dir) / name).string(), m);
    files.emplace_back(pressure / units::mmHg, name);
  };
}

}  // namespace

LocalSweepResult run_local_sweep(const LocalSweepOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  LocalSweepResult R;
  R.parameters = o.input.load_wall("local sweep");
  const Parameters& p = R.parameters;
  offline::CrossSectionModel model(p);
  R.state = sweep_element_state(p, model, o);
  if (o.note) o.note(fmt::format("local sweep: {} elements, {}", model.mesh().num_elements(), R.state.summary));
  offline::SweepObserver observer;
  std::vector<std::pair<double, std::string>> vtu_files;
  if (!o.vtu_dir.empty()) observer = vtu_observer(o.vtu_dir, vtu_files);
  R.sweep = offline::pressure_sweep(model, R.state.state, p.sweep, observer);
  R.state.state.clear();
  if (!vtu_files.empty()) write_sweep_pvd(o.vtu_dir, vtu_files);
  R.seconds = seconds_since(t_start);
  const offline::SweepResult& r = R.sweep;
  for (std::size_t k = 0; k < r.area.size(); ++k) {
    R.radius.push_back(std::sqrt(r.area[k] / units::pi));  // Sect. 2.2.1: r = (A / pi)^(1/2)
    R.fitted.push_back(r.fit.surrogate.area(r.pressure[k]));
  }
  R.stats = model.stats();
  R.elements = model.mesh().num_elements();
  R.vtu_dir = o.vtu_dir;
  return R;
}

Json local_sweep_json(const LocalSweepResult& R) {
  const Parameters& p = R.parameters;
  const offline::SweepResult& r = R.sweep;
  const Surrogate& s = r.fit.surrogate;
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
  j["surrogate"] = lumen_law_json(law);
  Json fit = eq27_json(s);
  fit["rms_cm2"] = r.fit.rms / units::cm2;
  // The slope b/c stays finite when the c > 0 bound is active (b, c -> 0 together, sigmoid centre at p <= 0).
  fit["slope_per_mmHg"] = s.coefficients.b / (s.coefficients.c / units::mmHg);
  fit["starts"] = r.fit.starts;
  j["fit"] = fit;
  j["state"] = R.state.description;
  j["shape"] = to_string(p.geometry.shape);
  j["calcified"] = p.calcification.enabled;
  j["elements"] = R.elements;
  j["newton_iterations"] = r.newton_iterations;
  j["factorizations"] = r.factorizations;
  j["lu_fallbacks"] = R.stats.lu_fallbacks;
  j["load_steps"] = R.stats.load_steps;
  j["step_cuts"] = R.stats.step_cuts;
  j["snap_throughs"] = R.stats.snap_throughs;
  j["assembly_seconds"] = R.stats.assembly_seconds;
  j["factor_seconds"] = R.stats.factor_seconds;
  j["solve_seconds"] = R.stats.solve_seconds;
  j["fe_seconds"] = r.seconds;
  j["fit_seconds"] = r.fit_seconds;
  j["seconds"] = R.seconds;
  if (!R.vtu_dir.empty()) j["vtu_dir"] = R.vtu_dir;
  j["parameters"] = parameters_to_json(p);
  return j;
}

std::string local_sweep_text(const LocalSweepResult& R) {
  const Parameters& p = R.parameters;
  const offline::SweepResult& r = R.sweep;
  const Eq27& s = r.fit.surrogate.coefficients;
  std::string h = fmt::format("local sweep: {} geometry{}, {} elements, {}\n", to_string(p.geometry.shape),
                              p.calcification.enabled ? " with calcification" : "", R.elements, R.state.summary);
  h += "  p [mmHg]   A [cm^2]   r [mm]   Eq.27 A [cm^2]\n";
  for (std::size_t k = 0; k < r.area.size(); ++k)
    h += fmt::format("  {:8.2f}   {:8.5f}   {:6.4f}   {:8.5f}\n", r.pressure[k] / units::mmHg, r.area[k] / units::cm2,
                     R.radius[k] / units::mm, R.fitted[k] / units::cm2);
  h += fmt::format("Eq. 27 fit: a = {:.4f} cm^2, b = {:.4f}, c = {:.4f} mmHg, d = {:.4f} cm^2 (rms {:.2e} cm^2)\n",
                   s.a / units::cm2, s.b, s.c / units::mmHg, s.d / units::cm2, r.fit.rms / units::cm2);
  h += fmt::format("{} Newton iterations, {} factorizations; FE {:.3f} s (assembly {:.3f}, factorization {:.3f}), "
                   "total {:.3f} s\n",
                   r.newton_iterations, r.factorizations, r.seconds, R.stats.assembly_seconds, R.stats.factor_seconds,
                   R.seconds);
  if (!R.vtu_dir.empty()) h += "VTU files and sweep.pvd in " + R.vtu_dir + "\n";
  return h;
}

}  // namespace vasotone::commands
