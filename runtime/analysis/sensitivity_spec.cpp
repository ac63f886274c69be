// The spec file of `vasotone sensitivity` and the models a sample runs (runtime/analysis/sensitivity_analysis.h).
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>

#include <toml++/toml.h>

#include "common/config.h"
#include "common/errors.h"
#include "common/input_file.h"
#include "common/table/table_io.h"
#include "common/units.h"
#include "runtime/output/output_expression.h"
#include "runtime/coupling/scenario_runner.h"
#include "runtime/analysis/sensitivity_analysis.h"

namespace vasotone::sensitivity {

namespace {


std::string value_text(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

double number_at(const toml::table& t, const std::string& key, const std::string& where, double fallback, bool required) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (required) throw InputError(where + ": '" + key + "' is required");
    return fallback;
  }
  if (auto v = n->value<double>()) return *v;
  throw InputError(where + "." + key + ": expected a number");
}

std::string text_at(const toml::table& t, const std::string& key, const std::string& where, const std::string& fallback) {
  const toml::node* n = t.get(key);
  if (!n) return fallback;
  if (auto v = n->value<std::string>()) return *v;
  throw InputError(where + "." + key + ": expected a string");
}

const toml::array* array_at(const toml::table& t, const std::string& key, const std::string& where) {
  const toml::node* n = t.get(key);
  if (!n) return nullptr;
  if (const auto* a = n->as_array()) return a;
  throw InputError(where + "." + key + ": expected an array");
}

// The CLI's sensitivity.KEY=VALUE into the [sensitivity] table (VALUE as TOML, a bare word as a string).
void override_sensitivity(toml::table& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string key = assignment.substr(std::string("sensitivity.").size(), eq - std::string("sensitivity.").size());
  const std::string value = assignment.substr(eq + 1);
  toml::table parsed;
  check_toml_depth("v = " + value, "--set " + assignment);  // before toml++, which recurses per level
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};
  }
  if (!root.get("sensitivity")) root.insert("sensitivity", toml::table{});
  root.get("sensitivity")->as_table()->insert_or_assign(key, *parsed.get("v"));
}

void read_sensitivity_table(Spec& s, const toml::table& t, const std::string& where) {
  static const char* known[] = {"model", "scenario", "set", "base_samples", "bootstrap", "confidence", "seed",
                                "on_failure", "ishigami_a", "ishigami_b", "coefficients"};
  for (const auto& [k, v] : t) {
    bool ok = false;
    for (const char* n : known) ok = ok || k.str() == n;
    if (!ok) throw InputError(where + ": unknown key '" + std::string(k.str()) + "'");
  }
  s.model = text_at(t, "model", where, "scenario");
  if (s.model != "scenario" && s.model != "ishigami" && s.model != "linear")
    throw InputError(where + ".model: must be scenario, ishigami or linear, got '" + s.model + "'");
  s.scenario = text_at(t, "scenario", where, "");
  if (const auto* a = array_at(t, "set", where))
    for (const auto& e : *a) {
      if (auto v = e.value<std::string>()) s.set.push_back(*v);
      else throw InputError(where + ".set: expected strings \"section.key=value\"");
    }
  const double n = number_at(t, "base_samples", where, 1024, false);
  if (!(n >= 2 && n <= 1 << 26 && n == std::floor(n))) throw InputError(where + ".base_samples: must be an integer 2 .. 2^26");
  s.base_samples = static_cast<int>(n);
  const double nb = number_at(t, "bootstrap", where, 1000, false);
  if (!(nb >= 0 && nb <= 1e6 && nb == std::floor(nb))) throw InputError(where + ".bootstrap: must be an integer 0 .. 10^6");
  s.estimator.bootstrap = static_cast<int>(nb);
  s.estimator.confidence = number_at(t, "confidence", where, 0.95, false);
  if (!(s.estimator.confidence > 0 && s.estimator.confidence < 1)) throw InputError(where + ".confidence: must be in (0, 1)");
  const double seed = number_at(t, "seed", where, 20100101, false);
  if (!(seed >= 0 && seed == std::floor(seed))) throw InputError(where + ".seed: must be a non-negative integer");
  s.estimator.seed = static_cast<std::uint64_t>(seed);
  s.on_failure = text_at(t, "on_failure", where, "stop");
  if (s.on_failure != "stop" && s.on_failure != "exclude")
    throw InputError(where + ".on_failure: must be stop or exclude, got '" + s.on_failure + "'");
  s.ishigami_a = number_at(t, "ishigami_a", where, 7.0, false);
  s.ishigami_b = number_at(t, "ishigami_b", where, 0.1, false);
  if (const auto* a = array_at(t, "coefficients", where))
    for (const auto& e : *a) {
      if (auto v = e.value<double>()) s.coefficients.push_back(*v);
      else throw InputError(where + ".coefficients: expected numbers");
    }
}

void read_parameters(Spec& s, const toml::table& root, const std::string& file) {
  const auto* arr = array_at(root, "parameters", file);
  if (!arr) return;
  int k = 0;
  for (const auto& e : *arr) {
    const std::string where = file + ": parameters[" + std::to_string(k++) + "]";
    const auto* t = e.as_table();
    if (!t) throw InputError(where + ": expected a table [[parameters]]");
    for (const auto& [key, v] : *t)
      if (key.str() != "key" && key.str() != "distribution" && key.str() != "low" && key.str() != "high" &&
          key.str() != "mean" && key.str() != "sd" && key.str() != "set")
        throw InputError(where + ": unknown key '" + std::string(key.str()) + "'");
    ParameterSpec p;
    p.key = text_at(*t, "key", where, "");
    if (p.key.empty()) throw InputError(where + ": 'key' is required (a --set key, section.key)");
    p.set = text_at(*t, "set", where, "");
    if (!p.set.empty() && (p.set.find("{}") == std::string::npos || p.set.find('=') == std::string::npos))
      throw InputError(where + ".set: expected \"section.key=...{}...\" with {} standing for the value");
    const std::string kind = text_at(*t, "distribution", where, "uniform");
    const bool normal = kind == "normal";
    const double a = number_at(*t, normal ? "mean" : "low", where, 0, true);
    const double b = number_at(*t, normal ? "sd" : "high", where, 0, true);
    p.dist = make_distribution(kind, a, b, where + " '" + p.key + "'");
    for (const auto& q : s.parameters)
      if (q.key == p.key) throw InputError(where + ": '" + p.key + "' is listed twice");
    s.parameters.push_back(p);
  }
}

void read_outputs(Spec& s, const toml::table& root, const std::string& file) {
  const auto* arr = array_at(root, "outputs", file);
  if (!arr) return;
  int k = 0;
  for (const auto& e : *arr) {
    const std::string where = file + ": outputs[" + std::to_string(k++) + "]";
    const auto* t = e.as_table();
    if (!t) throw InputError(where + ": expected a table [[outputs]]");
    for (const auto& [key, v] : *t)
      if (key.str() != "name" && key.str() != "expression" && key.str() != "units")
        throw InputError(where + ": unknown key '" + std::string(key.str()) + "'");
    OutputSpec o;
    o.name = text_at(*t, "name", where, "");
    o.expression = text_at(*t, "expression", where, "");
    o.units = text_at(*t, "units", where, "");
    if (o.name.empty() || o.expression.empty()) throw InputError(where + ": 'name' and 'expression' are required");
    for (char c : o.name)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-')
        throw InputError(where + ": name '" + o.name + "' may hold letters, digits, _ and - only");
    for (const auto& q : s.outputs)
      if (q.name == o.name) throw InputError(where + ": output '" + o.name + "' is listed twice");
    s.outputs.push_back(o);
  }
}

// The analytic models' parameters and output.
void complete_analytic(Spec& s) {
  if (s.model == "ishigami") {
    if (s.parameters.empty())
      for (int i = 1; i <= 3; ++i) s.parameters.push_back({"x" + std::to_string(i), make_distribution("uniform", -units::pi, units::pi, "ishigami"), ""});
    if (s.parameters.size() != 3) throw InputError(s.file + ": the ishigami model has 3 parameters, the spec lists " + std::to_string(s.parameters.size()));
  } else {
    if (s.coefficients.empty()) throw InputError(s.file + ": the linear model needs sensitivity.coefficients");
    if (s.parameters.empty())
      for (std::size_t i = 1; i <= s.coefficients.size(); ++i)
        s.parameters.push_back({"x" + std::to_string(i), make_distribution("uniform", 0, 1, "linear"), ""});
    if (s.parameters.size() != s.coefficients.size())
      throw InputError(s.file + ": the linear model needs one parameter per coefficient");
  }
  if (!s.outputs.empty()) throw InputError(s.file + ": the " + s.model + " model has one output, y: no [[outputs]]");
  s.outputs.push_back({"y", s.model, "1"});
}

}  // namespace

std::string ParameterSpec::assignment(double value) const {
  if (set.empty()) return key + "=" + value_text(value);
  std::string s = set;
  for (auto at = s.find("{}"); at != std::string::npos; at = s.find("{}", at)) s.replace(at, 2, value_text(value));
  return s;
}

std::vector<std::string> Spec::names() const {
  std::vector<std::string> n;
  for (const auto& p : parameters) n.push_back(p.key);
  return n;
}

Spec read_spec(const std::string& path, const std::vector<std::string>& overrides) {
  toml::table root;
  const std::string text = read_toml_file(path, "sensitivity spec");  // regular, bounded, nesting checked
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(path + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  Spec s;
  s.file = path;
  for (const auto& o : overrides) {
    if (o.find('=') == std::string::npos) throw InputError("--set " + o + ": expected section.key=value");
    if (o.rfind("sensitivity.", 0) == 0) override_sensitivity(root, o);
  }
  for (const auto& [k, v] : root)
    if (k.str() != "sensitivity" && k.str() != "parameters" && k.str() != "outputs")
      throw InputError(path + ": unknown table '" + std::string(k.str()) + "' (sensitivity, parameters, outputs)");
  if (const toml::node* n = root.get("sensitivity")) {
    if (!n->as_table()) throw InputError(path + ": [sensitivity] must be a table");
    read_sensitivity_table(s, *n->as_table(), path + ": sensitivity");
  }
  for (const auto& o : overrides)
    if (o.rfind("sensitivity.", 0) != 0) s.set.push_back(o);
  read_parameters(s, root, path);
  read_outputs(s, root, path);
  if (s.model != "scenario") return complete_analytic(s), s;
  if (s.scenario.empty()) throw InputError(path + ": sensitivity.scenario is required (the scenario file of the runs)");
  const std::filesystem::path sc(s.scenario);
  if (sc.is_relative()) s.scenario = (std::filesystem::path(path).parent_path() / sc).lexically_normal().string();
  if (s.parameters.empty()) throw InputError(path + ": no [[parameters]] to vary");
  if (s.outputs.empty()) throw InputError(path + ": no [[outputs]] to analyse");
  return s;
}

// ---- models ----------------------------------------------------------------------------------------------
SampleModel analytic_model(const Spec& spec) {
  if (spec.model == "ishigami") {
    const double a = spec.ishigami_a, b = spec.ishigami_b;
    return [a, b](const std::vector<double>& x) { return std::vector<double>{ishigami(x.data(), a, b)}; };
  }
  const std::vector<double> c = spec.coefficients;
  return [c](const std::vector<double>& x) {
    double y = 0;
    for (std::size_t i = 0; i < c.size(); ++i) y += c[i] * x[i];
    return std::vector<double>{y};
  };
}

ExactIndices analytic_exact(const Spec& spec) {
  if (spec.model == "ishigami") return ishigami_exact(spec.ishigami_a, spec.ishigami_b);
  std::vector<double> var;
  for (const auto& p : spec.parameters) {
    const Distribution& D = p.dist;
    if (D.kind == Distribution::Kind::Uniform) var.push_back((D.b - D.a) * (D.b - D.a) / 12);
    else if (D.kind == Distribution::Kind::Normal) var.push_back(D.b * D.b);
    else {  // log-uniform on [a, b]: E x = (b - a)/L, E x^2 = (b^2 - a^2)/(2L), L = ln(b/a)
      const double L = std::log(D.b / D.a), m = (D.b - D.a) / L;
      var.push_back((D.b * D.b - D.a * D.a) / (2 * L) - m * m);
    }
  }
  return linear_exact(spec.coefficients, var);
}

Parameters base_parameters(const Spec& spec) { return load_parameters(spec.scenario, spec.set); }

namespace {
Parameters with_values(const Parameters& base, const Spec& spec, const std::vector<double>& x) {
  Parameters p = base;
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) apply_override(p, spec.parameters[i].assignment(x[i]));
  validate(p);
  return p;
}
}  // namespace

void resolve_outputs(Spec& spec, const Parameters& base) {
  for (std::size_t k = 0; k < spec.outputs.size(); ++k) {
    OutputSpec& o = spec.outputs[k];
    const std::string where = spec.file + ": outputs[" + std::to_string(k) + "] '" + o.name + "'";
    const OutputExpression e(o.expression, where, base.scenario.duration);
    if (o.units.empty()) o.units = e.units();
    if (o.units.empty()) throw InputError(where + ": give its units (the expression combines quantities; \"1\" for a ratio)");
  }
}

void check_table_keys(const Spec& spec, const Parameters& base) {
  const std::string hash = table::parameter_hash(base);
  for (const auto& q : spec.parameters) {
    const Distribution& D = q.dist;
    const double ends[2] = {D.kind == Distribution::Kind::Normal ? D.a - 3 * D.b : D.a,
                            D.kind == Distribution::Kind::Normal ? D.a + 3 * D.b : D.b};
    for (double v : ends) {
      Parameters p = base;
      apply_override(p, q.assignment(v));
      if (table::parameter_hash(p) != hash)
        throw InputError("sensitivity: parameter '" + q.key +
                         "' is in the table's parameter hash (it changes the local model the table was built for); "
                         "use --full, or a table built for it (fix the key in the spec's set and build a table with "
                         "that value, docs/tables.md)");
    }
  }
}

SampleModel scenario_model(const Spec& spec, const Parameters& base, const ScenarioModelOptions& o) {
  std::vector<OutputExpression> exprs;
  for (std::size_t k = 0; k < spec.outputs.size(); ++k)
    exprs.emplace_back(spec.outputs[k].expression, spec.file + ": outputs[" + std::to_string(k) + "] '" + spec.outputs[k].name + "'",
                       base.scenario.duration);
  if (o.full && !o.local.full_factory)
    throw InputError("--full: this vasotone was built without the FE model (VASOTONE_WITH_FE=OFF)");
  auto shared = std::make_shared<std::vector<OutputExpression>>(std::move(exprs));
  return [spec, base, o, shared](const std::vector<double>& x) {
    const Parameters p = with_values(base, spec, x);
    std::function<std::unique_ptr<LocalModel>()> make_local;
    if (o.full) make_local = [&p, &o] { return o.local.full_factory(p); };
    else make_local = [&p, &o] { return make_table_local_model(p, o.local); };
    const ScenarioResult r = run_scenario(p, make_local, [](const std::string&) {});
    if (!r.complete) throw SolverError(r.failure);
    std::vector<double> y;
    for (const auto& e : *shared) y.push_back(e.evaluate(r));
    return y;
  };
}

}  // namespace vasotone::sensitivity
