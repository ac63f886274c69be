// Grid files of `vasotone tables build` (common/table/table_io.h): TOML with the axes and parameter overrides.
#include "common/errors.h"
#include "common/input_file.h"
#include "common/schema_toml.h"
#include "common/table/table_io.h"
#include "common/text.h"
#include "common/units.h"

namespace vasotone::table {

namespace {
// The pressures of a [training] key: each > 0 mmHg, in Pa.
std::vector<double> training_pressures(const TomlFields& t, const std::string& key) {
  std::vector<double> out;
  const std::vector<double> values = *t.numbers(key);  // a named copy: a range-for over *optional() dangles
  for (double x : values) {
    if (!(x > 0)) throw InputError(t.at(key) + " must be > 0 mmHg");
    out.push_back(x * units::mmHg);
  }
  if (out.empty()) throw InputError(t.at(key) + " must not be empty (omit it for the default)");
  return out;
}

// The [training] table of a grid file (common/table/table_io.h).
TrainingGrid training_grid(const toml::table& table, const std::string& origin) {
  const TomlFields t(table, origin, "training", {"chemistry_pressures_mmHg", "mechanics_pressures_mmHg", "schedules"});
  TrainingGrid out;
  if (t.has("chemistry_pressures_mmHg")) out.chemistry_pressures = training_pressures(t, "chemistry_pressures_mmHg");
  if (t.has("mechanics_pressures_mmHg")) out.mechanics_pressures = training_pressures(t, "mechanics_pressures_mmHg");
  if (const auto v = t.numbers("schedules")) {
    if (v->empty()) throw InputError(t.at("schedules") + " must not be empty (omit it for every schedule)");
    for (double x : *v) {
      if (!(x >= 0 && x < 1000 && x == static_cast<int>(x)))
        throw InputError(t.at("schedules") + " must be indices 0, 1, ... of the default schedules");
      out.schedules.push_back(static_cast<int>(x));
    }
  }
  return out;
}

// The variants of a grid file: `variants` (names, "/no-regulation" suffixed), or every pathology x regulation.
std::vector<std::pair<std::string, bool>> grid_variants(const TomlFields& f) {
  std::vector<std::pair<std::string, bool>> named;  // (pathology name, regulation) of each variant
  if (const auto variants = f.strings("variants")) {
    if (f.has("pathology") || f.has("regulation"))
      throw InputError(f.where() + ": give either variants or pathology/regulation, not both");
    const std::string suffix = "/no-regulation";
    for (std::string name : *variants) {
      bool reg = true;
      if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
        reg = false;
        name.resize(name.size() - suffix.size());
      }
      named.emplace_back(name, reg);
    }
    return named;
  }
  const std::vector<std::string> pathologies = f.strings("pathology").value_or(std::vector<std::string>{"healthy"});
  std::vector<bool> regulation = {true};
  if (const toml::array* arr = f.array("regulation")) {
    regulation.clear();
    for (std::size_t i = 0; i < arr->size(); ++i) {
      auto b = arr->get(i)->as_boolean();
      if (!b) throw InputError(f.at("regulation") + "[" + std::to_string(i) + "]: expected true or false");
      regulation.push_back(b->get());
    }
  }
  for (const auto& path : pathologies)
    for (bool reg : regulation) named.emplace_back(path, reg);
  return named;
}
}  // namespace

GridFile parse_grid_toml(const std::string& text, const std::string& origin) {
  const toml::table root = parse_toml_document(text, origin);
  const TomlFields f(root, origin, "",
                     {"no_ratio", "mean_pressure_mmHg", "pathology", "regulation", "variants", "set",
                      "regulated_step_responses", "training"});
  GridFile g;
  for (const char* key : {"no_ratio", "mean_pressure_mmHg"})
    if (!f.has(key)) throw InputError(f.at(key) + " is required (a list of numbers)");
  g.grid.no_ratio = *f.numbers("no_ratio");
  const std::vector<double> pressures = *f.numbers("mean_pressure_mmHg");  // named: *optional() would dangle
  for (double p : pressures) {
    if (!(p > 0 && p <= 1e5))  // probe 2026-12-25, D11: 1e306 mmHg started a build that failed as a solver error
      throw InputError(f.at("mean_pressure_mmHg") + ": " + text::short_number(p) + " mmHg is not in (0, 1e5] mmHg");
    g.grid.mean_pressure.push_back(p * units::mmHg);
  }
  const std::vector<std::pair<std::string, bool>> named = grid_variants(f);
  g.overrides = f.strings("set").value_or(std::vector<std::string>{});
  g.regulated_step_responses = f.boolean("regulated_step_responses").value_or(true);
  if (const toml::table* t = f.table("training")) g.training = training_grid(*t, origin);
  try {
    for (const auto& [path, reg] : named) g.grid.variants.push_back({grid_pathology(path), reg});
    g.grid.validate();
  } catch (const InputError& e) {
    throw InputError(origin + ": " + e.what());
  }
  return g;
}

GridFile read_grid_file(const std::string& path) {
  return parse_grid_toml(read_bounded_file(path, "grid file", kMaxTomlBytes), path);  // then parse_toml_document
}

}  // namespace vasotone::table
