// The sensitivity output grammar (runtime/output/output_expression.h) is recursive: its depth and length are bounded
// (issue 27 item 3: 10^5 nested parentheses and 10^6 unary minus / sum / product terms overflowed the stack).
// Expressions within the limits still parse and evaluate to the value written out by hand.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "common/errors.h"
#include "runtime/output/output_expression.h"

using namespace vasotone;

namespace {

std::string error_of(const std::string& text) {
  try {
    OutputExpression e(text, "outputs[0].expression", 3600);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string repeat(const std::string& s, int n) {
  std::string r;
  for (int i = 0; i < n; ++i) r += s;
  return r;
}

ScenarioResult one_step() {
  ScenarioResult r;
  r.tau_b = 2.0;
  r.steps.resize(1);
  return r;
}

}  // namespace

TEST_CASE("output expressions: hostile depths and lengths are refused with a message", "[runtime][io]") {
  CHECK(error_of(repeat("(", 100000) + "1" + repeat(")", 100000)).find("characters, more than 4096") !=
        std::string::npos);
  CHECK(error_of(repeat("-", 1000000) + "1").find("more than 4096") != std::string::npos);
  CHECK(error_of("1" + repeat("+1", 500000)).find("more than 4096") != std::string::npos);
  CHECK(error_of("1" + repeat("*1", 500000)).find("more than 4096") != std::string::npos);
  // Within the length limit, the depth limit: nesting, signs and long chains of terms.
  CHECK(error_of(repeat("(", 1000) + "1" + repeat(")", 1000)).find("nested deeper than 100") != std::string::npos);
  CHECK(error_of(repeat("-", 2000) + "1").find("nested deeper than 100") != std::string::npos);
  CHECK(error_of("1" + repeat("+1", 1500)).find("nested deeper than 100") != std::string::npos);
  CHECK(error_of("1" + repeat("*1", 1500)).find("nested deeper than 100") != std::string::npos);
  // Messages show a short excerpt around the position, not the whole text.
  const std::string e = error_of("1 + " + std::string(3000, 'x'));
  CHECK(e.find("unknown function or name") != std::string::npos);
  CHECK(e.size() < 300);
}

TEST_CASE("output expressions: within the limits they evaluate as written", "[runtime][io]") {
  const ScenarioResult r = one_step();
  CHECK(OutputExpression(repeat("(", 90) + "tau_b_Pa" + repeat(")", 90), "x", 3600).evaluate(r) == 2.0);
  CHECK(OutputExpression(repeat("-", 90) + "3", "x", 3600).evaluate(r) == 3.0);  // an even count of signs
  CHECK(OutputExpression("1" + repeat("+1", 90), "x", 3600).evaluate(r) == 91.0);
  CHECK(OutputExpression("tau_b_Pa" + repeat("*tau_b_Pa", 50), "x", 3600).evaluate(r) == Approx(std::pow(2.0, 51)));
}
