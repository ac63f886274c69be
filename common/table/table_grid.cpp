// Grid files of `vasotone tables build` (common/table/table_io.h): TOML with the axes and parameter overrides.
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "common/errors.h"
#include "common/input_file.h"
#include "common/table/table_io.h"
#include "common/units.h"

namespace vasotone::table {

namespace {
std::vector<double> real_list(const toml::table& root, const std::string& key, const std::string& origin) {
  const toml::node* n = root.get(key);
  if (!n) throw InputError(origin + ": " + key + " is required (a list of numbers)");
  const toml::array* arr = n->as_array();
  if (!arr) throw InputError(origin + ": " + key + " must be a list of numbers");
  std::vector<double> v;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& item = *arr->get(i);
    if (auto x = item.as_integer())
      v.push_back(static_cast<double>(x->get()));
    else if (auto f = item.as_floating_point())
      v.push_back(f->get());
    else
      throw InputError(origin + ": " + key + "[" + std::to_string(i) + "] is not a number");
  }
  return v;
}

// The [training] table of a grid file (common/table/table_io.h).
TrainingGrid training_grid(const toml::node& n, const std::string& origin) {
  const toml::table* t = n.as_table();
  if (!t) throw InputError(origin + ": training must be a table ([training])");
  TrainingGrid out;
  for (const auto& [key, node] : *t) {
    const std::string k(key.str());
    if (k != "chemistry_pressures_mmHg" && k != "mechanics_pressures_mmHg" && k != "schedules")
      throw InputError(origin + ": unknown key 'training." + k +
                       "' (allowed: chemistry_pressures_mmHg, mechanics_pressures_mmHg, schedules)");
  }
  for (const char* k : {"chemistry_pressures_mmHg", "mechanics_pressures_mmHg"}) {
    if (!t->get(k)) continue;
    const std::vector<double> v = real_list(*t, k, origin + ": training");
    if (v.empty()) throw InputError(origin + ": training." + k + " must not be empty (omit it for the default)");
    for (double x : v) {
      if (!(x > 0)) throw InputError(origin + ": training." + k + " must be > 0 mmHg");
      (k[0] == 'c' ? out.chemistry_pressures : out.mechanics_pressures).push_back(x * units::mmHg);
    }
  }
  if (t->get("schedules")) {
    const std::vector<double> v = real_list(*t, "schedules", origin + ": training");
    if (v.empty()) throw InputError(origin + ": training.schedules must not be empty (omit it for every schedule)");
    for (double x : v) {
      if (!(x >= 0 && x < 1000 && x == static_cast<int>(x)))
        throw InputError(origin + ": training.schedules must be indices 0, 1, ... of the default schedules");
      out.schedules.push_back(static_cast<int>(x));
    }
  }
  return out;
}
}  // namespace

GridFile parse_grid_toml(const std::string& text, const std::string& origin) {
  toml::table root;
  try {
    check_toml_depth(text, origin);
    root = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << origin << ":" << e.source().begin.line << ": " << e.description();
    throw InputError(msg.str());
  }
  for (const auto& [key, node] : root) {
    const std::string k(key.str());
    if (k != "no_ratio" && k != "mean_pressure_mmHg" && k != "pathology" && k != "regulation" && k != "variants" &&
        k != "set" && k != "regulated_step_responses" && k != "training")
      throw InputError(origin + ": unknown key '" + k +
                       "' (allowed: no_ratio, mean_pressure_mmHg, pathology, regulation, variants, set, "
                       "regulated_step_responses, training)");
  }
  GridFile g;
  g.grid.no_ratio = real_list(root, "no_ratio", origin);
  for (double p : real_list(root, "mean_pressure_mmHg", origin)) g.grid.mean_pressure.push_back(p * units::mmHg);

  std::vector<std::string> pathologies = {"healthy"};
  std::vector<std::pair<std::string, bool>> named;  // (pathology name, regulation) of each variant
  if (const toml::node* n = root.get("pathology")) {
    const toml::array* arr = n->as_array();
    if (!arr) throw InputError(origin + ": pathology must be a list of strings");
    pathologies.clear();
    for (std::size_t i = 0; i < arr->size(); ++i) {
      auto s = arr->get(i)->as_string();
      if (!s) throw InputError(origin + ": pathology[" + std::to_string(i) + "] is not a string");
      pathologies.push_back(s->get());
    }
  }
  std::vector<bool> regulation = {true};
  if (const toml::node* n = root.get("regulation")) {
    const toml::array* arr = n->as_array();
    if (!arr) throw InputError(origin + ": regulation must be a list of booleans, e.g. [true, false]");
    regulation.clear();
    for (std::size_t i = 0; i < arr->size(); ++i) {
      auto b = arr->get(i)->as_boolean();
      if (!b) throw InputError(origin + ": regulation[" + std::to_string(i) + "] is not true/false");
      regulation.push_back(b->get());
    }
  }
  if (const toml::node* n = root.get("variants")) {
    if (root.get("pathology") || root.get("regulation"))
      throw InputError(origin + ": give either variants or pathology/regulation, not both");
    const toml::array* arr = n->as_array();
    if (!arr) throw InputError(origin + ": variants must be a list like [\"healthy\", \"calcified/no-regulation\"]");
    for (std::size_t i = 0; i < arr->size(); ++i) {
      auto s = arr->get(i)->as_string();
      if (!s) throw InputError(origin + ": variants[" + std::to_string(i) + "] is not a string");
      std::string name = s->get();
      bool reg = true;
      const std::string suffix = "/no-regulation";
      if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
        reg = false;
        name.resize(name.size() - suffix.size());
      }
      named.emplace_back(name, reg);
    }
  } else {
    for (const auto& path : pathologies)
      for (bool reg : regulation) named.emplace_back(path, reg);
  }
  if (const toml::node* n = root.get("set")) {
    const toml::array* arr = n->as_array();
    if (!arr) throw InputError(origin + ": set must be a list of \"section.key=value\" strings");
    for (std::size_t i = 0; i < arr->size(); ++i) {
      auto s = arr->get(i)->as_string();
      if (!s) throw InputError(origin + ": set[" + std::to_string(i) + "] is not a string");
      g.overrides.push_back(s->get());
    }
  }
  if (const toml::node* n = root.get("regulated_step_responses")) {
    auto b = n->as_boolean();
    if (!b) throw InputError(origin + ": regulated_step_responses must be true or false");
    g.regulated_step_responses = b->get();
  }
  if (const toml::node* n = root.get("training")) g.training = training_grid(*n, origin);
  try {
    for (const auto& [path, reg] : named) g.grid.variants.push_back({grid_pathology(path), reg});
    g.grid.validate();
  } catch (const InputError& e) {
    throw InputError(origin + ": " + e.what());
  }
  return g;
}

GridFile read_grid_file(const std::string& path) {
  return parse_grid_toml(read_bounded_file(path, "grid file", kMaxTomlBytes), path);
}

}  // namespace vasotone::table
