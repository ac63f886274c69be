// The spec file of `vasotone sensitivity` and the models a sample runs (runtime/analysis/sensitivity_analysis.h).
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>

#include "common/config.h"
#include "common/errors.h"
#include "common/input_file.h"
#include "common/schema_toml.h"
#include "common/table/table_io.h"
#include "common/units.h"
#include "common/text.h"
#include "runtime/output/output_expression.h"
#include "runtime/coupling/scenario_runner.h"
#include "runtime/analysis/sensitivity_analysis.h"

namespace vasotone::sensitivity {

namespace {


// The CLI's sensitivity.KEY=VALUE into the [sensitivity] table (VALUE as TOML, a bare word as a string).
void override_sensitivity(toml::table& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string key = assignment.substr(std::string("sensitivity.").size(), eq - std::string("sensitivity.").size());
  const std::string value = assignment.substr(eq + 1);
  const toml::table parsed = parse_toml_value(value, "--set " + assignment, NotToml::AsText);  // nesting guarded
  if (!root.get("sensitivity")) root.insert("sensitivity", toml::table{});
  if (!root.get("sensitivity")->as_table()) return;  // [sensitivity] not a table: refused when read
  root.get("sensitivity")->as_table()->insert_or_assign(key, toml_value_node(parsed));
}

// An integer-valued number key within [lo, hi] (the spec's counts are given as numbers: 1024, 1e3).
int count_at(const TomlFields& f, const std::string& key, double fallback, double lo, double hi,
             const std::string& range) {
  const double n = f.number(key).value_or(fallback);
  if (!(n >= lo && n <= hi && n == std::floor(n))) throw InputError(f.at(key) + ": must be an integer " + range);
  return static_cast<int>(n);
}

void read_sensitivity_table(Spec& s, const TomlFields& t) {
  s.model = t.choice<SensitivityModel>("model").value_or(SensitivityModel::Scenario);
  s.scenario = t.text("scenario").value_or("");
  if (const auto set = t.strings("set")) s.set = *set;
  s.base_samples = count_at(t, "base_samples", 1024, 2, 1 << 26, "2 .. 2^26");
  s.estimator.bootstrap = count_at(t, "bootstrap", 1000, 0, 1e6, "0 .. 10^6");
  s.estimator.confidence = t.number("confidence").value_or(0.95);
  if (!(s.estimator.confidence > 0 && s.estimator.confidence < 1))
    throw InputError(t.at("confidence") + ": must be in (0, 1)");
  const double seed = t.number("seed").value_or(20100101);
  if (!(seed >= 0 && seed == std::floor(seed))) throw InputError(t.at("seed") + ": must be a non-negative integer");
  s.estimator.seed = static_cast<std::uint64_t>(seed);
  s.on_failure = t.choice<OnFailure>("on_failure").value_or(OnFailure::Stop);
  s.ishigami_a = t.number("ishigami_a").value_or(7.0);
  s.ishigami_b = t.number("ishigami_b").value_or(0.1);
  if (const auto c = t.numbers("coefficients")) s.coefficients = *c;
}

// Each table of the array `key` of the spec, read with its own TomlFields ("FILE: KEY[k]").
template <class Read>
void read_array_of_tables(const TomlFields& root, const std::string& key, const std::vector<std::string>& known,
                          const Read& read) {
  const toml::array* arr = root.array(key);
  if (!arr) return;
  for (std::size_t k = 0; k < arr->size(); ++k) {
    const std::string path = key + "[" + std::to_string(k) + "]";
    const auto* t = arr->get(k)->as_table();
    if (!t) throw InputError(root.at(path) + ": expected a table [[" + key + "]]");
    read(TomlFields(*t, root.where(), path, known));
  }
}

void read_parameters(Spec& s, const TomlFields& root) {
  read_array_of_tables(
      root, "parameters", {"key", "distribution", "low", "high", "mean", "sd", "set"}, [&s](const TomlFields& t) {
        const std::string& where = t.where();
        ParameterSpec p;
        p.key = t.text("key").value_or("");
        if (p.key.empty()) throw InputError(where + ": 'key' is required (a --set key, section.key)");
        p.set = t.text("set").value_or("");
        if (!p.set.empty() && (p.set.find("{}") == std::string::npos || p.set.find('=') == std::string::npos))
          throw InputError(t.at("set") + ": expected \"section.key=...{}...\" with {} standing for the value");
        const DistributionKind kind = t.choice<DistributionKind>("distribution").value_or(DistributionKind::Uniform);
        const bool normal = kind == DistributionKind::Normal;
        const char* first = normal ? "mean" : "low";
        const char* second = normal ? "sd" : "high";
        for (const char* k : {first, second})
          if (!t.has(k)) throw InputError(where + ": '" + k + "' is required");
        p.dist = make_distribution(kind, *t.number(first), *t.number(second), where + " '" + p.key + "'");
        for (const auto& q : s.parameters)
          if (q.key == p.key) throw InputError(where + ": '" + p.key + "' is listed twice");
        s.parameters.push_back(p);
      });
}

void read_outputs(Spec& s, const TomlFields& root) {
  read_array_of_tables(root, "outputs", {"name", "expression", "units"}, [&s](const TomlFields& t) {
    const std::string& where = t.where();
    OutputSpec o;
    o.name = t.text("name").value_or("");
    o.expression = t.text("expression").value_or("");
    o.units = t.text("units").value_or("");
    if (o.name.empty() || o.expression.empty()) throw InputError(where + ": 'name' and 'expression' are required");
    for (char c : o.name)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-')
        throw InputError(where + ": name '" + o.name + "' may hold letters, digits, _ and - only");
    for (const auto& q : s.outputs)
      if (q.name == o.name) throw InputError(where + ": output '" + o.name + "' is listed twice");
    s.outputs.push_back(o);
  });
}

// The analytic models' parameters and output.
void complete_analytic(Spec& s) {
  if (s.model == SensitivityModel::Ishigami) {
    if (s.parameters.empty())
      for (int i = 1; i <= 3; ++i)
        s.parameters.push_back({"x" + std::to_string(i),
                                make_distribution(DistributionKind::Uniform, -units::pi, units::pi, "ishigami"), ""});
    if (s.parameters.size() != 3) throw InputError(s.file + ": the ishigami model has 3 parameters, the spec lists " + std::to_string(s.parameters.size()));
  } else {
    if (s.coefficients.empty()) throw InputError(s.file + ": the linear model needs sensitivity.coefficients");
    if (s.parameters.empty())
      for (std::size_t i = 1; i <= s.coefficients.size(); ++i)
        s.parameters.push_back(
            {"x" + std::to_string(i), make_distribution(DistributionKind::Uniform, 0, 1, "linear"), ""});
    if (s.parameters.size() != s.coefficients.size())
      throw InputError(s.file + ": the linear model needs one parameter per coefficient");
  }
  const std::string model = to_string(s.model);
  if (!s.outputs.empty()) throw InputError(s.file + ": the " + model + " model has one output, y: no [[outputs]]");
  s.outputs.push_back({"y", model, "1"});
}

}  // namespace

std::string ParameterSpec::assignment(double value) const {
  if (set.empty()) return key + "=" + text::exact(value);
  std::string s = set;
  for (auto at = s.find("{}"); at != std::string::npos; at = s.find("{}", at)) s.replace(at, 2, text::exact(value));
  return s;
}

std::vector<std::string> Spec::names() const {
  std::vector<std::string> n;
  for (const auto& p : parameters) n.push_back(p.key);
  return n;
}

Spec read_spec(const std::string& path, const std::vector<std::string>& overrides) {
  toml::table root = read_toml_document(path, "sensitivity spec");  // regular, bounded, nesting checked
  Spec s;
  s.file = path;
  for (const auto& o : overrides) {
    if (o.find('=') == std::string::npos) throw InputError("--set " + o + ": expected section.key=value");
    if (o.rfind("sensitivity.", 0) == 0) override_sensitivity(root, o);
  }
  const TomlFields f(root, path, "", {"sensitivity", "parameters", "outputs"});
  if (const toml::table* t = f.table("sensitivity"))
    read_sensitivity_table(s, TomlFields(*t, path, "sensitivity",
                                         {"model", "scenario", "set", "base_samples", "bootstrap", "confidence", "seed",
                                          "on_failure", "ishigami_a", "ishigami_b", "coefficients"}));
  for (const auto& o : overrides)
    if (o.rfind("sensitivity.", 0) != 0) s.set.push_back(o);
  read_parameters(s, f);
  read_outputs(s, f);
  if (s.model != SensitivityModel::Scenario) return complete_analytic(s), s;
  if (s.scenario.empty()) throw InputError(path + ": sensitivity.scenario is required (the scenario file of the runs)");
  const std::filesystem::path sc(s.scenario);
  if (sc.is_relative()) s.scenario = (std::filesystem::path(path).parent_path() / sc).lexically_normal().string();
  if (s.parameters.empty()) throw InputError(path + ": no [[parameters]] to vary");
  if (s.outputs.empty()) throw InputError(path + ": no [[outputs]] to analyse");
  return s;
}

// ---- models ----------------------------------------------------------------------------------------------
SampleModel analytic_model(const Spec& spec) {
  if (spec.model == SensitivityModel::Ishigami) {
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
  if (spec.model == SensitivityModel::Ishigami) return ishigami_exact(spec.ishigami_a, spec.ishigami_b);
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
