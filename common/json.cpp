#include "common/json.h"

#include <cmath>
#include <cstdint>

#include <nlohmann/json.hpp>

namespace vasotone {

using nlohmann::ordered_json;

// NOLINTNEXTLINE(bugprone-exception-escape): its implicit move is ordered_json's, declared noexcept by nlohmann
struct Json::Value {
  ordered_json j;
};

Json::Json() : v_(std::make_unique<Value>()) {}
Json::Json(bool b) : v_(std::make_unique<Value>(Value{b})) {}
Json::Json(double x) : v_(std::make_unique<Value>(Value{x})) {}
Json::Json(int x) : v_(std::make_unique<Value>(Value{x})) {}
Json::Json(long x) : v_(std::make_unique<Value>(Value{x})) {}
Json::Json(std::size_t x) : v_(std::make_unique<Value>(Value{x})) {}
Json::Json(const char* s) : v_(std::make_unique<Value>(Value{s})) {}
Json::Json(std::string s) : v_(std::make_unique<Value>(Value{std::move(s)})) {}
Json::Json(const std::vector<double>& v) : v_(std::make_unique<Value>(Value{ordered_json::array()})) {
  for (double x : v) v_->j.push_back(x);
}
Json::Json(const Json& other) : v_(std::make_unique<Value>(other.value())) {}
Json::Json(Json&& other) noexcept = default;
Json& Json::operator=(const Json& other) {
  if (this != &other) value() = other.value();
  return *this;
}
Json& Json::operator=(Json&& other) noexcept = default;
Json::~Json() = default;

Json Json::array() {
  Json a;
  a.v_->j = ordered_json::array();
  return a;
}
Json Json::object() {
  Json o;
  o.v_->j = ordered_json::object();
  return o;
}

Json::Value& Json::value() {
  if (!v_) v_ = std::make_unique<Value>();
  return *v_;
}
const Json::Value& Json::value() const {
  static const Value null;
  return v_ ? *v_ : null;
}

namespace {
// The member at `path` from `root`, created (null) where missing, as Json::operator[] always did.
ordered_json& at(ordered_json& root, const std::vector<std::string>& path) {
  ordered_json* v = &root;
  for (const auto& key : path) v = &(*v)[key];
  return *v;
}
}  // namespace

Json::Member Json::operator[](const std::string& key) {
  value().j[key];  // inserted now, so that the document keeps the order of first access
  return Member(this, {key});
}
void Json::push_back(Json v) { value().j.push_back(std::move(v.value().j)); }

Json::Json(const Member& m) : v_(std::make_unique<Value>(Value{at(m.root_->value().j, m.path_)})) {}
Json::Member& Json::Member::operator=(const Json& v) {
  at(root_->value().j, path_) = v.value().j;
  return *this;
}
Json::Member& Json::Member::operator=(const Member& other) {
  if (this != &other) *this = Json(other);
  return *this;
}
Json::Member Json::Member::operator[](const std::string& key) {
  std::vector<std::string> path = path_;
  path.push_back(key);
  at(root_->value().j, path);
  return Member(root_, std::move(path));
}
void Json::Member::push_back(Json v) { at(root_->value().j, path_).push_back(std::move(v.value().j)); }

Json::Type Json::type() const {
  const ordered_json& j = value().j;
  if (j.is_boolean()) return Type::Bool;
  if (j.is_number()) return Type::Number;
  if (j.is_string()) return Type::String;
  if (j.is_array()) return Type::Array;
  if (j.is_object()) return Type::Object;
  return Type::Null;
}

namespace {

// One scalar as nlohmann writes it (escaping, UTF-8 with invalid bytes replaced, doubles in the shortest text that
// reads back to the same bits, NaN and infinities as null), except integral doubles: "60" as before, not "60.0".
void write_scalar(std::string& out, const ordered_json& v) {
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (std::isfinite(x) && x == std::floor(x) && std::fabs(x) < 1e15 && !(x == 0 && std::signbit(x))) {
      out += std::to_string(static_cast<std::int64_t>(x));
      return;
    }
  }
  out += v.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
}

// The layout of vasotone's JSON since its first version (nlohmann's dump(2) would put each number of an array on
// its own line): objects one member per line, arrays of scalars on one line, other arrays one element per line.
void write(std::string& out, const ordered_json& v, int indent, int level) {
  const std::string pad = indent > 0 ? "\n" + std::string(static_cast<std::size_t>(indent * (level + 1)), ' ') : "";
  const std::string pad_end = indent > 0 ? "\n" + std::string(static_cast<std::size_t>(indent * level), ' ') : "";
  if (v.is_array()) {
    bool flat = true;
    for (const auto& e : v) flat = flat && !e.is_structured();
    out += '[';
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i) out += flat ? ", " : ",";
      if (!flat) out += pad;
      write(out, v[i], indent, level + 1);
    }
    if (!flat && !v.empty()) out += pad_end;
    out += ']';
  } else if (v.is_object()) {
    out += '{';
    bool first = true;
    for (const auto& [key, member] : v.items()) {
      if (!first) out += ',';
      first = false;
      out += pad;
      write_scalar(out, ordered_json(key));
      out += indent > 0 ? ": " : ":";
      write(out, member, indent, level + 1);
    }
    if (!v.empty()) out += pad_end;
    out += '}';
  } else {
    write_scalar(out, v);
  }
}

}  // namespace

std::string Json::dump(int indent) const {
  std::string out;
  write(out, value().j, indent, 0);
  return out;
}

}  // namespace vasotone
