#include "runtime/network/block_values.h"

#include <cmath>

#include "common/errors.h"
#include "common/text.h"

namespace vasotone::network {

namespace {
std::string number(double x) { return text::exact(x); }  // as an ostream at precision 17: "%.17g"
}  // namespace

BlockValues::BlockValues(std::string block, std::string kind, std::map<std::string, BlockValue> values)
    : block_(std::move(block)), kind_(std::move(kind)), values_(std::move(values)) {}

void BlockValues::fail(const std::string& key, const std::string& what) const {
  throw InputError("block '" + block_ + "' (" + kind_ + "): key '" + key + "' " + what);
}

const BlockValue& BlockValues::take(const std::string& key) {
  auto it = values_.find(key);
  if (it == values_.end()) fail(key, "is required");
  used_.insert(key);
  if (it->second.numbers.empty()) fail(key, "is an empty list");
  return it->second;
}

void BlockValues::check(const std::string& key, double x, Sign sign) const {
  if (!std::isfinite(x)) fail(key, "must be finite, got " + number(x));
  if (sign == Sign::NonNegative && x < 0) fail(key, "must be >= 0, got " + number(x));
  if (sign == Sign::Positive && !(x > 0)) fail(key, "must be > 0, got " + number(x));
}

double BlockValues::scalar(const std::string& key, Sign sign) {
  const BlockValue& v = take(key);
  if (v.list) fail(key, "must be a number, not a list");
  check(key, v.numbers[0], sign);
  return v.numbers[0];
}

double BlockValues::scalar(const std::string& key, double fallback, Sign sign) {
  return has(key) ? scalar(key, sign) : fallback;
}

std::vector<double> BlockValues::list(const std::string& key, std::size_t n, Sign sign) {
  const BlockValue& v = take(key);
  if (n > 0 && v.numbers.size() != n)
    fail(key, "must have " + std::to_string(n) + " entries (one per outlet or end), got " +
                  std::to_string(v.numbers.size()));
  for (double x : v.numbers) check(key, x, sign);
  return v.numbers;
}

TimeSeries BlockValues::series(const std::string& key, Sign sign) {
  const std::vector<double> v = list(key, 0, sign);
  if (v.size() == 1 && !has("t")) return TimeSeries(v[0]);
  const std::vector<double> t = list("t", 0);
  if (t.size() != v.size())
    fail(key, "has " + std::to_string(v.size()) + " samples but 't' has " + std::to_string(t.size()));
  if (v.size() == 1) return TimeSeries(v[0]);
  for (std::size_t k = 1; k < t.size(); ++k)
    if (!(t[k] > t[k - 1]))
      fail("t", "must be strictly increasing (t[" + std::to_string(k) + "] = " + number(t[k]) + ")");
  // The span is the period: finite samples can still span more than a double holds ([-1e308, 1e308]).
  if (!std::isfinite(t.back() - t.front()))
    fail("t", "spans more than a double holds (" + number(t.front()) + " to " + number(t.back()) + ")");
  return TimeSeries(t, v);
}

void BlockValues::finish() const {
  for (const auto& kv : values_)
    if (!used_.count(kv.first)) fail(kv.first, "is not a parameter of " + kind_);
}

}  // namespace vasotone::network
