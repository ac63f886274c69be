#pragma once
// The values of one block as the file gives them (a block's `zero_d_element_values`, `bc_values` or
// `junction_values`), read by the element's constructor: each key taken once, checked (finite, sign), and every
// key left over an error (`_`-prefixed comment keys are dropped by the reader). Messages name the block, its kind
// and the key: "block 'OUT' (RCR): key 'Rd' must be >= 0, got -1".
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "runtime/network/time_series.h"

namespace vasotone::network {

struct BlockValue {
  std::vector<double> numbers;
  bool list = false;  // given as a JSON list (a one-element list is a constant series)
};

enum class Sign { Any, NonNegative, Positive };

class BlockValues {
 public:
  BlockValues(std::string block, std::string kind, std::map<std::string, BlockValue> values = {});
  const std::string& block() const { return block_; }
  const std::string& kind() const { return kind_; }

  bool has(const std::string& key) const { return values_.count(key) > 0; }
  double scalar(const std::string& key, Sign sign = Sign::Any);
  double scalar(const std::string& key, double fallback, Sign sign = Sign::Any);
  // A list (a scalar reads as a one-element list); n > 0: exactly n entries.
  std::vector<double> list(const std::string& key, std::size_t n, Sign sign = Sign::Any);
  // A time series: `key` (a number, or a list) with the block's `t` (needed when the list has more than one
  // entry; strictly increasing, same length).
  TimeSeries series(const std::string& key, Sign sign = Sign::Any);
  // InputError naming the first key no constructor asked for.
  void finish() const;
  // A vessel's `vessel_length` (file units), when the file gives one: not a value of the element (no element
  // reads it; a study's active vessel takes it as its default length, runtime/global/file_network.h).
  void set_vessel_length(double length) { vessel_length_ = length; }
  std::optional<double> vessel_length() const { return vessel_length_; }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  const BlockValue& take(const std::string& key);
  void check(const std::string& key, double x, Sign sign) const;
  std::string block_, kind_;
  std::map<std::string, BlockValue> values_;
  std::set<std::string> used_;
  std::optional<double> vessel_length_;
};

}  // namespace vasotone::network
