#include "common/config.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "common/input_file.h"
#include "common/schema_toml.h"

namespace vasotone {

namespace {

// apply_override with the place an assignment came from: `source` names it in every message (a config file's
// "FILE: network.segments.NAME.SECTION.key", a segment's key); empty: a --set, named "--set ASSIGNMENT" (probe
// 2026-12-25, D12: a config file's inline artery keys were reported as "--set SECTION.key=value").
void apply_assignment(Parameters& p, const std::string& assignment, const std::string& source);

// A segment's length_cm not given on a network file: the file's vessel_length answers, so the canonical text and
// the JSON leave the key out (re-reading them gives the same default).
bool length_from_file(const NetworkParams& net, const SegmentParams& seg, const std::string& key) {
  return key == "length_cm" && !net.file.empty() && !seg.length_given;
}

std::string local_sections_text() {
  std::string out;
  for (const auto& sec : local_model_sections()) out += (out.empty() ? "" : ", ") + sec;
  return out;
}

// A TOML value as the text of a `--set` value (strings quoted, arrays bracketed).
std::string toml_value_text(const toml::node& node) {
  std::ostringstream os;
  node.visit([&os](const auto& v) { os << v; });
  return os.str();
}

// [network.segments.NAME.SECTION] of an active segment's own artery: each key becomes an override
// "SECTION.key=value", checked here (key, type, range) on a scratch copy so the error names the segment's key.
void apply_segment_section(SegmentParams& seg, const std::string& section, const toml::table& t,
                           const std::string& where) {
  for (const auto& [k, node] : t) {
    const std::string key(k.str());
    if (node.is_table() || node.is_array_of_tables())
      throw InputError(where + "." + sanitised_excerpt(key) + ": expected a value (a local-model key of [" + section + "])");
    const std::string assignment = section + "." + key + "=" + toml_value_text(node);
    Parameters scratch;
    apply_assignment(scratch, assignment, where + "." + sanitised_excerpt(key));
    seg.local_overrides.push_back(assignment);
  }
}

// A network file replaces the TOML network: its segments (those with a `from` node, the defaults among them) go;
// segments listed after it name the file's active vessels.
void drop_toml_segments(NetworkParams& net) {
  for (auto it = net.segments.begin(); it != net.segments.end();) it = it->second.from.empty() ? std::next(it) : net.segments.erase(it);
}

void apply_segment(SegmentParams& seg, const toml::table& t, const std::string& where) {
  auto keys = describe_segment(seg);
  for (const auto& [k, node] : t) {
    const std::string key(k.str());
    if (key == "local") {
      const auto* text = node.as_string();
      if (!text || text->get().empty()) throw InputError(where + ".local: expected a file name (an artery TOML)");
      seg.local = text->get();
      continue;
    }
    if (is_local_model_section(key)) {
      const auto* sub = node.as_table();
      if (!sub)
        throw InputError(where + "." + key + ": expected a table of [" + key + "] keys (the segment's own artery)");
      apply_segment_section(seg, key, *sub, where + "." + key);
      continue;
    }
    const KeySpec* s = find_key(keys, key);
    if (!s)
      throw InputError(where + "." + sanitised_excerpt(key) + ": unknown key (known: " + key_names(keys) +
                       ", local, and tables of the local-model sections " + local_sections_text() + ")");
    set_key(*s, node, where + "." + key);
    if (key == "length_cm") seg.length_given = true;
  }
}

void apply_table(Parameters& p, const toml::table& root, const std::string& origin) {
  auto sections = describe_sections(p);
  for (const auto& [sk, snode] : root) {
    const std::string section(sk.str());
    const auto* table = snode.as_table();
    if (!table) throw InputError(origin + ": " + section + ": expected a [" + section + "] table");
    std::vector<KeySpec>* keys = nullptr;
    for (auto& [name, ks] : sections)
      if (name == section) keys = &ks;
    if (!keys) {
      std::string known;
      for (auto& [name, ks] : sections) known += (known.empty() ? "" : ", ") + name;
      throw InputError(origin + ": unknown section [" + sanitised_excerpt(section) + "] (known: " + known + ")");
    }
    bool replaced_segments = false;
    for (const auto& [k, node] : *table) {
      const std::string key(k.str());
      const std::string where = origin + ": " + section + "." + sanitised_excerpt(key);  // content: short, printable
      if (section == "network" && key == "segments") {
        const auto* segs = node.as_table();
        if (!segs) throw InputError(where + ": expected [network.segments.NAME] tables");
        if (!replaced_segments) {  // a config that lists segments defines the whole network
          p.network.segments.clear();
          replaced_segments = true;
        }
        for (const auto& [nk, snode2] : *segs) {
          const std::string name(nk.str());
          const auto* st = snode2.as_table();
          if (!st) throw InputError(where + "." + name + ": expected a table");
          SegmentParams seg;
          seg.name = name;
          seg.length = p.geometry.length;
          apply_segment(seg, *st, where + "." + name);
          p.network.segments[name] = seg;
        }
        continue;
      }
      const KeySpec* s = find_key(*keys, key);
      if (!s) throw InputError(where + ": unknown key (known: " + key_names(*keys) + ")");
      set_key(*s, node, where);
      if (section == "network" && key == "file") drop_toml_segments(p.network);
    }
  }
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  const auto b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

}  // namespace

void apply_toml_text(Parameters& p, const std::string& text, const std::string& origin) {
  apply_table(p, parse_toml_document(text, origin), origin);
}

void apply_override(Parameters& p, const std::string& assignment) { apply_assignment(p, assignment, ""); }

namespace {
void apply_assignment(Parameters& p, const std::string& assignment, const std::string& source) {
  const auto eq = assignment.find('=');
  const std::string where = source.empty() ? "--set " + assignment : source;
  if (eq == std::string::npos) throw InputError(where + ": expected section.key=value");
  const std::string path = trim(assignment.substr(0, eq));
  const std::string value = trim(assignment.substr(eq + 1));
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  if (parts.size() < 2 || value.empty()) throw InputError(where + ": expected section.key=value");
  for (const auto& part : parts)
    if (part.empty()) throw InputError(where + ": empty name in '" + path + "'");

  // The value as TOML; a bare word is taken as a string.
  const toml::table parsed = parse_toml_value(value, where);
  const toml::node& node = toml_value_node(parsed);

  const bool segment_local = parts.size() == 5 && is_local_model_section(parts[3]);
  if (parts[0] == "network" && (parts.size() == 4 || segment_local) && parts[1] == "segments") {
    auto it = p.network.segments.find(parts[2]);
    if (it == p.network.segments.end()) {
      SegmentParams seg;
      seg.name = parts[2];
      seg.length = p.geometry.length;
      it = p.network.segments.emplace(parts[2], seg).first;
    }
    if (segment_local) {  // network.segments.NAME.SECTION.key=value: the segment's own artery
      const std::string assignment = parts[3] + "." + parts[4] + "=" + value;
      Parameters scratch;
      apply_assignment(scratch, assignment, where);
      it->second.local_overrides.push_back(assignment);
      return;
    }
    if (parts[3] == "local") {
      const auto* text = node.as_string();
      if (!text || text->get().empty()) throw InputError(where + ": expected a file name (an artery TOML)");
      it->second.local = text->get();
      return;
    }
    auto keys = describe_segment(it->second);
    const KeySpec* s = find_key(keys, parts[3]);
    if (!s) throw InputError(where + ": unknown key '" + parts[3] + "' (known: " + key_names(keys) + ")");
    set_key(*s, node, source.empty() ? "--set " + path : source);
    if (parts[3] == "length_cm") it->second.length_given = true;
    return;
  }
  if (parts.size() != 2) throw InputError(where + ": expected section.key=value");
  auto sections = describe_sections(p);
  for (auto& [name, keys] : sections) {
    if (name != parts[0]) continue;
    const KeySpec* s = find_key(keys, parts[1]);
    if (!s) throw InputError(where + ": unknown key '" + parts[1] + "' in [" + name + "] (known: " + key_names(keys) + ")");
    set_key(*s, node, source.empty() ? "--set " + path : source);
    if (name == "network" && parts[1] == "file") drop_toml_segments(p.network);
    return;
  }
  throw InputError(where + ": unknown section '" + parts[0] + "'");
}
}  // namespace

namespace {
// A relative file name given in the config file at config_path, as a path from the working directory.
std::string relative_to(const std::string& config_path, const std::string& name) {
  if (name.empty() || name[0] == '/') return name;
  const auto slash = config_path.find_last_of('/');
  return slash == std::string::npos ? name : config_path.substr(0, slash + 1) + name;
}

void apply_config_file(Parameters& p, const std::string& config_path) {
  const std::string waveform_before = p.heart.waveform_csv, network_file_before = p.network.file;
  std::map<std::string, std::string> local_before;
  for (const auto& [name, seg] : p.network.segments) local_before[name] = seg.local;
  apply_table(p, read_toml_document(config_path, "config file"), config_path);
  // A waveform, network or artery file named in a config file is relative to that file.
  if (p.heart.waveform_csv != waveform_before) p.heart.waveform_csv = relative_to(config_path, p.heart.waveform_csv);
  if (p.network.file != network_file_before) p.network.file = relative_to(config_path, p.network.file);
  for (auto& [name, seg] : p.network.segments) {
    const auto before = local_before.find(name);
    if (before == local_before.end() || before->second != seg.local) seg.local = relative_to(config_path, seg.local);
  }
}
}  // namespace

namespace {
// An artery file: local-model sections only (an artery cannot change the network, the heart or the coupling).
void apply_artery_file(Parameters& q, const std::string& path, const std::string& where) {
  const toml::table root = read_toml_document(path, where);
  for (const auto& [sk, node] : root) {
    const std::string section(sk.str());
    if (!is_local_model_section(section))
      throw InputError(path + " (" + where + "): [" + section + "] is not a local-model section (an artery file sets " +
                       local_sections_text() + ")");
  }
  apply_table(q, root, path);
}
}  // namespace

Parameters segment_parameters(const Parameters& p, const std::string& segment) {
  const auto it = p.network.segments.find(segment);
  if (it == p.network.segments.end()) throw InputError("segment_parameters: no segment '" + segment + "'");
  const SegmentParams& s = it->second;
  if (s.local.empty() && s.local_overrides.empty()) return p;
  const std::string where = "network.segments." + segment;
  Parameters q = p;
  if (!s.local.empty()) apply_artery_file(q, s.local, where + ".local");
  for (const auto& a : s.local_overrides) apply_assignment(q, a, where + "." + a.substr(0, a.find('=')));
  try {
    validate(q);
  } catch (const InputError& e) {
    throw InputError(where + " (its own artery" + (s.local.empty() ? "" : " " + s.local) + "): " + e.what());
  }
  return q;
}

void check_segment_arteries(const Parameters& p) {
  for (const auto& [name, seg] : p.network.segments) {
    if (seg.local.empty() && seg.local_overrides.empty()) continue;
    if (!seg.active)
      throw InputError("network.segments." + name + ": an artery (local, [network.segments." + name +
                       ".SECTION]) is for active segments only (set active = true)");
    (void)segment_parameters(p, name);  // reads and checks the artery file now, before anything runs
  }
}

namespace {
// An active segment without length_cm takes its own artery's geometry.length_cm (its `local` file and overrides
// over the run's [geometry]), whatever order the config files and --set came in (before: the [geometry] value
// in force when the segment was first named, so `--set geometry.length_cm` after the network had no effect). On a
// network file the file's vessel_length comes first (runtime/global/file_network.h); this is its fallback.
void resolve_segment_lengths(Parameters& p) {
  for (auto& [name, seg] : p.network.segments)
    if (seg.active && !seg.length_given) seg.length = segment_parameters(p, name).geometry.length;
}
}  // namespace

void refuse_segment_arteries(const Parameters& p, const std::string& command) {
  for (const auto& [name, seg] : p.network.segments) {
    if (seg.local.empty() && seg.local_overrides.empty()) continue;
    const std::string key = seg.local_overrides.empty()
                                ? "local"
                                : seg.local_overrides.front().substr(0, seg.local_overrides.front().find('='));
    throw InputError("network.segments." + name + "." + key + ": a segment's own artery applies to `run` only; " +
                     command + " computes one wall: give the local-model keys without the segment prefix (--set " +
                     "SECTION.key=value, or --config ARTERY.toml)");
  }
}

void check_segment_pathologies(const Parameters& p) {
  for (const auto& [name, seg] : p.network.segments)
    if (seg.active && seg.pathology != Pathology::Calcified && segment_parameters(p, name).calcification.enabled)
      throw InputError("network.segments." + name +
                       ": calcification.enabled = true has no effect on a study, where each active segment's "
                       "pathology decides: give network.segments." + name + ".pathology = \"calcified\"");
}

std::string segment_artery(const SegmentParams& s) {
  std::string name = "default";
  if (!s.local.empty()) name = std::filesystem::path(s.local).stem().string();
  if (!s.local_overrides.empty()) name += " + " + std::to_string(s.local_overrides.size()) + " override(s)";
  return name;
}

Parameters load_parameters(const std::string& config_path, const std::vector<std::string>& overrides) {
  return load_parameters(config_path.empty() ? std::vector<std::string>{} : std::vector<std::string>{config_path},
                         overrides);
}

Parameters load_parameters(const std::vector<std::string>& config_paths, const std::vector<std::string>& overrides) {
  Parameters p;
  std::string origin;
  for (const auto& path : config_paths) {
    apply_config_file(p, path);
    origin += (origin.empty() ? "" : " + ") + path;
  }
  for (const auto& o : overrides) apply_override(p, o);
  try {
    validate(p);
    check_segment_arteries(p);
    resolve_segment_lengths(p);
  } catch (const InputError& e) {  // a combination of keys is wrong: say where they came from
    if (origin.empty()) throw;
    throw InputError(origin + (overrides.empty() ? "" : " (with --set)") + ": " + e.what());
  }
  return p;
}

Json parameters_to_json(const Parameters& p_in) {
  Parameters p = p_in;  // describe() binds pointers to a mutable instance
  Json out = Json::object();
  for (auto& [name, keys] : describe_sections(p)) {
    Json sec = Json::object();
    for (const auto& k : keys) sec[k.name] = key_json(k);
    if (name == "network") {
      Json segs = Json::object();
      for (auto& [sname, seg] : p.network.segments) {
        Json js = Json::object();
        for (const auto& k : describe_segment(seg))
          if (!length_from_file(p.network, seg, k.name)) js[k.name] = key_json(k);
        if (!seg.local.empty()) js["local"] = Json(seg.local);
        if (!seg.local_overrides.empty()) {
          Json ov = Json::array();
          for (const auto& a : seg.local_overrides) ov.push_back(Json(a));
          js["local_overrides"] = ov;
        }
        segs[sname] = js;
      }
      sec["segments"] = segs;
    }
    out[name] = sec;
  }
  const DerivedParams d = p.derived();
  Json dj = Json::object();
  dj["ros_basal_concentration_nM"] = d.ros_basal_concentration / units::nM;
  dj["ros_basal_production_nM_per_s"] = d.ros_basal_production / units::nM_per_s;
  dj["a_lambda"] = d.a_lambda;
  dj["b_lambda"] = d.b_lambda;
  dj["c_lambda"] = d.c_lambda;
  dj["endothelial_slope_nM_per_s_per_Pa"] = d.endothelial_slope / units::nM_per_s_per_Pa;
  dj["cardiac_output_L_per_min"] = p.heart.stroke_volume * p.heart.rate * 60.0 / units::L;
  out["derived"] = dj;
  return out;
}

std::string parameters_canonical(const Parameters& p_in, const std::vector<std::string>& wanted) {
  Parameters p = p_in;
  std::string out;
  for (auto& [name, keys] : describe_sections(p)) {
    bool take = wanted.empty();
    for (const auto& w : wanted) take = take || w == name;
    if (!take) continue;
    for (const auto& k : keys) out += name + "." + k.name + "=" + key_text(k) + "\n";
    if (name == "network")
      for (auto& [sname, seg] : p.network.segments) {
        for (const auto& k : describe_segment(seg))
          if (!length_from_file(p.network, seg, k.name))
            out += "network.segments." + sname + "." + k.name + "=" + key_text(k) + "\n";
        if (!seg.local.empty()) out += "network.segments." + sname + ".local=\"" + seg.local + "\"\n";
        for (const auto& a : seg.local_overrides) out += "network.segments." + sname + "." + a + "\n";
      }
  }
  return out;
}

std::string parameters_markdown() {
  Parameters p;
  std::string md =
      "# Parameters\n\n"
      "Generated by `vasotone params --markdown`; a test keeps this file equal to that output.\n"
      "Every key below can be set in a TOML config file (`[section]` then `key = value`) or on the command line\n"
      "with `--set section.key=value`. Key names carry the unit the config uses; vasotone converts to SI once,\n"
      "when it reads them. Unknown keys, wrong types, non-finite or out-of-range values are errors (exit 2).\n"
      "The corrections to the printed paper are explained in [model.md](model.md).\n\n";
  for (auto& [name, keys] : describe_sections(p)) {
    md += "## [" + name + "]\n\n| key | default | allowed | meaning | source |\n|---|---|---|---|---|\n";
    for (const auto& k : keys) {
      const std::string allowed = key_allowed(k);
      const std::string def = k.kind() == KeySpec::Kind::Real ? key_number(*k.real() / k.to_si()) : key_text(k);
      md += "| `" + k.name + "` | " + def + " | " + allowed + " | " + k.doc + " | " + k.source + " |\n";
    }
    if (name == "network") {
      md +=
          "\nSegments are tables `[network.segments.NAME]`; a config file that lists any segment defines the whole\n"
          "network (the defaults below are dropped). Each segment puts its compliance at its upstream node and its\n"
          "resistance between its two nodes (paper Eq. 2). Default network (paper Sect. 2.4.2, Table 3):\n\n"
          "| segment | from | to | R (mmHg s/mL) | C (mL/mmHg) | active | length (cm) |\n|---|---|---|---|---|---|---|\n";
      for (auto& [sname, s] : p.network.segments)
        md += "| " + sname + " | " + s.from + " | " + s.to + " | " + key_number(s.resistance / units::mmHg_s_per_mL) +
              " | " + key_number(s.compliance / units::mL_per_mmHg) + " | " + (s.active ? "yes" : "no") + " | " +
              key_number(s.length / units::cm) + " |\n";
      md += "\nSegment keys:\n\n| key | meaning | source |\n|---|---|---|\n";
      SegmentParams s;
      for (const auto& k : describe_segment(s)) md += "| `" + k.name + "` | " + k.doc + " | " + k.source + " |\n";
      md += "| `local` | the segment's own artery (active segments): a TOML file of local-model sections (" +
            local_sections_text() +
            ") applied over the run's parameters; relative to the config file that names it "
            "(docs/arteries.md) | vasotone |\n"
            "| `[network.segments.NAME.SECTION]` | inline overrides of the segment's own artery, applied after "
            "`local` (`--set network.segments.NAME.SECTION.key=value`) | vasotone |\n";
      md += "\nWith `file` (a network in svZeroDSolver's JSON format, docs/network.md \"Studies on a network file\")\n"
            "the file is the network and drops the segments above; `[network.segments.NAME]` then makes the file's\n"
            "vessel NAME (a `BloodVessel` or `BloodVesselCRL`) active, with the keys `active = true` (required),\n"
            "`length_cm`, `pathology`, `local` and the `[network.segments.NAME.SECTION]` tables; `from`, `to`, the\n"
            "resistance and the compliance come from the file and are refused. `inlet_node`, `outlet_node`,\n"
            "`outlet_pressure_mmHg` and `heart.stroke_volume_mL` are not used; the heart rate time-scales the file's\n"
            "FLOW inflow (`heart.held_constant` as for the TOML heart); `heart.waveform_csv` is refused.\n";
    }
    md += "\n";
  }
  const DerivedParams d = p.derived();
  md += "## Derived values (not settable)\n\n| quantity | value | from |\n|---|---|---|\n";
  md += "| C_ROS^b | " + key_number(d.ros_basal_concentration / units::nM) + " nM | Eq. 28 |\n";
  md += "| P_ROS^b | " + key_number(d.ros_basal_production / units::nM_per_s) + " nM/s | Eq. 28 |\n";
  md += "| a_lambda | " + key_number(d.a_lambda) + " | Eq. 25b, corrected denominator 2(λ+ − λb) |\n";
  md += "| b_lambda | " + key_number(d.b_lambda) + " | Eq. 25b |\n";
  md += "| c_lambda | " + key_number(d.c_lambda) + " | Eq. 25b |\n";
  md += "| endothelial slope R_NO^max P_O2/(K_m+P_O2) | " + key_number(d.endothelial_slope / units::nM_per_s_per_Pa) +
        " nM/(s Pa) | Eq. 24b |\n";
  md += "| basal TAWSS τ̄_b | computed by the global model at uniform λa = λb | Sect. 2.4.2 |\n";
  return md;
}

}  // namespace vasotone
