// `vasotone local sweep` — pressure sweep of the FE cross-section and its Eq. 27 fit (issue 3; paper
// Sect. 2.3, 2.4.1, Fig. 4 / Table 4 runs).
//
//   vasotone local sweep [--lambda-a X] [--vtu DIR] [--config F] [--set k=v ...] [--json]
//
// --lambda-a imposes a uniform SMC active stretch in the healthy media with lambda_s from Eq. 26
// (default: tone.lambda_basal). The element state is built by one function, sweep_element_state(), so
// other state sources (e.g. the chemistry's NO field) plug in there.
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
#include "offline/fe/cross_section_model.h"
#include "offline/sweep/pressure_sweep.h"
#include "offline/sweep/vtu.h"
#include "runtime/cli/commands.h"

namespace vasotone::cli {

namespace {

struct SweepOptions {
  double lambda_a = std::numeric_limits<double>::quiet_NaN();  // NaN: tone.lambda_basal
  std::string vtu_dir;
};

// The per-element inelastic state of the sweep and how it was chosen (for the output).
struct SweepState {
  std::vector<offline::InelasticState> state;
  Json description = Json::object();
  std::string summary;
};

SweepState sweep_element_state(const Parameters& p, const offline::CrossSectionModel& model, const SweepOptions& o) {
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

}  // namespace

void register_local_sweep(CLI::App* local) {
  auto* sub = local->add_subcommand("sweep", "pressure sweep of the FE cross-section and its Eq. 27 fit");
  static CommonOptions o;
  static SweepOptions so;
  add_common_options(sub, o);
  sub->add_option("--lambda-a", so.lambda_a,
                  "uniform SMC active stretch in the healthy media, lambda_s from Eq. 26 (default: tone.lambda_basal)");
  sub->add_option("--vtu", so.vtu_dir, "write the deformed mesh at every sweep pressure to DIR (VTU + sweep.pvd)");
  sub->callback([] {
    using Clock = std::chrono::steady_clock;
    const auto t_start = Clock::now();
    const Parameters p = o.load();
    offline::CrossSectionModel model(p);
    const SweepState st = sweep_element_state(p, model, so);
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
    if (!vtu_files.empty()) {
      // ParaView collection: "time" = lumen pressure in mmHg.
      const std::string pvd = (std::filesystem::path(so.vtu_dir) / "sweep.pvd").string();
      std::ofstream f(pvd);
      if (!f) throw InputError("--vtu: cannot write '" + pvd + "'");
      f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
      for (const auto& [pm, name] : vtu_files)
        f << "    <DataSet timestep=\"" << pm << "\" part=\"0\" file=\"" << name << "\"/>\n";
      f << "  </Collection>\n</VTKFile>\n";
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
    const Surrogate& s = r.fit.surrogate;
    const auto& stats = model.stats();

    Json j = Json::object();
    j["pressure_mmHg"] = vector_json(r.pressure, units::mmHg);
    j["area_cm2"] = vector_json(r.area, units::cm2);
    std::vector<double> radius, fitted;
    for (std::size_t k = 0; k < r.area.size(); ++k) {
      radius.push_back(std::sqrt(r.area[k] / units::pi));  // Sect. 2.2.1: r = (A / pi)^(1/2)
      fitted.push_back(s.area(r.pressure[k]));
    }
    j["radius_mm"] = vector_json(radius, units::mm);
    j["fit_area_cm2"] = vector_json(fitted, units::cm2);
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
    j["state"] = st.description;
    j["shape"] = p.geometry.shape;
    j["calcified"] = p.calcification.enabled;
    j["elements"] = model.mesh().num_elements();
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
    j["seconds"] = seconds;
    if (!so.vtu_dir.empty()) j["vtu_dir"] = so.vtu_dir;
    j["parameters"] = parameters_to_json(p);

    std::string human;
    char buf[256];
    std::snprintf(buf, sizeof buf, "local sweep: %s geometry%s, %d elements, %s\n", p.geometry.shape.c_str(),
                  p.calcification.enabled ? " with calcification" : "", model.mesh().num_elements(), st.summary.c_str());
    human += buf;
    human += "  p [mmHg]   A [cm^2]   r [mm]   Eq.27 A [cm^2]\n";
    for (std::size_t k = 0; k < r.area.size(); ++k) {
      std::snprintf(buf, sizeof buf, "  %8.2f   %8.5f   %6.4f   %8.5f\n", r.pressure[k] / units::mmHg, r.area[k] / units::cm2,
                    radius[k] / units::mm, fitted[k] / units::cm2);
      human += buf;
    }
    std::snprintf(buf, sizeof buf, "Eq. 27 fit: a = %.4f cm^2, b = %.4f, c = %.4f mmHg, d = %.4f cm^2 (rms %.2e cm^2)\n",
                  s.a / units::cm2, s.b, s.c / units::mmHg, s.d / units::cm2, r.fit.rms / units::cm2);
    human += buf;
    std::snprintf(buf, sizeof buf,
                  "%d Newton iterations, %d factorizations; FE %.3f s (assembly %.3f, factorization %.3f), total %.3f s\n",
                  r.newton_iterations, r.factorizations, r.seconds, stats.assembly_seconds, stats.factor_seconds, seconds);
    human += buf;
    if (!so.vtu_dir.empty()) human += "VTU files and sweep.pvd in " + so.vtu_dir + "\n";
    emit(o, j, human);
  });
}

}  // namespace vasotone::cli
