#include "runtime/network/json_reader.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/input_file.h"
#include "common/json.h"
#include "runtime/network/factory.h"

namespace vasotone::network {

namespace {

using nlohmann::json;

bool is_comment(const std::string& key) { return !key.empty() && key[0] == '_'; }

const json& member(const json& obj, const std::string& key, const std::string& where) {
  auto it = obj.find(key);
  if (it == obj.end()) throw InputError(where + ": key '" + key + "' is required");
  return *it;
}

void require_object(const json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(where + ": must be a JSON object");
}

void require_array(const json& j, const std::string& where) {
  if (!j.is_array()) throw InputError(where + ": must be a JSON list");
}

void check_keys(const json& obj, const std::set<std::string>& allowed, const std::string& where) {
  for (auto it = obj.begin(); it != obj.end(); ++it)
    if (!is_comment(it.key()) && !allowed.count(it.key())) throw InputError(where + ": unknown key '" + it.key() + "'");
}

double number(const json& j, const std::string& where, const std::string& key) {
  if (!j.is_number()) throw InputError(where + ": key '" + key + "' must be a number");
  const double x = j.get<double>();
  if (!std::isfinite(x)) throw InputError(where + ": key '" + key + "' must be finite");
  return x;
}

long integer(const json& j, const std::string& where, const std::string& key, long lo, long hi) {
  if (!j.is_number_integer()) throw InputError(where + ": key '" + key + "' must be an integer");
  const auto range = [&](const std::string& got) {
    return InputError(where + ": key '" + key + "' must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                      "], got " + got);
  };
  // An unsigned value beyond long (2^64 - 1) is named as written, not as the -1 that get<long> makes of it.
  if (j.is_number_unsigned() && j.get<unsigned long long>() > static_cast<unsigned long long>(hi))
    throw range(std::to_string(j.get<unsigned long long>()));
  const long v = j.get<long>();
  if (v < lo || v > hi) throw range(std::to_string(v));
  return v;
}

bool boolean(const json& j, const std::string& where, const std::string& key) {
  if (!j.is_boolean()) throw InputError(where + ": key '" + key + "' must be true or false");
  return j.get<bool>();
}

std::string text(const json& j, const std::string& where, const std::string& key) {
  if (!j.is_string()) throw InputError(where + ": key '" + key + "' must be a string");
  const std::string s = j.get<std::string>();
  if (s.empty()) throw InputError(where + ": key '" + key + "' is empty");
  return s;
}

// A block's values object: numbers and lists of numbers.
BlockValues block_values(const json* obj, const std::string& name, const std::string& kind, const std::string& where) {
  std::map<std::string, BlockValue> values;
  if (obj) {
    require_object(*obj, where);
    for (auto it = obj->begin(); it != obj->end(); ++it) {
      if (is_comment(it.key())) continue;
      BlockValue v;
      if (it->is_array()) {
        v.list = true;
        for (const json& x : *it) {
          if (!x.is_number())
            throw InputError("block '" + name + "' (" + kind + "): key '" + it.key() + "' must be a list of numbers");
          v.numbers.push_back(x.get<double>());
        }
      } else if (it->is_number()) {
        v.numbers.push_back(it->get<double>());
      } else {
        throw InputError("block '" + name + "' (" + kind + "): key '" + it.key() +
                         "' must be a number or a list of numbers");
      }
      values[it.key()] = std::move(v);
    }
  }
  return BlockValues(name, kind, std::move(values));
}

std::unique_ptr<Element> make_block(const json* values, const std::string& name, const std::string& kind,
                                    const std::string& where, Category want, const char* section,
                                    const BlockMaker& maker, std::optional<double> vessel_length = {}) {
  BlockValues v = block_values(values, name, kind, where);
  if (vessel_length) v.set_vessel_length(*vessel_length);
  std::unique_ptr<Element> e = maker ? maker(v) : nullptr;
  if (e)
    v.finish();
  else
    e = make_element(v);
  if (e->category() != want)
    throw InputError("block '" + name + "': type '" + kind + "' cannot be used in '" + section + "'");
  return e;
}

SimulationParameters read_simulation(const json& sp) {
  const std::string w = "simulation_parameters";
  require_object(sp, w);
  check_keys(sp,
             {"number_of_cardiac_cycles", "number_of_time_pts_per_cardiac_cycle", "absolute_tolerance",
              "maximum_nonlinear_iterations", "steady_initial", "rho_infty", "output_all_cycles", "output_mean_only",
              "output_variable_based", "output_derivative", "output_interval", "cardiac_period",
              "use_cycle_to_cycle_error", "sim_cycle_to_cycle_percent_error", "density", "viscosity", "model_name"},
             w);
  SimulationParameters p;
  p.cycles =
      static_cast<int>(integer(member(sp, "number_of_cardiac_cycles", w), w, "number_of_cardiac_cycles", 1, 100000));
  p.points_per_cycle = static_cast<int>(integer(member(sp, "number_of_time_pts_per_cardiac_cycle", w), w,
                                                "number_of_time_pts_per_cardiac_cycle", 2, 10000000));
  if (static_cast<double>(p.cycles) * p.points_per_cycle > 1e8)
    throw InputError(w + ": number_of_cardiac_cycles x number_of_time_pts_per_cardiac_cycle exceeds 1e8 steps");
  auto opt_bool = [&](const char* k, bool& out) {
    if (sp.contains(k)) out = boolean(sp[k], w, k);
  };
  auto opt_positive = [&](const char* k, double& out) {
    if (!sp.contains(k)) return;
    out = number(sp[k], w, k);
    if (!(out > 0)) throw InputError(w + ": key '" + std::string(k) + "' must be > 0");
  };
  opt_positive("absolute_tolerance", p.absolute_tolerance);
  // Newton stops when max |residual| <= it: above 1e-2 (in the file's flow and pressure units) the first iterate
  // passes and the run answers zeros with exit 0 (1e300, probe 2026-12-25). The peer's files use 1e-9.
  if (p.absolute_tolerance > 1e-2)
    throw InputError(fmt::format("{}: key 'absolute_tolerance' must be <= 1e-2 (Newton's residual tolerance), got {:g}",
                                 w, p.absolute_tolerance));
  if (sp.contains("maximum_nonlinear_iterations"))
    p.max_nonlinear_iterations =
        static_cast<int>(integer(sp["maximum_nonlinear_iterations"], w, "maximum_nonlinear_iterations", 1, 1000));
  opt_bool("steady_initial", p.steady_initial);
  if (sp.contains("rho_infty")) {
    p.rho_infty = number(sp["rho_infty"], w, "rho_infty");
    if (p.rho_infty < 0 || p.rho_infty > 1) throw InputError(w + ": key 'rho_infty' must be in [0, 1]");
  }
  opt_bool("output_all_cycles", p.output_all_cycles);
  opt_bool("output_mean_only", p.output_mean_only);
  opt_bool("output_variable_based", p.output_variable_based);
  opt_bool("output_derivative", p.output_derivative);
  if (sp.contains("output_interval"))
    p.output_interval = static_cast<int>(integer(sp["output_interval"], w, "output_interval", 1, 1000000000));
  opt_positive("cardiac_period", p.cardiac_period);
  opt_bool("use_cycle_to_cycle_error", p.use_cycle_to_cycle_error);
  opt_positive("sim_cycle_to_cycle_percent_error", p.cycle_to_cycle_percent_error);
  if (p.use_cycle_to_cycle_error && p.cycles < 2)
    throw InputError(w + ": use_cycle_to_cycle_error needs number_of_cardiac_cycles >= 2");
  if (p.use_cycle_to_cycle_error && p.cycle_to_cycle_percent_error >= 100)
    throw InputError(w + ": key 'sim_cycle_to_cycle_percent_error' must be < 100");
  return p;
}

std::string block_name(const json& item, const char* key, const std::string& section, std::size_t i) {
  const std::string where = section + "[" + std::to_string(i) + "]";
  require_object(item, where);
  return text(member(item, key, where), where, key);
}

void read_vessels(const json& vessels, NetworkModel& m, std::map<long, std::string>& ids, const BlockMaker& maker) {
  require_array(vessels, "vessels");
  for (std::size_t i = 0; i < vessels.size(); ++i) {
    const json& v = vessels[i];
    const std::string name = block_name(v, "vessel_name", "vessels", i);
    const std::string w = "vessel '" + name + "'";
    check_keys(v,
               {"vessel_id", "vessel_name", "zero_d_element_type", "zero_d_element_values", "boundary_conditions",
                "vessel_length"},
               w);
    const long id = integer(member(v, "vessel_id", w), w, "vessel_id", 0, 1L << 40);
    if (ids.count(id))
      throw InputError(w + ": key 'vessel_id' " + std::to_string(id) + " is also vessel '" + ids[id] + "'");
    ids[id] = name;
    std::optional<double> length;
    if (v.contains("vessel_length")) length = number(v["vessel_length"], w, "vessel_length");
    const std::string kind = text(member(v, "zero_d_element_type", w), w, "zero_d_element_type");
    m.add(make_block(&member(v, "zero_d_element_values", w), name, kind, w, Category::Vessel, "vessels", maker,
                     length));
    if (!v.contains("boundary_conditions")) continue;
    const json& bc = v["boundary_conditions"];
    require_object(bc, w + ": boundary_conditions");
    check_keys(bc, {"inlet", "outlet"}, w + ": boundary_conditions");
    if (bc.contains("inlet")) m.connect(text(bc["inlet"], w, "boundary_conditions.inlet"), name);
    if (bc.contains("outlet")) m.connect(name, text(bc["outlet"], w, "boundary_conditions.outlet"));
  }
}

void read_boundary_conditions(const json& bcs, NetworkModel& m, const BlockMaker& maker) {
  require_array(bcs, "boundary_conditions");
  for (std::size_t i = 0; i < bcs.size(); ++i) {
    const json& b = bcs[i];
    const std::string name = block_name(b, "bc_name", "boundary_conditions", i);
    const std::string w = "boundary condition '" + name + "'";
    check_keys(b, {"bc_name", "bc_type", "bc_values"}, w);
    const std::string kind = text(member(b, "bc_type", w), w, "bc_type");
    m.add(make_block(&member(b, "bc_values", w), name, kind, w, Category::Boundary, "boundary_conditions", maker));
  }
}

std::vector<std::string> junction_ends(const json& j, const std::string& w, const char* ids_key, const char* names_key,
                                       const std::map<long, std::string>& ids) {
  std::vector<std::string> out;
  if (j.contains(ids_key)) {
    if (j.contains(names_key)) throw InputError(w + ": give '" + ids_key + "' or '" + names_key + "', not both");
    require_array(j[ids_key], w + ": " + ids_key);
    for (const json& id : j[ids_key]) {
      const long k = integer(id, w, ids_key, 0, 1L << 40);
      auto it = ids.find(k);
      if (it == ids.end())
        throw InputError(w + ": key '" + ids_key + "': no vessel has vessel_id " + std::to_string(k));
      out.push_back(it->second);
    }
  } else if (j.contains(names_key)) {
    require_array(j[names_key], w + ": " + names_key);
    for (const json& n : j[names_key]) out.push_back(text(n, w, names_key));
  } else {
    throw InputError(w + ": key '" + ids_key + "' (or '" + names_key + "') is required");
  }
  return out;
}

void read_junctions(const json& junctions, NetworkModel& m, const std::map<long, std::string>& ids) {
  require_array(junctions, "junctions");
  for (std::size_t i = 0; i < junctions.size(); ++i) {
    const json& j = junctions[i];
    const std::string name = block_name(j, "junction_name", "junctions", i);
    const std::string w = "junction '" + name + "'";
    check_keys(j,
               {"junction_name", "junction_type", "junction_values", "inlet_vessels", "outlet_vessels", "inlet_blocks",
                "outlet_blocks"},
               w);
    const std::string kind = text(member(j, "junction_type", w), w, "junction_type");
    const json* values = j.contains("junction_values") ? &j["junction_values"] : nullptr;
    m.add(make_block(values, name, kind, w, Category::Junction, "junctions", BlockMaker()));
    for (const std::string& up : junction_ends(j, w, "inlet_vessels", "inlet_blocks", ids)) m.connect(up, name);
    for (const std::string& down : junction_ends(j, w, "outlet_vessels", "outlet_blocks", ids)) m.connect(name, down);
  }
}

// The cardiac period: `cardiac_period`, or the span of the time series (all equal), or 1.
void set_period(NetworkModel& m, const SimulationParameters& p) {
  double T = p.cardiac_period;
  std::string from = "simulation_parameters.cardiac_period";
  for (const auto& e : m.elements()) {
    for (const TimeSeries* s : e->series()) {
      if (s->constant()) continue;
      if (T < 0) {
        T = s->span();
        from = "block '" + e->name() + "'";
        continue;
      }
      if (std::abs(s->span() - T) > 1e-12 * T) {
        std::ostringstream msg;
        msg.precision(12);
        msg << "block '" << e->name() << "' (" << e->kind() << "): key 't' spans " << s->span()
            << ", but the cardiac period is " << T << " (from " << from << ")";
        throw InputError(msg.str());
      }
    }
  }
  m.set_period(T > 0 ? T : 1.0);
}

Eigen::VectorXd read_values(const json& ic, const NetworkModel& m, const std::string& w, bool with_all) {
  require_object(ic, w);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(m.size());
  double p_all = 0, q_all = 0;
  const bool has_p = with_all && ic.contains("pressure_all"), has_q = with_all && ic.contains("flow_all");
  if (has_p) p_all = number(ic["pressure_all"], w, "pressure_all");
  if (has_q) q_all = number(ic["flow_all"], w, "flow_all");
  for (int k = 0; k < m.size(); ++k) {
    const std::string& v = m.variables()[k];
    if (has_p && (v.rfind("pressure:", 0) == 0 || v.rfind("P_c:", 0) == 0)) x[k] = p_all;
    if (has_q && v.rfind("flow:", 0) == 0) x[k] = q_all;
  }
  for (auto it = ic.begin(); it != ic.end(); ++it) {
    if (is_comment(it.key()) || (with_all && (it.key() == "pressure_all" || it.key() == "flow_all"))) continue;
    const int k = m.variable(it.key());
    if (k < 0) throw InputError(w + ": unknown key '" + it.key() + "' (no unknown of the network has that name)");
    x[k] = number(*it, w, it.key());
  }
  return x;
}

}  // namespace

namespace {

std::size_t count_blocks(const json& root) {
  std::size_t n = 0;
  for (const char* k : {"vessels", "junctions", "boundary_conditions"})
    if (root.contains(k) && root[k].is_array()) n += root[k].size();
  return n;
}

NetworkFile build(const json& root, const BlockMaker& maker) {
  require_object(root, "the file");
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string& k = it.key();
    if (is_comment(k)) continue;
    static const std::set<std::string> known = {
        "simulation_parameters", "vessels",    "junctions", "boundary_conditions", "initial_condition",
        "initial_condition_d",   "description"};
    static const std::set<std::string> peer_only = {
        "closed_loop_blocks",     "valves", "chambers", "external_solver_coupling_blocks",
        "calibration_parameters", "y",      "dy"};
    if (peer_only.count(k))
      throw InputError("key '" + k + "': svZeroDSolver's " + k + " are not supported by vasotone network");
    if (!known.count(k)) throw InputError("unknown top-level key '" + k + "'");
  }
  const std::size_t blocks = count_blocks(root);
  if (blocks > kMaxBlocks)
    throw InputError("the network has " + std::to_string(blocks) + " blocks, more than the limit of " +
                     std::to_string(kMaxBlocks) + " (docs/network.md)");
  NetworkFile f;
  f.simulation = read_simulation(member(root, "simulation_parameters", "the file"));
  f.model = std::make_unique<NetworkModel>();
  std::map<long, std::string> ids;
  if (root.contains("vessels")) read_vessels(root["vessels"], *f.model, ids, maker);
  read_boundary_conditions(member(root, "boundary_conditions", "the file"), *f.model, maker);
  if (root.contains("junctions")) read_junctions(root["junctions"], *f.model, ids);
  if (f.model->elements().empty()) throw InputError("the network has no blocks");
  f.model->finalize();
  set_period(*f.model, f.simulation);
  f.initial.y = root.contains("initial_condition")
                    ? read_values(root["initial_condition"], *f.model, "initial_condition", true)
                    : Eigen::VectorXd::Zero(f.model->size());
  f.initial.yd = root.contains("initial_condition_d")
                     ? read_values(root["initial_condition_d"], *f.model, "initial_condition_d", false)
                     : Eigen::VectorXd::Zero(f.model->size());
  return f;
}

// The deepest nesting of [ and { outside strings (checked before parsing: a deep document is refused in linear
// time and memory instead of being built).
int nesting_depth(const std::string& text) {
  int depth = 0, worst = 0;
  bool in_string = false, escaped = false;
  for (char ch : text) {
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (ch == '\\') {
        escaped = true;
      } else if (ch == '"') {
        in_string = false;
      }
      continue;
    }
    if (ch == '"') in_string = true;
    if (ch == '[' || ch == '{') worst = std::max(worst, ++depth);
    if (ch == ']' || ch == '}') --depth;
  }
  return worst;
}

// A number too large for a double (nlohmann: "number overflow parsing '1e400'"): where it is, by the nearest key
// before it and the block whose name is nearest (the parser itself says neither).
std::string overflow_message(const std::string& text, const std::string& what) {
  const auto q0 = what.find('\''), q1 = what.rfind('\'');
  if (q0 == std::string::npos || q1 <= q0) return "not valid JSON: " + what;
  const std::string literal = what.substr(q0 + 1, q1 - q0 - 1);
  const std::size_t at = text.find(literal);
  if (at == std::string::npos) return "not valid JSON: " + what;
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  std::string msg = "line " + std::to_string(line) + ": ";
  const std::size_t colon = text.rfind(':', at);
  const std::size_t kq1 = colon == std::string::npos ? std::string::npos : text.rfind('"', colon);
  const std::size_t kq0 = kq1 == std::string::npos || kq1 == 0 ? std::string::npos : text.rfind('"', kq1 - 1);
  std::size_t name_at = std::string::npos;
  for (const char* k : {"\"vessel_name\"", "\"bc_name\"", "\"junction_name\""}) {
    const std::size_t b = text.rfind(k, at);
    if (b != std::string::npos && (name_at == std::string::npos || b > name_at)) name_at = b;
  }
  if (name_at != std::string::npos) {
    const std::size_t v0 = text.find('"', text.find(':', name_at)), v1 = text.find('"', v0 + 1);
    if (v0 != std::string::npos && v1 != std::string::npos) msg += "block '" + text.substr(v0 + 1, v1 - v0 - 1) + "': ";
  }
  if (kq0 != std::string::npos) msg += "key '" + text.substr(kq0 + 1, kq1 - kq0 - 1) + "' ";
  return msg + "must be finite, got " + literal + " (out of the range of a double)";
}

}  // namespace

NetworkFile read_network_text(const std::string& text, const std::string& source) {
  return read_network_text(text, source, BlockMaker());
}

NetworkFile read_network_text(const std::string& text, const std::string& source, const BlockMaker& maker) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw InputError(source + ": empty file");
  if (nesting_depth(text) > kMaxDepth)
    throw InputError(source + ": JSON nested deeper than " + std::to_string(kMaxDepth) + " levels");
  json root;
  try {
    root = json::parse(text);
  } catch (const json::out_of_range& e) {
    throw InputError(source + ": " + overflow_message(text, e.what()));
  } catch (const json::exception& e) {
    throw InputError(source + ": not valid JSON: " + e.what());
  }
  // A key given twice in one object: the parser kept the last silently (R_poiseuille 100 then 300 ran with 300;
  // probe 2026-12-25, D12). A key-only SAX pass, refused naming the key and the object (common/json.h).
  check_unique_json_keys(text, source);
  try {
    return build(root, maker);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  } catch (const json::exception& e) {
    throw InputError(source + ": " + e.what());
  }
}

NetworkFile read_network_file(const std::string& path) {
  // The one bounded reader (common/input_file.h): a regular file, at most kMaxFileBytes read.
  return read_network_text(read_bounded_file(path, "network file", kMaxFileBytes), path);
}

}  // namespace vasotone::network
