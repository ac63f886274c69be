#include "offline/calibration/calibration_spec.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "common/config.h"
#include "common/errors.h"
#include "common/input_file.h"
#include "common/schema_toml.h"
#include "common/worker_threads.h"
#include "common/text.h"

namespace vasotone::offline {

namespace {

const KeySpec* find_real_key(Parameters& p, const std::string& key, const std::string& where,
                             std::vector<std::pair<std::string, std::vector<KeySpec>>>& sections) {
  const auto dot = key.find('.');
  if (dot == std::string::npos || key.find('.', dot + 1) != std::string::npos)
    throw InputError(where + ": '" + key + "' is not a section.key name");
  const std::string section = key.substr(0, dot), name = key.substr(dot + 1);
  sections = describe_sections(p);
  for (const auto& [sname, keys] : sections) {
    if (sname != section) continue;
    for (const auto& k : keys) {
      if (k.name != name) continue;
      if (k.kind() != KeySpec::Kind::Real) throw InputError(where + ": '" + key + "' is not a real-valued key");
      return &k;
    }
    throw InputError(where + ": unknown key '" + name + "' in [" + section + "]");
  }
  throw InputError(where + ": unknown section '" + section + "' in '" + key + "'");
}

std::string resolve(const std::string& origin, const std::string& file) {
  if (file.empty() || file[0] == '/') return file;
  const auto dir = std::filesystem::path(origin).parent_path();
  return dir.empty() ? file : (dir / file).string();
}

int integer_at(const TomlFields& t, const std::string& key, int lo, int fallback) {
  if (!t.has(key)) return fallback;
  const auto* i = t.node(key)->as_integer();
  if (!i || i->get() < lo || i->get() > 2147483647)
    throw InputError(t.at(key) + ": expected an integer >= " + std::to_string(lo));
  return static_cast<int>(i->get());
}

OptimizerSpec parse_optimizer(const TomlFields& t) {
  OptimizerSpec o;
  o.global = t.choice<GlobalOptimizer>("global").value_or(o.global);
  o.global_evaluations = integer_at(t, "global_evaluations", 0, o.global_evaluations);
  o.local_evaluations = integer_at(t, "local_evaluations", 0, o.local_evaluations);
  o.x_tolerance = t.number("x_tolerance").value_or(o.x_tolerance);
  if (!(o.x_tolerance > 0 && o.x_tolerance < 1)) throw InputError(t.at("x_tolerance") + ": must be in (0, 1)");
  o.seed = static_cast<unsigned>(integer_at(t, "seed", 0, static_cast<int>(o.seed)));
  o.hessian_step = t.number("hessian_step").value_or(o.hessian_step);
  if (!(o.hessian_step > 0 && o.hessian_step < 0.5)) throw InputError(t.at("hessian_step") + ": must be in (0, 0.5)");
  o.threads = integer_at(t, "threads", 1, o.threads);
  if (t.has("threads")) check_thread_count(o.threads, t.at("threads"));
  o.global_set = t.strings("global_set").value_or(o.global_set);
  return o;
}

FreeParameter parse_parameter(const TomlFields& t) {
  const std::string& where = t.where();
  FreeParameter f;
  f.name = t.text("name").value_or("");
  f.keys = t.strings("keys").value_or(std::vector<std::string>{});
  f.factor = t.boolean("factor").value_or(false);
  const std::optional<double> lower = t.number("lower"), upper = t.number("upper");
  f.start = t.number("start").value_or(f.start);
  if (f.keys.empty()) throw InputError(where + ": keys is missing (one or more section.key names)");
  if (f.name.empty()) f.name = f.keys.front();
  if (!lower || !upper) throw InputError(where + " ('" + f.name + "'): lower and upper bounds are required");
  f.lower = *lower;
  f.upper = *upper;
  if (!(f.lower < f.upper)) throw InputError(where + " ('" + f.name + "'): lower must be < upper");
  f.log_scale = t.boolean("log").value_or(f.lower > 0);
  if (f.log_scale && !(f.lower > 0)) throw InputError(where + " ('" + f.name + "'): log = true needs lower > 0");
  if (!std::isnan(f.start) && (f.start < f.lower || f.start > f.upper))
    throw InputError(where + " ('" + f.name + "'): start " + text::exact(f.start) + " is outside [lower, upper]");
  return f;
}

// [curves.ID] tables: the tone state of each curve.
std::map<std::string, CurveTone> parse_curves(const TomlFields& root) {
  std::map<std::string, CurveTone> out;
  const toml::table* t = root.table("curves");
  if (!t) return out;
  for (const auto& [ck, cn] : *t) {
    const std::string id(ck.str()), path = "curves." + id;
    const auto* ct = cn.as_table();
    if (!ct) throw InputError(root.at(path) + ": expected a table");
    const TomlFields c(*ct, root.where(), path, {"lambda_a", "tone"});
    CurveTone tone;
    tone.lambda_a = c.number("lambda_a").value_or(tone.lambda_a);
    if (c.has("lambda_a") && !(tone.lambda_a > 0)) throw InputError(c.at("lambda_a") + ": must be > 0");
    tone.tone = c.choice<CurveToneState>("tone");
    if (std::isnan(tone.lambda_a) == !tone.tone)
      throw InputError(c.where() + ": give exactly one of lambda_a and tone");
    out[id] = tone;
  }
  return out;
}

// A key may belong to several factors (its value is the base value times all of them), not to a value.
void check_key_uses(const CalibrationSpec& s, const std::string& origin) {
  std::map<std::string, int> uses, values;
  for (const auto& f : s.parameters)
    for (const auto& k : f.keys) {
      ++uses[k];
      if (!f.factor) ++values[k];
    }
  for (const auto& [k, n] : uses)
    if (n > 1 && values.count(k))
      throw InputError(origin + ": key '" + k + "' belongs to more than one parameter, not all of them factors");
}

}  // namespace

double key_value(const Parameters& p_in, const std::string& key, const std::string& where) {
  Parameters p = p_in;
  std::vector<std::pair<std::string, std::vector<KeySpec>>> sections;
  const KeySpec* s = find_real_key(p, key, where, sections);
  return *s->real() / s->to_si();
}

void set_key_value(Parameters& p, const std::string& key, double value) { apply_override(p, key + "=" + text::exact(value)); }

CalibrationSpec parse_calibration_spec(const std::string& text, const std::string& origin) {
  const toml::table root = parse_toml_document(text, origin);  // nesting guarded before toml++
  const TomlFields f(root, origin, "", {"data", "config", "set", "residual", "optimizer", "parameter", "curves"});
  CalibrationSpec s;
  s.path = origin;
  s.data_path = resolve(origin, f.text("data").value_or(""));
  s.config_path = resolve(origin, f.text("config").value_or(""));
  s.sets = f.strings("set").value_or(std::vector<std::string>{});
  s.residual = f.choice<CalibrationResidual>("residual").value_or(s.residual);
  if (const toml::table* t = f.table("optimizer"))
    s.optimizer = parse_optimizer(TomlFields(*t, origin, "optimizer",
                                             {"global", "global_evaluations", "local_evaluations", "x_tolerance",
                                              "seed", "hessian_step", "threads", "global_set"}));
  if (const toml::array* a = f.array("parameter"))
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string path = "parameter[" + std::to_string(i) + "]";
      auto t = a->get(i)->as_table();
      if (!t) throw InputError(f.at(path) + ": expected a table");
      s.parameters.push_back(
          parse_parameter(TomlFields(*t, origin, path, {"name", "keys", "factor", "lower", "upper", "start", "log"})));
    }
  s.curves = parse_curves(f);
  if (s.data_path.empty()) throw InputError(origin + ": data is missing (the CSV file of pressure-area data)");
  if (s.parameters.empty()) throw InputError(origin + ": no [[parameter]]: nothing to fit");
  check_key_uses(s, origin);
  return s;
}

CalibrationSpec read_calibration_spec(const std::string& path) {
  return parse_calibration_spec(read_bounded_file(path, "calibration spec", kMaxTomlBytes), path);  // bounded
}

}  // namespace vasotone::offline
