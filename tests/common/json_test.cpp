#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include <nlohmann/json.hpp>

#include "common/json.h"

using vasotone::Json;

namespace {
std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
double from_bits(std::uint64_t b) {
  double x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}
}  // namespace

TEST_CASE("json: objects keep insertion order and non-finite numbers become null", "[json]") {
  Json j = Json::object();
  j["b"] = 1.5;
  j["a"] = std::vector<double>{1.0, 2.0};
  j["n"] = std::numeric_limits<double>::quiet_NaN();
  j["s"] = "x\"y";
  REQUIRE(j.dump(0) == R"({"b":1.5,"a":[1, 2],"n":null,"s":"x\"y"})");
}

TEST_CASE("json: the layout of dump(2) (members and containers one per line, scalar arrays on one line)", "[json]") {
  Json j = Json::object();
  j["empty_object"] = Json::object();
  j["empty_array"] = Json::array();
  j["numbers"] = std::vector<double>{60.0, -0.0, 0.25, 1e15, -3.0};
  Json rows = Json::array();
  Json row = Json::object();
  row["x"] = 1;
  rows.push_back(row);
  rows.push_back(Json::array());
  j["rows"] = rows;
  j["t"] = true;
  j["null"] = Json();
  CHECK(j.dump(2) ==
        "{\n"
        "  \"empty_object\": {},\n"
        "  \"empty_array\": [],\n"
        "  \"numbers\": [60, -0.0, 0.25, 1e+15, -3],\n"
        "  \"rows\": [\n"
        "    {\n"
        "      \"x\": 1\n"
        "    },\n"
        "    []\n"
        "  ],\n"
        "  \"t\": true,\n"
        "  \"null\": null\n"
        "}");
  CHECK(Json::object().dump(2) == "{}");
  CHECK(Json::array().dump(2) == "[]");
  CHECK(Json().dump() == "null");
}

TEST_CASE("json: nested members keep first-access order, assigning a member copies its value", "[json]") {
  Json j = Json::object();
  j["a"]["b"] = 1;
  j["c"] = 2;
  j["a"]["d"] = 3;  // a member of "a" after "c" was inserted at the top level
  j["a"]["list"].push_back(Json("x"));
  Json k = Json::object();
  k["y"] = 4.5;
  j["copy"] = k["y"];
  k["y"] = 5.5;  // j["copy"] keeps 4.5
  j["e"] = j["c"];
  CHECK(j.dump(0) == R"({"a":{"b":1,"d":3,"list":["x"]},"c":2,"copy":4.5,"e":2})");
  CHECK(j.type() == Json::Type::Object);
  CHECK(Json(j["copy"]).type() == Json::Type::Number);
}

TEST_CASE("json: every finite double parses back to the same bits (nlohmann-json's strtod)", "[json]") {
  std::vector<double> xs = {0.0,
                            -0.0,
                            0.1,
                            1.0 / 3.0,
                            -2.5e-7,
                            60.0,
                            1e15,
                            1e15 - 1,
                            1e16,
                            9007199254740993.0,
                            123456789012345.67,
                            std::numeric_limits<double>::max(),
                            std::numeric_limits<double>::min(),
                            std::numeric_limits<double>::denorm_min(),
                            std::numeric_limits<double>::lowest(),
                            std::nextafter(1.0, 2.0),
                            5e-324,
                            1.7976931348623157e308,
                            2.2250738585072009e-308};
  std::mt19937_64 rng(20261220);
  while (xs.size() < 20000) {  // random bit patterns: every exponent, every mantissa
    const double x = from_bits(rng());
    if (std::isfinite(x)) xs.push_back(x);
  }
  for (int i = -40; i <= 40; ++i) xs.push_back(std::ldexp(1.0, i * 25) * 0.7);
  Json arr = Json(xs);
  const nlohmann::json parsed = nlohmann::json::parse(arr.dump(0));
  REQUIRE(parsed.size() == xs.size());
  int mismatched = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (bits(parsed[i].get<double>()) != bits(xs[i])) {
      if (++mismatched < 5) FAIL_CHECK("printed " << parsed[i].dump() << " for " << xs[i]);
    }
  }
  CHECK(mismatched == 0);
  // one at a time, as a member of an object, too
  for (std::size_t i = 0; i < 50; ++i) {
    Json o = Json::object();
    o["x"] = xs[i];
    CHECK(bits(nlohmann::json::parse(o.dump())["x"].get<double>()) == bits(xs[i]));
  }
}

TEST_CASE("json: NaN and infinities are null, in arrays and members", "[json]") {
  const double inf = std::numeric_limits<double>::infinity();
  Json j = Json::object();
  j["nan"] = std::numeric_limits<double>::quiet_NaN();
  j["inf"] = inf;
  j["minus_inf"] = -inf;
  j["list"] = std::vector<double>{1.5, inf, std::nan(""), -inf};
  CHECK(j.dump(0) == R"({"nan":null,"inf":null,"minus_inf":null,"list":[1.5, null, null, null]})");
  const nlohmann::json parsed = nlohmann::json::parse(j.dump());
  CHECK(parsed["nan"].is_null());
  CHECK(parsed["list"][1].is_null());
}

TEST_CASE("json: integers are exact, strings keep control characters and UTF-8", "[json]") {
  Json j = Json::object();
  j["int"] = -7;
  j["long"] = 1234567890123456789L;
  j["size"] = std::size_t{18446744073709551615ULL};
  const std::string control = std::string("a\"b\\c\n\t\r\b\f") + '\x01' + '\x1f' + std::string(1, '\0') + "end";
  const std::string utf8 =
      "\xc2\xb5m, \xc2\xb0"
      "C, \xe2\x9c\x93, \xf0\x9f\x98\x80";  // µm, °C, ✓, 😀
  j["control"] = control;
  j[utf8] = utf8;  // as a key too
  const std::string text = j.dump();
  CHECK(text.find("\"size\": 18446744073709551615") != std::string::npos);
  CHECK(text.find(utf8) != std::string::npos);  // UTF-8 written as is, not as \u escapes
  const nlohmann::json parsed = nlohmann::json::parse(text);
  CHECK(parsed["int"].get<int>() == -7);
  CHECK(parsed["long"].get<long>() == 1234567890123456789L);
  CHECK(parsed["size"].get<std::uint64_t>() == 18446744073709551615ULL);
  CHECK(parsed["control"].get<std::string>() == control);
  CHECK(parsed[utf8].get<std::string>() == utf8);
}

TEST_CASE("json: invalid UTF-8 (a path in another encoding) is replaced by U+FFFD, the output still parses", "[json]") {
  Json j = Json::object();
  j["path"] = std::string("/data/caf\xe9.toml");  // Latin-1 e-acute
  const std::string text = j.dump(0);
  CHECK(text == "{\"path\":\"/data/caf\xef\xbf\xbd.toml\"}");
  CHECK(nlohmann::json::parse(text)["path"].get<std::string>() == "/data/caf\xef\xbf\xbd.toml");
}
