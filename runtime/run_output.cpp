#include "runtime/run_output.h"

#include <hdf5.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/config.h"
#include "common/errors.h"
#include "common/units.h"

namespace vasotone {

namespace {

struct Column {
  const char* key;
  double scale;  // SI -> output unit
  double SegmentStep::*field;
};
const Column kColumns[] = {
    {"p_mean_mmHg", 1 / units::mmHg, &SegmentStep::p_mean},
    {"pulse_pressure_mmHg", 1 / units::mmHg, &SegmentStep::pulse_pressure},
    {"tawss_Pa", 1.0, &SegmentStep::tawss},
    {"r_mean_mm", 1 / units::mm, &SegmentStep::r_mean},
    {"r_unloaded_mm", 1 / units::mm, &SegmentStep::r_unloaded},
    {"no_endothelial_ratio", 1.0, &SegmentStep::no_endothelial_ratio},
    {"no_media_mean_ratio", 1.0, &SegmentStep::no_media_mean_ratio},
    {"ros_media_mean_ratio", 1.0, &SegmentStep::ros_media_mean_ratio},
    {"lambda_a_media_mean", 1.0, &SegmentStep::lambda_a_media_mean},
    {"R_mmHg_s_per_mL", 1 / units::mmHg_s_per_mL, &SegmentStep::R_mean},
    {"C_mL_per_mmHg", 1 / units::mL_per_mmHg, &SegmentStep::C_mean},
};

std::string unit_of(const std::string& key) {
  for (const char* suffix :
       {"_mmHg_s_per_mL", "_mL_per_mmHg", "_mL_per_s", "_mmHg", "_cm2", "_Pa", "_mm", "_min", "_bpm", "_s"})
    if (key.size() > std::string(suffix).size() && key.compare(key.size() - std::string(suffix).size(), std::string::npos, suffix) == 0)
      return std::string(suffix).substr(1);
  return "1";
}

void set_string_attribute(hid_t obj, const char* name, const std::string& value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.empty() ? 1 : value.size());
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t attr = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, type, value.empty() ? "" : value.c_str());
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}
void set_double_attribute(hid_t obj, const char* name, double value) {
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t attr = H5Acreate2(obj, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(attr);
  H5Sclose(space);
}
void write_vector(hid_t group, const std::string& name, const std::vector<double>& v) {
  const hsize_t n = v.size();
  hid_t space = H5Screate_simple(1, &n, nullptr);
  hid_t ds = H5Dcreate2(group, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (ds < 0) throw SolverError("HDF5: cannot create dataset " + name);
  if (n) H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  set_string_attribute(ds, "units", unit_of(name));
  H5Dclose(ds);
  H5Sclose(space);
}

}  // namespace

Json scenario_json(const ScenarioResult& r, const Parameters& p) {
  Json j = Json::object();
  j["scenario"] = r.name;
  j["tau_b_Pa"] = r.tau_b;
  j["complete"] = r.complete;
  if (!r.complete) j["failure"] = r.failure;
  j["notes"] = Json::array();
  for (const auto& n : r.notes) j["notes"].push_back(Json(n));
  j["active_segments"] = Json::array();
  for (const auto& a : r.active) j["active_segments"].push_back(Json(a));
  if (r.active.size() > 1 && r.tau_b_segments.size() == r.active.size()) {
    Json tb = Json::object();
    for (std::size_t i = 0; i < r.active.size(); ++i) tb[r.active[i]] = r.tau_b_segments[i];
    j["tau_b_segments_Pa"] = tb;
  }
  Json steps = Json::array();
  for (const auto& s : r.steps) {
    Json js = Json::object();
    js["t_min"] = s.t / units::minute;
    js["heart_rate_bpm"] = s.heart_rate / units::bpm;
    const SegmentStep& a = s.segments.empty() ? SegmentStep{} : s.segments.front();
    for (const auto& c : kColumns) js[c.key] = a.*(c.field) * c.scale;
    js["iterations"] = s.iterations;
    js["converged"] = s.converged;
    js["local_model"] = local_source_name(a.local_source);
    js["law"] = a.surrogate.law_name();
    js["out_of_range"] = a.out_of_range;
    if (s.segments.size() > 1) {
      Json segs = Json::object();
      for (const auto& seg : s.segments) {
        Json o = Json::object();
        for (const auto& c : kColumns) o[c.key] = seg.*(c.field) * c.scale;
        o["local_model"] = local_source_name(seg.local_source);
        o["out_of_range"] = seg.out_of_range;
        segs[seg.segment] = o;
      }
      js["segments"] = segs;
    }
    steps.push_back(js);
  }
  j["steps"] = steps;
  (void)p;
  return j;
}

RunOutputPaths write_run_outputs(const std::string& dir, const ScenarioResult& r, const Parameters& p,
                                 const Network& net) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("--out: cannot create directory '" + dir + "': " + ec.message());
  const std::string tag = r.complete ? "" : "-incomplete";
  RunOutputPaths out{dir + "/results" + tag + ".h5", dir + "/slow" + tag + ".csv"};

  // CSV of the slow-time series.
  {
    const std::string tmp = out.csv + ".partial";
    std::ofstream f(tmp);
    if (!f) throw InputError("--out: cannot write '" + out.csv + "'");
    if (!r.complete) f << "# INCOMPLETE RUN: " << r.failure << "\n";
    f << "t_min,heart_rate_bpm,iterations";
    const bool prefix = r.active.size() > 1;
    for (const auto& a : r.active)
      for (const auto& c : kColumns) f << "," << (prefix ? a + "." : "") << c.key;
    f << "\n";
    f.precision(10);
    for (const auto& s : r.steps) {
      f << s.t / units::minute << "," << s.heart_rate / units::bpm << "," << s.iterations;
      for (std::size_t i = 0; i < r.active.size(); ++i)
        for (const auto& c : kColumns) {
          f << ",";
          if (i < s.segments.size()) f << s.segments[i].*(c.field) * c.scale;
        }
      f << "\n";
    }
    f.close();
    if (!f || std::rename(tmp.c_str(), out.csv.c_str()) != 0) {
      std::remove(tmp.c_str());
      throw InputError("--out: writing '" + out.csv + "' failed");
    }
  }

  // HDF5: attributes, /slow series per active segment, /fast waveforms per slow step.
  const std::string tmp = out.h5 + ".partial";
  hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) throw InputError("--out: cannot create '" + out.h5 + "'");
  set_string_attribute(file, "scenario", r.name);
  set_string_attribute(file, "vasotone_version", VASOTONE_VERSION);
  set_double_attribute(file, "complete", r.complete ? 1.0 : 0.0);
  set_string_attribute(file, "failure", r.failure);
  {
    std::string notes;
    for (const auto& n : r.notes) notes += (notes.empty() ? "" : "\n") + n;
    set_string_attribute(file, "notes", notes);
    set_string_attribute(file, "surrogate_law", p.surrogate.law);
  }
  set_double_attribute(file, "tau_b_Pa", r.tau_b);
  set_string_attribute(file, "parameters", parameters_canonical(p, {}));
  set_string_attribute(file, "parameters_json", parameters_to_json(p).dump(0));
  {
    hid_t slow = H5Gcreate2(file, "slow", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    std::vector<double> t, hr, it;
    for (const auto& s : r.steps) {
      t.push_back(s.t / units::minute);
      hr.push_back(s.heart_rate / units::bpm);
      it.push_back(s.iterations);
    }
    write_vector(slow, "t_min", t);
    write_vector(slow, "heart_rate_bpm", hr);
    write_vector(slow, "iterations", it);
    std::vector<double> ev;
    for (const auto& s : r.steps) ev.push_back(s.evaluations);
    write_vector(slow, "evaluations", ev);
    for (std::size_t i = 0; i < r.active.size(); ++i) {
      hid_t g = H5Gcreate2(slow, r.active[i].c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      if (i < r.tau_b_segments.size()) set_double_attribute(g, "tau_b_Pa", r.tau_b_segments[i]);
      for (const auto& c : kColumns) {
        std::vector<double> v;
        for (const auto& s : r.steps) v.push_back(i < s.segments.size() ? s.segments[i].*(c.field) * c.scale : NAN);
        write_vector(g, c.key, v);
      }
      // The Eq. 27 lumen-area law A(p) of every step (pressure-radius curves, Fig. 9 / 15 analogues).
      const struct {
        const char* key;
        double scale;
        double Surrogate::*field;
      } coef[] = {{"surrogate_a_cm2", 1 / units::cm2, &Surrogate::a},
                  {"surrogate_b", 1.0, &Surrogate::b},
                  {"surrogate_c_mmHg", 1 / units::mmHg, &Surrogate::c},
                  {"surrogate_d_cm2", 1 / units::cm2, &Surrogate::d}};
      for (const auto& c : coef) {
        std::vector<double> v;
        for (const auto& s : r.steps) v.push_back(i < s.segments.size() ? s.segments[i].surrogate.*(c.field) * c.scale : NAN);
        write_vector(g, c.key, v);
      }
      // 1 where the segment's beat pressure left its law's range (the law extrapolated: surrogate.out_of_range).
      std::vector<double> outside;
      for (const auto& s : r.steps) outside.push_back(i < s.segments.size() && s.segments[i].out_of_range ? 1.0 : 0.0);
      write_vector(g, "out_of_range", outside);
      H5Gclose(g);
    }
    H5Gclose(slow);
  }
  {
    hid_t fast = H5Gcreate2(file, "fast", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    // The waveforms of a step need that step's lumen-area laws on the active segments.
    Network step_net = net;
    const std::vector<int> active = net.active_segments();
    for (std::size_t k = 0; k < r.steps.size(); ++k) {
      const PeriodicSolution& sol = r.steps[k].global;
      if (sol.t.empty() || r.steps[k].segments.size() != active.size()) continue;
      for (std::size_t i = 0; i < active.size(); ++i) step_net.set_surrogate(active[i], r.steps[k].segments[i].surrogate);
      char name[32];
      std::snprintf(name, sizeof name, "step_%04zu", k);
      hid_t g = H5Gcreate2(fast, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      set_double_attribute(g, "t_min", r.steps[k].t / units::minute);
      write_vector(g, "t_s", sol.t);
      for (std::size_t s = 0; s < net.segment_names().size(); ++s) {
        std::vector<double> pp, qq, rr, tt, RR, CC;
        for (std::size_t n = 0; n < sol.t.size(); ++n) {
          const SegmentState st = step_net.segment_state(static_cast<int>(s), sol.y[n], sol.f[n]);
          pp.push_back(st.p / units::mmHg);
          qq.push_back(st.q / units::mL_per_s);
          rr.push_back(st.radius / units::mm);
          tt.push_back(st.tau);
          RR.push_back(st.resistance / units::mmHg_s_per_mL);
          CC.push_back(st.compliance / units::mL_per_mmHg);
        }
        hid_t sg = H5Gcreate2(g, net.segment_names()[s].c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        write_vector(sg, "p_mmHg", pp);
        write_vector(sg, "q_mL_per_s", qq);
        write_vector(sg, "r_mm", rr);
        write_vector(sg, "tau_Pa", tt);
        write_vector(sg, "R_mmHg_s_per_mL", RR);
        write_vector(sg, "C_mL_per_mmHg", CC);
        H5Gclose(sg);
      }
      H5Gclose(g);
    }
    H5Gclose(fast);
  }
  if (H5Fclose(file) < 0 || std::rename(tmp.c_str(), out.h5.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError("--out: writing '" + out.h5 + "' failed");
  }
  return out;
}

}  // namespace vasotone
