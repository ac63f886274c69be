#include <catch2/catch.hpp>

#include "common/json.h"

TEST_CASE("json: objects keep insertion order and non-finite numbers become null", "[json]") {
  vasotone::Json j = vasotone::Json::object();
  j["b"] = 1.5;
  j["a"] = std::vector<double>{1.0, 2.0};
  j["n"] = std::numeric_limits<double>::quiet_NaN();
  j["s"] = "x\"y";
  REQUIRE(j.dump(0) == R"({"b":1.5,"a":[1, 2],"n":null,"s":"x\"y"})");
}
