#include "common/json.h"

#include <cmath>
#include <cstdint>
#include <memory>
#include <unordered_set>

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/input_file.h"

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

namespace {
// The SAX handler of check_unique_json_keys: one frame per open object or array (reused by depth, so a file of
// 10^6 small blocks allocates nothing per block); an object's keys in a short list, in a hash set beyond 32.
class UniqueKeys : public nlohmann::json_sax<nlohmann::json> {
 public:
  std::string duplicate, path;  // set when a key repeats

  bool null() override { return element(); }
  bool boolean(bool) override { return element(); }
  bool number_integer(number_integer_t) override { return element(); }
  bool number_unsigned(number_unsigned_t) override { return element(); }
  bool number_float(number_float_t, const string_t&) override { return element(); }
  bool string(string_t&) override { return element(); }
  bool binary(binary_t&) override { return element(); }
  bool start_object(std::size_t) override { return open(true); }
  bool start_array(std::size_t) override { return open(false); }
  bool end_object() override { return --depth_, true; }
  bool end_array() override { return --depth_, true; }
  bool key(string_t& k) override {
    Frame& f = frames_[depth_ - 1];
    if (f.count < kShort) {
      for (std::size_t i = 0; i < f.count; ++i)
        if (f.keys[i] == k) return repeated(k);
      if (f.keys.size() == f.count) f.keys.emplace_back();
      f.keys[f.count] = k;
    } else {
      if (!f.many) f.many = std::make_unique<std::unordered_set<std::string>>(f.keys.begin(), f.keys.end());
      if (!f.many->insert(k).second) return repeated(k);
    }
    ++f.count;
    f.key = k;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;  // not JSON: the reader's own parse says so
  }

 private:
  static constexpr std::size_t kShort = 32;
  struct Frame {
    bool object = false;
    std::vector<std::string> keys;  // the first `count` are this object's
    std::size_t count = 0;
    std::unique_ptr<std::unordered_set<std::string>> many;  // all keys, once there are kShort
    std::string key;                                        // the current member's
    long index = -1;                                        // arrays: the current element's
  };
  bool element() {
    if (depth_ > 0 && !frames_[depth_ - 1].object) ++frames_[depth_ - 1].index;
    return true;
  }
  bool open(bool object) {
    element();
    if (frames_.size() == depth_) frames_.emplace_back();
    Frame& f = frames_[depth_++];
    f.object = object;
    f.count = 0;
    f.many.reset();
    f.index = -1;
    return true;
  }
  bool repeated(const std::string& k) {
    duplicate = k;
    for (std::size_t i = 0; i + 1 < depth_; ++i)
      path +=
          frames_[i].object ? (path.empty() ? "" : ".") + frames_[i].key : "[" + std::to_string(frames_[i].index) + "]";
    if (path.empty()) path = "the top-level object";
    return false;
  }
  std::vector<Frame> frames_;
  std::size_t depth_ = 0;
};
}  // namespace

void check_unique_json_keys(const std::string& text, const std::string& source) {
  UniqueKeys keys;
  nlohmann::json::sax_parse(text, &keys, nlohmann::json::input_format_t::json);
  if (!keys.duplicate.empty())
    throw InputError(source + ": key '" + printable_message(keys.duplicate, 200) + "' given twice in " +
                     printable_message(keys.path, 400) + " (JSON would keep the last silently)");
}

}  // namespace vasotone
