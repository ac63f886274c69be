#include "runtime/output/run_output.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <sstream>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "common/atomic_file.h"
#include "common/config.h"
#include "common/errors.h"
#include "common/h5.h"
#include "common/h5_image.h"
#include "common/units.h"
#include "runtime/output/columns.h"

namespace vasotone {

namespace {

std::string unit_of(const std::string& key) {
  for (const char* suffix :
       {"_mmHg_s_per_mL", "_mL_per_mmHg", "_mL_per_s", "_mmHg", "_cm2", "_Pa", "_mm", "_min", "_bpm", "_s"})
    if (key.size() > std::string(suffix).size() && key.compare(key.size() - std::string(suffix).size(), std::string::npos, suffix) == 0)
      return std::string(suffix).substr(1);
  return "1";
}

// Failures while writing an output file: an IoError naming the file and the object (common/h5.h).
h5::Report out_report(const std::string& final_path) {
  return {h5::Report::Kind::io, "--out: writing '" + final_path + "' failed at ", " (disk full or not writable?)"};
}

void write_vector(const h5::Group& g, const std::string& name, const std::vector<double>& v) {
  g.write(name, v, {v.size()}).write_attribute("units", unit_of(name), h5::Charset::ascii);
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
  // Per active segment: which local model answers it (issue 26).
  Json own = Json::object();
  for (const auto& m : r.local_models) {
    Json lm = Json::object();
    lm["artery"] = m.artery;
    lm["parameter_hash"] = m.parameter_hash;
    lm["table"] = m.table.empty() ? Json() : Json(m.table);
    lm["source"] = local_source_name(m.source);
    Json seg = Json::object();
    seg["local_model"] = lm;
    own[m.segment] = seg;
  }
  j["segments"] = own;
  Json steps = Json::array();
  for (const auto& s : r.steps) {
    Json js = Json::object();
    js["t_min"] = s.t / units::minute;
    js["heart_rate_bpm"] = s.heart_rate / units::bpm;
    const SegmentStep& a = s.segments.empty() ? SegmentStep{} : s.segments.front();
    for (const auto& c : kSlowColumns) js[c.key] = c.value(a) * c.scale;
    js["iterations"] = s.iterations;
    js["converged"] = s.converged;
    js["local_model"] = local_source_name(a.local_source);
    js["law"] = a.surrogate.law_name();
    js["out_of_range"] = a.out_of_range;
    if (s.segments.size() > 1) {
      Json segs = Json::object();
      for (const auto& seg : s.segments) {
        Json o = Json::object();
        for (const auto& c : kSlowColumns) o[c.key] = c.value(seg) * c.scale;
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

namespace {

// The header line of slow.csv (column names; segment-prefixed when there are several active segments).
std::string csv_header(const ScenarioResult& r) {
  std::string h = "t_min,heart_rate_bpm,iterations";
  const bool prefix = r.active.size() > 1;
  for (const auto& a : r.active)
    for (const auto& c : kSlowColumns) h += "," + (prefix ? a + "." : std::string()) + c.key;
  return h + "\n";
}

// One row of slow.csv (10 significant digits).
std::string csv_row(const ScenarioResult& r, const SlowStep& s) {
  std::ostringstream f;
  f.precision(10);
  f << s.t / units::minute << "," << s.heart_rate / units::bpm << "," << s.iterations;
  for (std::size_t i = 0; i < r.active.size(); ++i)
    for (const auto& c : kSlowColumns) {
      f << ",";
      if (i < s.segments.size()) f << c.value(s.segments[i]) * c.scale;
    }
  f << "\n";
  return f.str();
}

// slow.csv built in memory and written through the AtomicFile (checked writes).
void write_csv(AtomicFile& out, const ScenarioResult& r) {
  std::string f;
  if (!r.complete) f += "# INCOMPLETE RUN: " + r.failure + "\n";
  f += csv_header(r);
  for (const auto& s : r.steps) f += csv_row(r, s);
  out.write(f);
}

// One dataset of /slow, a value per slow step: its group below /slow ("" for /slow itself: the segment's name
// otherwise), its name, and the value of a step. The one list behind results.h5 and its checkpoint.
struct SlowSeries {
  std::string group, name;
  std::function<double(const SlowStep&)> value;
};

std::vector<SlowSeries> slow_series(const ScenarioResult& r) {
  std::vector<SlowSeries> out = {
      {"", "t_min", [](const SlowStep& s) { return s.t / units::minute; }},
      {"", "heart_rate_bpm", [](const SlowStep& s) { return s.heart_rate / units::bpm; }},
      {"", "iterations", [](const SlowStep& s) { return static_cast<double>(s.iterations); }},
      {"", "evaluations", [](const SlowStep& s) { return static_cast<double>(s.evaluations); }}};
  // The Eq. 27 lumen-area law A(p) of every step (pressure-radius curves, Fig. 9 / 15 analogues).
  const struct {
    const char* key;
    double scale;
    double Eq27::*field;
  } coef[] = {{"surrogate_a_cm2", 1 / units::cm2, &Eq27::a},
              {"surrogate_b", 1.0, &Eq27::b},
              {"surrogate_c_mmHg", 1 / units::mmHg, &Eq27::c},
              {"surrogate_d_cm2", 1 / units::cm2, &Eq27::d}};
  for (std::size_t i = 0; i < r.active.size(); ++i) {
    const std::string& g = r.active[i];
    for (const auto& c : kSlowColumns)
      out.push_back({g, c.key, [i, c](const SlowStep& s) {
                       return i < s.segments.size() ? c.value(s.segments[i]) * c.scale : NAN;
                     }});
    for (const auto& c : coef)
      out.push_back({g, c.key, [i, c](const SlowStep& s) {
                       return i < s.segments.size() ? s.segments[i].surrogate.coefficients.*(c.field) * c.scale : NAN;
                     }});
    // 1 where the segment's beat pressure left its law's range (the law extrapolated: surrogate.out_of_range).
    out.push_back({g, "out_of_range", [i](const SlowStep& s) {
                     return i < s.segments.size() && s.segments[i].out_of_range ? 1.0 : 0.0;
                   }});
  }
  return out;
}

std::vector<double> series_values(const SlowSeries& series, const ScenarioResult& r, std::size_t from) {
  std::vector<double> v;
  for (std::size_t k = from; k < r.steps.size(); ++k) v.push_back(series.value(r.steps[k]));
  return v;
}

std::string slow_path(const SlowSeries& series) {
  return "/slow/" + (series.group.empty() ? std::string() : series.group + "/") + series.name;
}

void write_slow_group(const h5::File& file, const ScenarioResult& r, h5::Layout layout) {
  const h5::Group slow = file.create_group("slow");
  for (std::size_t i = 0; i < r.active.size(); ++i) {
    const h5::Group g = slow.create_group(r.active[i]);
    if (i < r.tau_b_segments.size()) g.write_attribute("tau_b_Pa", r.tau_b_segments[i]);
  }
  for (const SlowSeries& series : slow_series(r)) {
    const std::vector<double> v = series_values(series, r, 0);
    file.write(slow_path(series), v, {v.size()}, layout)
        .write_attribute("units", unit_of(series.name), h5::Charset::ascii);
  }
}

// /fast/step_KKKK: the waveforms of slow step k (every segment's p, q, r, tau, R, C over the beat), computed with
// that step's lumen-area laws on the active segments (step_net is the caller's copy of the network).
void write_fast_step(const h5::Group& fast, std::size_t k, const SlowStep& step, Network& step_net) {
  const PeriodicSolution& sol = step.global;
  const std::vector<int> active = step_net.active_segments();
  if (sol.t.empty() || step.segments.size() != active.size()) return;
  for (std::size_t i = 0; i < active.size(); ++i) step_net.set_surrogate(active[i], step.segments[i].surrogate);
  const h5::Group g = fast.create_group(fmt::format("step_{:04d}", k));  // closed at return (runs have thousands)
  g.write_attribute("t_min", step.t / units::minute);
  write_vector(g, "t_s", sol.t);
  for (std::size_t s = 0; s < step_net.segment_names().size(); ++s) {
    const WaveColumns w = waveform_columns(step_net, sol, static_cast<int>(s));
    const h5::Group sg = g.create_group(step_net.segment_names()[s]);
    for (std::size_t c = 0; c < w.size(); ++c) write_vector(sg, kWaveColumns[c].key, w[c]);
  }

}

void write_fast_steps(const h5::Group& fast, const ScenarioResult& r, std::size_t from, const Network& net) {
  Network step_net = net;
  for (std::size_t k = from; k < r.steps.size(); ++k) write_fast_step(fast, k, r.steps[k], step_net);
}

// The root attributes and /parameters of results.h5 (and of its checkpoint).
void write_header(const h5::File& file, const ScenarioResult& r, const Parameters& p) {
  constexpr h5::Charset ascii = h5::Charset::ascii;
  file.write_attribute("scenario", r.name, ascii);
  file.write_attribute("vasotone_version", std::string(VASOTONE_VERSION), ascii);
  file.write_attribute("complete", r.complete ? 1.0 : 0.0);
  file.write_attribute("failure", r.failure, ascii);
  std::string notes;
  for (const auto& n : r.notes) notes += (notes.empty() ? "" : "\n") + n;
  file.write_attribute("notes", notes, ascii);
  file.write_attribute("surrogate_law", std::string(to_string(p.surrogate.law)), ascii);
  file.write_attribute("tau_b_Pa", r.tau_b);
  // The parameter texts as datasets /parameters/canonical and /parameters/json, and as root attributes when
  // they fit the 64 KiB of an attribute (a network of a few hundred segments does not).
  const std::string canonical = parameters_canonical(p, {}), json = parameters_to_json(p).dump(0);
  {
    const h5::Group params = file.create_group("parameters");
    params.write_text("canonical", canonical, ascii);
    params.write_text("json", json, ascii);
  }
  constexpr std::size_t kAttributeMax = 60000;
  file.write_attribute("parameters", canonical.size() < kAttributeMax ? canonical : "(too long: /parameters/canonical)",
                       ascii);
  file.write_attribute("parameters_json", json.size() < kAttributeMax ? json : "{\"see\": \"/parameters/json\"}",
                       ascii);
}

void write_h5(const std::string& tmp, const std::string& final_path, const ScenarioResult& r, const Parameters& p,
              const Network& net) {
  h5::QuietErrors quiet;
  const h5::Handle fapl = in_memory_fapl();
  h5::File file =
      h5::File::create(tmp, out_report(final_path), "--out: cannot create '" + final_path + "'", fapl.get());
  write_header(file, r, p);
  write_slow_group(file, r, {});  // each group is closed when its function returns: only the file is open below
  write_fast_steps(file.create_group("fast"), r, 0, net);
  save_h5_image(file, tmp, final_path);  // built in memory: the disk write is ours, checked byte for byte
  file.close();
}

}  // namespace

RunOutputPaths write_run_outputs(const std::string& dir, const ScenarioResult& r, const Parameters& p,
                                 const Network& net) {
  require_writable_directory(dir, "--out");
  const std::string tag = r.complete ? "" : "-incomplete";
  RunOutputPaths out{dir + "/results" + tag + ".h5", dir + "/slow" + tag + ".csv"};
  // Both files are written whole under temporary names first: either both final names appear or neither.
  AtomicFile h5(out.h5, "--out"), csv(out.csv, "--out");
  write_h5(h5.temp_path(), out.h5, r, p, net);
  write_csv(csv, r);
  h5.commit();
  try {
    csv.commit();
  } catch (const IoError&) {
    std::remove(out.h5.c_str());
    throw;
  }
  // Only now, with the new pair whole under its names, the other pair goes (an earlier run's results, or this
  // run's checkpoints): a run refused before it wrote anything leaves the folder as it was.
  const std::string other = r.complete ? "-incomplete" : "";
  for (const std::string& f : {dir + "/results" + other + ".h5", dir + "/slow" + other + ".csv"}) {
    struct stat st {};
    if (::lstat(f.c_str(), &st) == 0 && (S_ISREG(st.st_mode) || S_ISLNK(st.st_mode))) std::remove(f.c_str());
  }
  // The checkpoint's part files: the pair just written holds every waveform itself.
  const std::string parts = dir + "/results-incomplete.parts";
  struct stat st {};
  if (::lstat(parts.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    std::error_code ec;
    std::filesystem::remove_all(parts, ec);  // links inside are removed, never followed
  }
  return out;
}

RunDirectory::RunDirectory(const std::string& dir) : dir_(dir, "run") {}

namespace {
constexpr const char* kCheckpointFailure = "run still going or killed after slow step ";
constexpr const char* kPartsFolder = "results-incomplete.parts";

std::string step_name(std::size_t k) { return fmt::format("step_{:04d}", k); }

// A folder of ours at `path`: missing (created) or a directory, never a symlink or anything else.
void require_parts_folder(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && !S_ISDIR(st.st_mode))
    throw IoError("--out: '" + path + "' is not a folder of this run's checkpoint (a file or link is there)");
}
}  // namespace

RunCheckpoint::RunCheckpoint(std::string dir, const Parameters& p, const Network& net)
    : dir_(std::move(dir)), p_(p), net_(net) {
  // Found before the work starts: something other than a regular file at the names, or than a folder at parts.
  require_regular_target(dir_ + "/results-incomplete.h5", "--out");
  require_regular_target(dir_ + "/slow-incomplete.csv", "--out");
  require_parts_folder(dir_ + "/" + kPartsFolder);
}

void RunCheckpoint::close() { csv_.close(); }

// The new steps' waveforms as one part file, written whole under a temporary name and renamed (never changed
// afterwards): parts/part_NNNN.h5 with a group step_KKKK per new step.
std::string RunCheckpoint::write_part(const ScenarioResult& so_far) {
  const std::string folder = dir_ + "/" + kPartsFolder;
  require_parts_folder(folder);
  std::error_code ec;
  std::filesystem::create_directory(folder, ec);
  const std::string name = fmt::format("part_{:04d}.h5", parts_++);
  const std::string path = folder + "/" + name;
  AtomicFile out(path, "--out");
  {
    h5::QuietErrors quiet;
    const h5::Handle fapl = in_memory_fapl();
    h5::File file = h5::File::create(out.temp_path(), out_report(path), "--out: cannot create '" + path + "'", fapl.get());
    write_fast_steps(file, so_far, written_, net_);
    save_h5_image(file, out.temp_path(), path);
    file.close();
  }
  out.commit();
  return std::string(kPartsFolder) + "/" + name;
}

// results-incomplete.h5, written whole (in memory, then renamed): the header, /slow of every step so far
// (small: about 200 bytes a step) and /fast/step_KKKK as external links into the part files.
void RunCheckpoint::write_master(const ScenarioResult& head) {
  const std::string path = dir_ + "/results-incomplete.h5";
  AtomicFile out(path, "--out");
  {
    h5::QuietErrors quiet;
    const h5::Handle fapl = in_memory_fapl();
    h5::File file = h5::File::create(out.temp_path(), out_report(path), "--out: cannot create '" + path + "'", fapl.get());
    write_header(file, head, p_);
    write_slow_group(file, head, {});
    const h5::Group fast = file.create_group("fast");
    for (std::size_t k = 0; k < part_of_step_.size(); ++k)
      if (!part_of_step_[k].empty()) fast.link_external(step_name(k), part_of_step_[k], "/" + step_name(k));
    save_h5_image(file, out.temp_path(), path);
    file.close();
  }
  out.commit();
}

void RunCheckpoint::append(const ScenarioResult& so_far) {
  if (so_far.steps.empty() || so_far.steps.size() == written_) return;
  ScenarioResult head = so_far;
  head.complete = false;
  head.failure = kCheckpointFailure + std::to_string(so_far.steps.size() - 1) + " (a checkpoint of a running vasotone)";
  // The part first, then the master that links it: a kill between the two leaves the previous master whole.
  const std::string part = write_part(head);
  for (std::size_t k = written_; k < head.steps.size(); ++k)
    part_of_step_.push_back(head.steps[k].global.t.empty() ? std::string() : part);
  write_master(head);
  std::string rows;
  for (std::size_t k = written_; k < head.steps.size(); ++k) rows += csv_row(head, head.steps[k]);
  if (!csv_.is_open()) {
    // The first checkpoint: the CSV whole under its name (then only appended), the earlier complete pair gone.
    write_file_atomically(dir_ + "/slow-incomplete.csv", "--out",
                          "# INCOMPLETE RUN: run still going or killed after its last row (a checkpoint of a running "
                          "vasotone)\n" + csv_header(head) + rows);
    csv_ = AppendFile(dir_ + "/slow-incomplete.csv", "--out");
    for (const std::string& f : {dir_ + "/results.h5", dir_ + "/slow.csv"}) {
      struct stat st {};
      if (::lstat(f.c_str(), &st) == 0 && (S_ISREG(st.st_mode) || S_ISLNK(st.st_mode))) std::remove(f.c_str());
    }
  } else {
    csv_.append(rows);
  }
  written_ = head.steps.size();
}

}  // namespace vasotone
