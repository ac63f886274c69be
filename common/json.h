#pragma once
// A JSON value with ordered object keys, for vasotone's --json output: an nlohmann::ordered_json held behind a
// pointer. Only common/json.cpp includes nlohmann-json's header (~25k lines, 1.8 s of CPU per including source;
// docs/development.md, "CI time"), not the ~20 sources that build JSON through this header.
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace vasotone {

class Json {
 public:
  enum class Type { Null, Bool, Number, String, Array, Object };
  class Member;
  Json();
  Json(bool b);
  Json(double x);
  Json(int x);
  Json(long x);
  Json(std::size_t x);
  Json(const char* s);
  Json(std::string s);
  Json(const std::vector<double>& v);
  Json(const Member& m);  // a copy of the member's value
  Json(const Json& other);
  Json(Json&& other) noexcept;
  Json& operator=(const Json& other);
  Json& operator=(Json&& other) noexcept;
  ~Json();
  static Json array();
  static Json object();

  Member operator[](const std::string& key);  // object: insert (keeps insertion order) or access
  void push_back(Json v);                     // array
  Type type() const;
  // indent > 0: one object member per line; arrays of scalars on one line ("[1, 2.5, null]"), other arrays one
  // element per line. Scalars as nlohmann writes them (doubles: shortest text that reads back to the same bits;
  // non-finite: null; strings: UTF-8, invalid bytes replaced by U+FFFD), except integral doubles below 1e15 in
  // magnitude, written as integers ("60", not "60.0"; -0.0 stays "-0.0").
  std::string dump(int indent = 2) const;

 private:
  struct Value;  // the nlohmann::ordered_json (common/json.cpp)
  Value& value();
  const Value& value() const;
  std::unique_ptr<Value> v_;  // null only after a move: reads as JSON null
};

// j["key"]: the member `key` of j, resolved from j by its key path on every use (an insertion elsewhere in the
// document may move the member in memory). Assigning to it sets the member's value.
class Json::Member {
 public:
  Member(const Member&) = default;
  Member& operator=(const Json& v);
  Member& operator=(const Member& other);  // j["a"] = k["b"]: copies the value (not the reference)
  Member operator[](const std::string& key);
  void push_back(Json v);

 private:
  friend class Json;
  Member(Json* root, std::vector<std::string> path) : root_(root), path_(std::move(path)) {}
  Json* root_;
  std::vector<std::string> path_;
};

// JSON inputs (network files, the Python module's dict): InputError "SOURCE: key 'K' given twice in PATH" when
// an object of `text` holds a key twice (a JSON parser keeps the last silently), PATH the object's place
// ("vessels[0].zero_d_element_values", "the top-level object"). A key-only SAX pass (nlohmann::json::sax_parse
// with a stack of key sets, one per open object): no DOM, about as fast as the parse itself. Text that is not
// valid JSON passes (the parser that reads it reports that).
void check_unique_json_keys(const std::string& text, const std::string& source);

}  // namespace vasotone
