#include "common/json.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace vasotone {

Json::Json(const std::vector<double>& v) : type_(Type::Array) {
  items_.reserve(v.size());
  for (double x : v) items_.emplace_back(x);
}
Json Json::array() {
  Json j;
  j.type_ = Type::Array;
  return j;
}
Json Json::object() {
  Json j;
  j.type_ = Type::Object;
  return j;
}
Json& Json::operator[](const std::string& key) {
  if (type_ == Type::Null) type_ = Type::Object;
  for (auto& [k, v] : members_)
    if (k == key) return v;
  members_.emplace_back(key, Json());
  return members_.back().second;
}
void Json::push_back(Json v) {
  if (type_ == Type::Null) type_ = Type::Array;
  items_.push_back(std::move(v));
}

namespace {
void escape(std::string& out, const std::string& s) {
  out += '"';
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
}
}  // namespace

void Json::write(std::string& out, int indent, int level) const {
  const std::string pad = indent > 0 ? "\n" + std::string(static_cast<size_t>(indent * (level + 1)), ' ') : "";
  const std::string pad_end = indent > 0 ? "\n" + std::string(static_cast<size_t>(indent * level), ' ') : "";
  switch (type_) {
    case Type::Null: out += "null"; break;
    case Type::Bool: out += bool_ ? "true" : "false"; break;
    case Type::Number: {
      if (!std::isfinite(num_)) {
        out += "null";
      } else if (num_ == std::floor(num_) && std::fabs(num_) < 1e15) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.0f", num_);
        out += buf;
      } else {
        // The shortest text that reads back to the same double (std::to_chars without a precision): every
        // number printed by --json round-trips bit for bit.
        char buf[32];
        const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, num_);
        out.append(buf, r.ptr);
      }
      break;
    }
    case Type::String: escape(out, str_); break;
    case Type::Array: {
      out += '[';
      // Arrays of numbers stay on one line: easier to read and diff.
      bool flat = true;
      for (const auto& v : items_) flat = flat && (v.type_ != Type::Array && v.type_ != Type::Object);
      for (size_t i = 0; i < items_.size(); ++i) {
        if (i) out += flat ? ", " : ",";
        if (!flat) out += pad;
        items_[i].write(out, indent, level + 1);
      }
      if (!flat && !items_.empty()) out += pad_end;
      out += ']';
      break;
    }
    case Type::Object: {
      out += '{';
      for (size_t i = 0; i < members_.size(); ++i) {
        if (i) out += ',';
        out += pad;
        escape(out, members_[i].first);
        out += indent > 0 ? ": " : ":";
        members_[i].second.write(out, indent, level + 1);
      }
      if (!members_.empty()) out += pad_end;
      out += '}';
      break;
    }
  }
}

std::string Json::dump(int indent) const {
  std::string out;
  write(out, indent, 0);
  return out;
}

}  // namespace vasotone
