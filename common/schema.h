#pragma once
// The schema of vasotone's TOML inputs, in one place (docs/development.md "Inputs: one schema"): the types a
// key is declared with and the operations every reader uses on them.
//
// - The parameter registry: each parameter section lists its keys in describe(KeyList&) (common/parameters.h).
//   A key is a KeySpec: its name (with its unit), a typed Binding to the field it sets (never null: a
//   reference of the field's own type), the unit factor to SI, its range, its doc and source. The operations
//   below print a key (canonical text for the hash, JSON, docs) and common/schema_toml.h sets it from a TOML
//   value with every check (type, finite, range, SI overflow, choice name).
// - Choices are enums with their names in common/choices.h; a choice key parses its name once, here.
// - The TOML side (common/schema_toml.h): one document reader for every TOML file (the bounded reader and the
//   nesting guard of common/input_file.h, then toml++, one message format), and TomlFields, the reader of a
//   spec's table against its declared keys (unknown keys refused, values typed, choices parsed to enums).
// This header has no toml++ (it is included by every source that includes common/parameters.h).
#include <functional>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "common/choices.h"
#include "common/json.h"

namespace vasotone {

// The field a key sets, by type. to_si: SI value = config value * to_si (RealKey, RealListKey).
struct RealKey {
  std::reference_wrapper<double> field;
  double to_si = 1.0;
};
struct IntegerKey {
  std::reference_wrapper<int> field;
};
struct BooleanKey {
  std::reference_wrapper<bool> field;
};
struct TextKey {
  std::reference_wrapper<std::string> field;
};
struct RealListKey {  // each entry converted with to_si and range-checked
  std::reference_wrapper<std::vector<double>> field;
  double to_si = 1.0;
};
struct ChoiceKey {                              // an enum (common/choices.h), bound by KeyList::choice<E>
  std::vector<std::string> names;               // Choice<E>::names, in order
  std::function<std::string()> get;             // the name of the field's value
  std::function<bool(const std::string&)> set;  // set the field from a name; false if none of them
};
using Binding = std::variant<RealKey, IntegerKey, BooleanKey, TextKey, RealListKey, ChoiceKey>;

// One config key bound to a field of a section struct.
struct KeySpec {
  enum class Kind { Real, Integer, Boolean, Text, RealList, Choice };  // the order of Binding's alternatives
  std::string name;
  Binding binding;
  double min = -std::numeric_limits<double>::infinity();  // config units
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  std::string doc;
  std::string source;

  Kind kind() const { return static_cast<Kind>(binding.index()); }
  double to_si() const;  // 1 but for real and real-list keys
  // The field of a key of that kind; null for a key of another kind.
  double* real() const;
  std::string* text() const;
  const ChoiceKey* choice() const;
};

// Collects the KeySpecs of one section; the fluent setters refine the last key added.
class KeyList {
 public:
  KeyList& real(const std::string& name, double& field, double to_si, const std::string& doc,
                const std::string& source);
  KeyList& integer(const std::string& name, int& field, const std::string& doc, const std::string& source);
  KeyList& boolean(const std::string& name, bool& field, const std::string& doc, const std::string& source);
  KeyList& text(const std::string& name, std::string& field, const std::string& doc, const std::string& source);
  // An enum key: parsed once from its name (common/choices.h), printed as its name.
  template <class E>
  KeyList& choice(const std::string& name, E& field, const std::string& doc, const std::string& source);
  KeyList& real_list(const std::string& name, std::vector<double>& field, double to_si, const std::string& doc,
                     const std::string& source);
  KeyList& positive();                   // > 0
  KeyList& non_negative();               // >= 0
  KeyList& range(double lo, double hi);  // lo <= v <= hi (config units)
  KeyList& at_most(double hi);           // v <= hi (config units), the lower bound kept
  std::vector<KeySpec>& keys() { return keys_; }

 private:
  KeyList& add(const std::string& name, Binding binding, const std::string& doc, const std::string& source);
  std::vector<KeySpec> keys_;
};

template <class E>
KeyList& KeyList::choice(const std::string& name, E& field, const std::string& doc, const std::string& source) {
  ChoiceKey c{choice_names<E>(), [&field] { return std::string(to_string(field)); },
              [&field](const std::string& v) {
                const std::optional<E> e = parse_choice<E>(v);
                if (e) field = *e;
                return e.has_value();
              }};
  return add(name, std::move(c), doc, source);
}

// ---- operations on keys ----------------------------------------------------------------------------------
// The key of that name; null if none.
const KeySpec* find_key(const std::vector<KeySpec>& keys, const std::string& name);
// "a, b, c": the names, for "unknown key (known: ...)".
std::string key_names(const std::vector<KeySpec>& keys);
// "> 0 and <= 50": the range in config units ("" if unbounded).
std::string key_bounds(const KeySpec& s);
// "allowed" column of docs/parameters.md: the range, "true, false", "text", the choice names.
std::string key_allowed(const KeySpec& s);
// The value in config units, full precision: what the canonical text (the parameter hash) holds. A choice
// prints its name quoted, as a text key: the same bytes the text keys printed, so no hash moved.
std::string key_text(const KeySpec& s);
// The value in config units as JSON (`vasotone params --json`).
Json key_json(const KeySpec& s);
// %.10g of a number: what messages and docs show.
std::string key_number(double v);
// The SI value of a config value v of key s: InputError "WHERE: V is out of range once converted to SI units"
// if it overflows (1e308 min is inf s) or underflows to 0.
double checked_si(double v, const KeySpec& s, const std::string& where);
// v within the key's range; InputError "WHERE: must be RANGE, got V" otherwise (and for a non-finite v).
void check_range(double v, const KeySpec& s, const std::string& where);

}  // namespace vasotone
