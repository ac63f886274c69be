// The schema of vasotone's TOML inputs (common/schema.h, common/schema_toml.h): the key types and their
// operations, the one TOML document reader, the typed readers of a spec's keys.
#include "common/schema.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <fmt/format.h>

#include "common/errors.h"
#include "common/input_file.h"
#include "common/schema_toml.h"
#include "common/text.h"

namespace vasotone {

// ---- KeySpec, KeyList ------------------------------------------------------------------------------------
double KeySpec::to_si() const {
  if (const auto* r = std::get_if<RealKey>(&binding)) return r->to_si;
  if (const auto* l = std::get_if<RealListKey>(&binding)) return l->to_si;
  return 1.0;
}
double* KeySpec::real() const {
  const auto* r = std::get_if<RealKey>(&binding);
  return r ? &r->field.get() : nullptr;
}
std::string* KeySpec::text() const {
  const auto* t = std::get_if<TextKey>(&binding);
  return t ? &t->field.get() : nullptr;
}
const ChoiceKey* KeySpec::choice() const { return std::get_if<ChoiceKey>(&binding); }

KeyList& KeyList::add(const std::string& name, Binding binding, const std::string& doc, const std::string& source) {
  KeySpec s{name, std::move(binding)};
  s.doc = doc;
  s.source = source;
  keys_.push_back(std::move(s));
  return *this;
}
KeyList& KeyList::real(const std::string& name, double& field, double to_si, const std::string& doc,
                       const std::string& source) {
  return add(name, RealKey{field, to_si}, doc, source);
}
KeyList& KeyList::integer(const std::string& name, int& field, const std::string& doc, const std::string& source) {
  return add(name, IntegerKey{field}, doc, source);
}
KeyList& KeyList::boolean(const std::string& name, bool& field, const std::string& doc, const std::string& source) {
  return add(name, BooleanKey{field}, doc, source);
}
KeyList& KeyList::text(const std::string& name, std::string& field, const std::string& doc, const std::string& source) {
  return add(name, TextKey{field}, doc, source);
}
KeyList& KeyList::real_list(const std::string& name, std::vector<double>& field, double to_si, const std::string& doc,
                            const std::string& source) {
  return add(name, RealListKey{field, to_si}, doc, source);
}
KeyList& KeyList::positive() {
  keys_.back().min = 0.0;
  keys_.back().min_exclusive = true;
  return *this;
}
KeyList& KeyList::non_negative() {
  keys_.back().min = 0.0;
  keys_.back().min_exclusive = false;
  return *this;
}
KeyList& KeyList::at_most(double hi) {
  keys_.back().max = hi;
  return *this;
}
KeyList& KeyList::range(double lo, double hi) {
  keys_.back().min = lo;
  keys_.back().max = hi;
  keys_.back().min_exclusive = false;
  return *this;
}

// ---- operations on keys ----------------------------------------------------------------------------------
std::string key_number(double v) { return fmt::format("{:.10g}", v); }

const KeySpec* find_key(const std::vector<KeySpec>& keys, const std::string& name) {
  for (const auto& k : keys)
    if (k.name == name) return &k;
  return nullptr;
}

std::string key_names(const std::vector<KeySpec>& keys) {
  std::string out;
  for (const auto& k : keys) out += (out.empty() ? "" : ", ") + k.name;
  return out;
}

std::string key_bounds(const KeySpec& s) {
  std::string out;
  if (std::isfinite(s.min)) out += (s.min_exclusive ? "> " : ">= ") + key_number(s.min);
  if (std::isfinite(s.max)) out += (out.empty() ? "" : " and ") + std::string("<= ") + key_number(s.max);
  return out;
}

std::string key_allowed(const KeySpec& s) {
  switch (s.kind()) {
    case KeySpec::Kind::Boolean:
      return "true, false";
    case KeySpec::Kind::RealList:
      return "list, each " + key_bounds(s);
    case KeySpec::Kind::Text:
      return "text";
    case KeySpec::Kind::Choice: {
      std::string allowed;
      for (const auto& c : s.choice()->names) allowed += (allowed.empty() ? "" : ", ") + ("`\"" + c + "\"`");
      return allowed;
    }
    default:
      return key_bounds(s);
  }
}

namespace {
struct TextOf {
  std::string operator()(const RealKey& k) const { return text::exact(k.field.get() / k.to_si); }
  std::string operator()(const IntegerKey& k) const { return std::to_string(k.field.get()); }
  std::string operator()(const BooleanKey& k) const { return k.field.get() ? "true" : "false"; }
  std::string operator()(const TextKey& k) const { return "\"" + k.field.get() + "\""; }
  std::string operator()(const ChoiceKey& k) const { return "\"" + k.get() + "\""; }  // as a text key: the hash holds
  std::string operator()(const RealListKey& k) const {
    std::string out = "[";
    for (std::size_t i = 0; i < k.field.get().size(); ++i) out += (i ? ", " : "") + text::exact(k.field.get()[i] / k.to_si);
    return out + "]";
  }
};
struct JsonOf {
  Json operator()(const RealKey& k) const { return Json(k.field.get() / k.to_si); }
  Json operator()(const IntegerKey& k) const { return Json(k.field.get()); }
  Json operator()(const BooleanKey& k) const { return Json(k.field.get()); }
  Json operator()(const TextKey& k) const { return Json(k.field.get()); }
  Json operator()(const ChoiceKey& k) const { return Json(k.get()); }  // the name, as the text keys printed it
  Json operator()(const RealListKey& k) const {
    Json a = Json::array();
    for (double v : k.field.get()) a.push_back(Json(v / k.to_si));
    return a;
  }
};
}  // namespace

std::string key_text(const KeySpec& s) { return std::visit(TextOf{}, s.binding); }
Json key_json(const KeySpec& s) { return std::visit(JsonOf{}, s.binding); }

double checked_si(double v, const KeySpec& s, const std::string& where) {
  const double si = v * s.to_si();
  if (!std::isfinite(si) || (si == 0 && v != 0))
    throw InputError(where + ": " + key_number(v) + " is out of range once converted to SI units (x " +
                     key_number(s.to_si()) + ")");
  return si;
}

void check_range(double v, const KeySpec& s, const std::string& where) {
  if (!std::isfinite(v)) throw InputError(where + ": must be finite, got " + key_number(v));
  const bool low = s.min_exclusive ? !(v > s.min) : !(v >= s.min);
  if (low || v > s.max) throw InputError(where + ": must be " + key_bounds(s) + ", got " + key_number(v));
}

// ---- TOML documents --------------------------------------------------------------------------------------
toml::table parse_toml_document(const std::string& text, const std::string& origin) {
  check_toml_depth(text, origin);  // before toml++, which recurses per level
  try {
    return toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(origin + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                     ": TOML parse error: " + std::string(e.description()));
  }
}

toml::table read_toml_document(const std::string& path, const std::string& what) {
  return parse_toml_document(read_bounded_file(path, what, kMaxTomlBytes), path);
}

toml::table parse_toml_value(const std::string& value, const std::string& where, NotToml not_toml) {
  check_toml_depth("v = " + value, where);
  try {
    return toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    const bool bare = value.find_first_of("\"'[]{}=") == std::string::npos;
    if (!bare && not_toml == NotToml::Refuse) throw InputError(where + ": cannot parse value '" + value + "'");
    return toml::table{{"v", value}};
  }
}

// ---- setting a key from TOML -----------------------------------------------------------------------------
namespace {
std::optional<double> toml_number(const toml::node& node) {
  if (auto i = node.as_integer()) return static_cast<double>(i->get());
  if (auto f = node.as_floating_point()) return f->get();
  return std::nullopt;
}

struct SetFrom {
  const KeySpec& s;
  const toml::node& node;
  const std::string& where;
  void operator()(const RealKey& k) const {
    const std::optional<double> v = toml_number(node);
    if (!v) throw InputError(where + ": expected a number");
    check_range(*v, s, where);
    k.field.get() = checked_si(*v, s, where);
  }
  void operator()(const IntegerKey& k) const {
    auto i = node.as_integer();
    if (!i) throw InputError(where + ": expected an integer");
    const double v = static_cast<double>(i->get());
    if (v < s.min || v > s.max) throw InputError(where + ": must be " + key_bounds(s) + ", got " + key_number(v));
    if (v < -2147483648.0 || v > 2147483647.0) throw InputError(where + ": " + key_number(v) + " does not fit an int");
    k.field.get() = static_cast<int>(i->get());
  }
  void operator()(const BooleanKey& k) const {
    auto b = node.as_boolean();
    if (!b) throw InputError(where + ": expected true or false");
    k.field.get() = b->get();
  }
  void operator()(const TextKey& k) const {
    auto t = node.as_string();
    if (!t) throw InputError(where + ": expected a string");
    k.field.get() = t->get();
  }
  void operator()(const ChoiceKey& k) const {  // parsed here, once: the code sees the enum
    auto t = node.as_string();
    if (!t) throw InputError(where + ": expected a string");
    if (!k.set(t->get())) throw_choice_error(where, k.names, t->get());
  }
  void operator()(const RealListKey& k) const {
    auto arr = node.as_array();
    if (!arr) throw InputError(where + ": expected a list of numbers, e.g. [0, 5, 10]");
    std::vector<double> out;
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const std::string at = where + "[" + std::to_string(i) + "]";
      const std::optional<double> v = toml_number(*arr->get(i));
      if (!v) throw InputError(at + ": expected a number");
      if (!std::isfinite(*v)) throw InputError(at + ": must be finite");
      check_range(*v, s, at);
      out.push_back(checked_si(*v, s, at));
    }
    k.field.get() = out;
  }
};
}  // namespace

void set_key(const KeySpec& s, const toml::node& node, const std::string& where) {
  std::visit(SetFrom{s, node, where}, s.binding);
}

// ---- TomlFields ------------------------------------------------------------------------------------------
TomlFields::TomlFields(const toml::table& table, std::string origin, std::string path,
                       const std::vector<std::string>& known)
    : table_(table), origin_(std::move(origin)), path_(std::move(path)),
      where_(path_.empty() ? origin_ : origin_ + ": " + path_) {
  for (const auto& [k, v] : table_) {
    const std::string key(k.str());
    bool ok = false;
    for (const auto& n : known) ok = ok || n == key;
    if (ok) continue;
    std::string list;
    for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
    throw InputError(at(sanitised_excerpt(key)) + ": unknown key (known: " + list + ")");
  }
}

std::string TomlFields::at(const std::string& key) const {
  return origin_ + ": " + (path_.empty() ? key : path_ + "." + key);
}

std::optional<double> TomlFields::number(const std::string& key) const {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  const std::optional<double> v = toml_number(*n);
  if (!v) throw InputError(at(key) + ": expected a number");
  if (!std::isfinite(*v)) throw InputError(at(key) + ": must be finite");
  return v;
}

std::optional<long long> TomlFields::integer(const std::string& key) const {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  if (auto i = n->as_integer()) return i->get();
  throw InputError(at(key) + ": expected an integer");
}

std::optional<bool> TomlFields::boolean(const std::string& key) const {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  if (auto b = n->as_boolean()) return b->get();
  throw InputError(at(key) + ": expected true or false");
}

std::optional<std::string> TomlFields::text(const std::string& key) const {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  if (auto s = n->as_string()) return s->get();
  throw InputError(at(key) + ": expected a string");
}

std::optional<std::vector<std::string>> TomlFields::strings(const std::string& key) const {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  if (auto s = n->as_string()) return std::vector<std::string>{s->get()};
  auto a = n->as_array();
  if (!a) throw InputError(at(key) + ": expected a list of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    auto s = a->get(i)->as_string();
    if (!s) throw InputError(at(key) + "[" + std::to_string(i) + "]: expected a string");
    out.push_back(s->get());
  }
  return out;
}

std::optional<std::vector<double>> TomlFields::numbers(const std::string& key) const {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  auto a = n->as_array();
  if (!a) throw InputError(at(key) + ": expected a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::optional<double> v = toml_number(*a->get(i));
    if (!v) throw InputError(at(key) + "[" + std::to_string(i) + "]: expected a number");
    out.push_back(*v);
  }
  return out;
}

const toml::table* TomlFields::table(const std::string& key) const {
  const toml::node* n = node(key);
  if (!n) return nullptr;
  if (auto t = n->as_table()) return t;
  throw InputError(at(key) + ": expected a table");
}

const toml::array* TomlFields::array(const std::string& key) const {
  const toml::node* n = node(key);
  if (!n) return nullptr;
  if (auto a = n->as_array()) return a;
  throw InputError(at(key) + ": expected an array");
}

}  // namespace vasotone
