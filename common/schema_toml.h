#pragma once
// The TOML side of the schema (common/schema.h): the one way a TOML input is read, and the typed readers of its
// keys. Every TOML file (configs, scenarios, presets, artery files, grid files, sensitivity and calibration
// specs) and every `--set` value goes through read_toml_document / parse_toml_document / parse_toml_value: the
// bounded reader (a regular file, at most kMaxTomlBytes, common/input_file.h), the nesting guard (32 levels,
// before toml++ recurses), toml++ (which refuses a key or table given twice), one message format
// "ORIGIN:LINE:COLUMN: TOML parse error: WHAT".
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "common/errors.h"
#include "common/schema.h"

namespace vasotone {

// A TOML file: read_bounded_file(path, what, kMaxTomlBytes), then parse_toml_document(text, path).
toml::table read_toml_document(const std::string& path, const std::string& what);
// TOML text; `origin` names it in messages (a file's path).
toml::table parse_toml_document(const std::string& text, const std::string& origin);
// The value of a `--set KEY=VALUE`: VALUE as TOML, nesting guarded as a file's. Text that is not TOML: a bare
// word is a string ("cvode"); one with quotes, brackets or '=' is InputError "WHERE: cannot parse value 'VALUE'"
// (Refuse) or a string as well (AsText, the sensitivity spec's --set).
enum class NotToml { Refuse, AsText };
toml::table parse_toml_value(const std::string& value, const std::string& where, NotToml not_toml = NotToml::Refuse);
// The node of parse_toml_value's table.
inline const toml::node& toml_value_node(const toml::table& t) { return *t.get("v"); }

// Sets the key's field from a TOML value with every check (type, finite, range, SI, choice name); `where`
// names the key in messages ("FILE: section.key", "--set section.key").
void set_key(const KeySpec& s, const toml::node& node, const std::string& where);

// A table of a spec read against its declared keys. `origin` is the file, `path` the table's place in it ("" for
// the top level, "sensitivity", "parameters[2]"): a key is named "ORIGIN: PATH.KEY". The constructor refuses a
// key not in `known` ("ORIGIN: PATH.KEY: unknown key (known: a, b, c)"); the getters return nullopt for an
// absent key and refuse a value of another type ("ORIGIN: PATH.KEY: expected a number"). Choices parse through
// common/choices.h, with the registry's message ("...KEY: must be one of "a", "b", got "x"").
class TomlFields {
 public:
  TomlFields(const toml::table& table, std::string origin, std::string path, const std::vector<std::string>& known);
  const std::string& where() const { return where_; }  // "ORIGIN: PATH" (or "ORIGIN")
  std::string at(const std::string& key) const;        // "ORIGIN: PATH.KEY" (or "ORIGIN: KEY")
  bool has(const std::string& key) const { return table_.get(key) != nullptr; }
  const toml::node* node(const std::string& key) const { return table_.get(key); }

  std::optional<double> number(const std::string& key) const;  // an integer or a finite float
  std::optional<long long> integer(const std::string& key) const;
  std::optional<bool> boolean(const std::string& key) const;
  std::optional<std::string> text(const std::string& key) const;
  std::optional<std::vector<std::string>> strings(const std::string& key) const;  // a list (or one string)
  std::optional<std::vector<double>> numbers(const std::string& key) const;       // a list of numbers
  const toml::table* table(const std::string& key) const;                         // null if absent
  const toml::array* array(const std::string& key) const;                         // null if absent
  template <class E>
  std::optional<E> choice(const std::string& key) const {
    const std::optional<std::string> name = text(key);
    if (!name) return std::nullopt;
    return parse<E>(*name, at(key));
  }

 private:
  const toml::table& table_;
  std::string origin_, path_, where_;
};

}  // namespace vasotone
