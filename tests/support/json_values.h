#pragma once
// The JSON a test checks is parsed (nlohmann-json, document order kept), not searched as text (issue 16 item 5):
// a value is found whatever the indentation or number format, and output that is not JSON fails the test.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vasotone_test {

namespace detail {
inline void collect(const nlohmann::ordered_json& j, const std::string& key, std::vector<nlohmann::ordered_json>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      if (k == key) out.push_back(v);
      collect(v, key, out);
    }
  } else if (j.is_array()) {
    for (const auto& v : j) collect(v, key, out);
  }
}
}  // namespace detail

// Every value of `key` in the document, depth first in document order (the run's steps in order).
inline std::vector<nlohmann::ordered_json> json_values(const std::string& json_text, const std::string& key) {
  std::vector<nlohmann::ordered_json> out;
  detail::collect(nlohmann::ordered_json::parse(json_text), key, out);
  return out;
}

// The same values as JSON text: strings with their quotes ("\"table\""), numbers in the shortest form that parses
// back to the same double (for std::stod / std::stoi), true / false.
inline std::vector<std::string> values_of(const std::string& json_text, const std::string& key) {
  std::vector<std::string> out;
  for (const auto& v : json_values(json_text, key)) out.push_back(v.dump());
  return out;
}

// Whether some value of `key` equals `json_value`, given as JSON text ("true", "8", "\"1/2\""; numbers compare by
// value: 25 equals 25.0).
inline bool has_value(const std::string& json_text, const std::string& key, const std::string& json_value) {
  const auto want = nlohmann::ordered_json::parse(json_value);
  for (const auto& v : json_values(json_text, key))
    if (v == want) return true;
  return false;
}

}  // namespace vasotone_test
