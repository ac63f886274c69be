#pragma once
// A small JSON value with ordered object keys, enough for vasotone's --json output.
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace vasotone {

class Json {
 public:
  enum class Type { Null, Bool, Number, String, Array, Object };
  Json() = default;
  Json(bool b) : type_(Type::Bool), bool_(b) {}
  Json(double x) : type_(Type::Number), num_(x) {}
  Json(int x) : type_(Type::Number), num_(x) {}
  Json(long x) : type_(Type::Number), num_(static_cast<double>(x)) {}
  Json(std::size_t x) : type_(Type::Number), num_(static_cast<double>(x)) {}
  Json(const char* s) : type_(Type::String), str_(s) {}
  Json(std::string s) : type_(Type::String), str_(std::move(s)) {}
  Json(const std::vector<double>& v);
  static Json array();
  static Json object();

  Json& operator[](const std::string& key);  // object: insert or access (keeps insertion order)
  void push_back(Json v);                    // array
  Type type() const { return type_; }
  std::string dump(int indent = 2) const;    // non-finite numbers are written as null

 private:
  void write(std::string& out, int indent, int level) const;
  Type type_ = Type::Null;
  bool bool_ = false;
  double num_ = 0;
  std::string str_;
  std::vector<Json> items_;
  std::vector<std::pair<std::string, Json>> members_;
};

}  // namespace vasotone
