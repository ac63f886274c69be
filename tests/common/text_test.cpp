// Text of numbers (common/text.h) and the libfmt shapes that replaced printf's in messages and outputs: the same
// characters as the printf formats they replaced, on values of every magnitude and the non-finite ones.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "common/text.h"

using namespace vasotone;

namespace {
std::string printf_text(const char* format, double x) {
  char buf[512];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}
std::vector<double> sample() {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> v = {0.0,
                           -0.0,
                           1.0,
                           -1.0,
                           0.5,
                           2.5,
                           0.125,
                           0.05,
                           0.35,
                           1e-5,
                           1e-4,
                           99999.5,
                           999999.5,
                           1e15,
                           1e16,
                           1e17,
                           5e-324,
                           1e-300,
                           1.7976931348623157e308,
                           inf,
                           -inf,
                           nan,
                           -nan,
                           2.0 / 3.0};
  std::mt19937_64 rng(28);
  std::uniform_real_distribution<double> mantissa(-1, 1);
  std::uniform_int_distribution<int> exponent(-320, 308);
  for (int i = 0; i < 20000; ++i) v.push_back(mantissa(rng) * std::pow(10.0, exponent(rng)));
  std::uniform_int_distribution<long> k(-100000, 100000);
  for (int i = 0; i < 20000; ++i) v.push_back(static_cast<double>(k(rng)) / 20.0);  // ties at one decimal
  return v;
}
}  // namespace

TEST_CASE("text: exact and short_number are printf's %.17g and %g", "[text]") {
  for (double x : sample()) {
    INFO(printf_text("%a", x));
    REQUIRE(text::exact(x) == printf_text("%.17g", x));
    REQUIRE(text::short_number(x) == printf_text("%g", x));
    REQUIRE(text::short_number(x) == printf_text("%.6g", x));
    if (std::isfinite(x)) REQUIRE(std::strtod(text::exact(x).c_str(), nullptr) == x);  // round trip
  }
}

TEST_CASE("text: the fmt shapes of the messages are the printf formats they replaced", "[text]") {
  // {:>W.Pf}: fmt aligns inf and nan to the left when a width is given (printf to the right), so the progress
  // line (runtime/coupling/scenario_runner.cpp) aligns explicitly.
  REQUIRE(fmt::format("{:6.1f}", std::numeric_limits<double>::infinity()) == "inf   ");
  REQUIRE(fmt::format("{:>6.1f}", std::numeric_limits<double>::infinity()) == "   inf");
  const std::vector<std::pair<const char*, const char*>> shapes = {
      {"%.3e", "{:.3e}"}, {"%.3g", "{:.3g}"}, {"%.4g", "{:.4g}"},    {"%.9g", "{:.9g}"},
      {"%.1f", "{:.1f}"}, {"%.4f", "{:.4f}"}, {"%6.1f", "{:>6.1f}"}, {"%5.1f", "{:>5.1f}"}};
  for (double x : sample())
    for (const auto& [c_format, fmt_format] : shapes) {
      INFO(c_format << " of " << printf_text("%a", x));
      REQUIRE(fmt::format(fmt::runtime(fmt_format), x) == printf_text(c_format, x));
    }
}
