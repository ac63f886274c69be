// The schema layer (common/schema.h, common/schema_toml.h): the one TOML document reader, the typed key bindings,
// TomlFields (unknown keys, typed getters, choices), and the JSON duplicate-key pass (common/json.h).
#include <functional>

#include <catch2/catch.hpp>

#include "common/errors.h"
#include "common/json.h"
#include "common/schema_toml.h"

using namespace vasotone;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("schema: one document reader, toml++ refuses a key or table given twice, nesting guarded") {
  CHECK(parse_toml_document("a = 1\n[t]\nb = \"x\"\n", "s.toml").get("a")->as_integer()->get() == 1);
  CHECK_THAT(error_of([] { parse_toml_document("a = 1\na = 2\n", "s.toml"); }),
             Catch::StartsWith("s.toml:2:") && Catch::Contains("TOML parse error"));
  CHECK_THAT(error_of([] { parse_toml_document("[t]\nb = 1\n[t]\nc = 2\n", "s.toml"); }),
             Catch::StartsWith("s.toml:3:") && Catch::Contains("TOML parse error"));
  CHECK_THAT(
      error_of([] { parse_toml_document("[sensitivity]\nmodel = \"linear\"\nmodel = \"ishigami\"\n", "spec.toml"); }),
      Catch::StartsWith("spec.toml:3:"));
  CHECK_THAT(
      error_of([] { parse_toml_document("a = " + std::string(40, '[') + std::string(40, ']') + "\n", "d.toml"); }),
      Catch::Contains("d.toml:1: nested deeper than 32"));
  CHECK_THAT(error_of([] { parse_toml_value(std::string(40, '[') + std::string(40, ']'), "--set x.y"); }),
             Catch::Contains("--set x.y:1: nested deeper than 32"));
  CHECK(parse_toml_value("cvode", "--set m").get("v")->as_string()->get() == "cvode");  // a bare word
  CHECK_THAT(error_of([] { parse_toml_value("\"open", "--set m"); }), Catch::Contains("cannot parse value"));
  CHECK(parse_toml_value("\"open", "--set m", NotToml::AsText).get("v")->as_string()->get() == "\"open");
  CHECK_THAT(error_of([] { read_toml_document("/no/such/file.toml", "spec"); }), Catch::Contains("does not exist"));
  CHECK_THAT(error_of([] { read_toml_document("/dev/zero", "spec"); }), Catch::Contains("not a regular file"));
}

TEST_CASE("schema: typed bindings set, check and print their fields") {
  double length = 0;
  int count = 0;
  std::vector<double> times;
  IntegrationMethod method = IntegrationMethod::Cvode;
  KeyList k;
  k.real("length_cm", length, 0.01, "", "").positive().at_most(50);
  k.integer("count", count, "", "").range(1, 10);
  k.real_list("times_min", times, 60.0, "", "").non_negative();
  k.choice("method", method, "", "");
  const auto& keys = k.keys();
  const auto set = [&](const std::string& key, const std::string& value) {
    set_key(*find_key(keys, key), toml_value_node(parse_toml_value(value, key)), "f: " + key);
  };
  set("length_cm", "30");
  CHECK(length == Approx(0.30));
  CHECK(key_text(keys[0]) == "30");
  CHECK(*keys[0].real() == Approx(0.30));
  CHECK(keys[1].real() == nullptr);  // another kind: no field of that type
  CHECK_THAT(error_of([&] { set("length_cm", "0"); }), Catch::Equals("f: length_cm: must be > 0 and <= 50, got 0"));
  CHECK_THAT(error_of([&] { set("length_cm", "\"x\""); }), Catch::Equals("f: length_cm: expected a number"));
  CHECK_THAT(error_of([&] { set("count", "11"); }), Catch::Contains("must be >= 1 and <= 10, got 11"));
  set("times_min", "[0, 1.5]");
  CHECK(times == std::vector<double>{0.0, 90.0});
  CHECK(key_text(keys[2]) == "[0, 1.5]");
  CHECK_THAT(error_of([&] { set("times_min", "[1, -1]"); }), Catch::Contains("f: times_min[1]: must be >= 0"));
  set("method", "sdirk3");
  CHECK(method == IntegrationMethod::Sdirk3);
  CHECK(key_text(keys[3]) == "\"sdirk3\"");  // the name quoted, as a text key printed it: the hash holds
  CHECK(key_allowed(keys[3]) == "`\"cvode\"`, `\"backward-euler\"`, `\"sdirk3\"`, `\"radau-iia\"`");
  CHECK_THAT(error_of([&] { set("method", "rk4"); }),
             Catch::Equals("f: method: must be one of \"cvode\", \"backward-euler\", \"sdirk3\", \"radau-iia\", got "
                           "\"rk4\""));
  CHECK(key_names(keys) == "length_cm, count, times_min, method");
}

TEST_CASE("schema: TomlFields refuses unknown keys, types values, parses choices to enums") {
  const toml::table root = parse_toml_document(
      "[sensitivity]\nmodel = \"ishigami\"\nbase_samples = 64\nset = \"a.b=1\"\nlist = [1, 2.5]\n", "spec.toml");
  const toml::table& t = *root.get("sensitivity")->as_table();
  CHECK_THAT(error_of([&] {
               TomlFields(t, "spec.toml", "sensitivity", {"model", "base_samples", "set"});
             }),
             Catch::Equals("spec.toml: sensitivity.list: unknown key (known: model, base_samples, set)"));
  const TomlFields f(t, "spec.toml", "sensitivity", {"model", "base_samples", "set", "list", "seed"});
  CHECK(f.choice<SensitivityModel>("model") == SensitivityModel::Ishigami);
  CHECK(f.number("base_samples") == 64.0);
  CHECK(f.integer("base_samples") == 64);
  CHECK(!f.number("seed"));  // absent
  CHECK(*f.strings("set") == std::vector<std::string>{"a.b=1"});
  CHECK(*f.numbers("list") == std::vector<double>{1.0, 2.5});
  CHECK_THAT(error_of([&] { f.text("base_samples"); }),
             Catch::Equals("spec.toml: sensitivity.base_samples: expected a string"));
  CHECK_THAT(error_of([&] { f.choice<OnFailure>("model"); }),
             Catch::Equals("spec.toml: sensitivity.model: must be one of \"stop\", \"exclude\", got \"ishigami\""));
  const TomlFields top(root, "spec.toml", "", {"sensitivity"});
  CHECK(top.at("sensitivity") == "spec.toml: sensitivity");
  CHECK_THAT(error_of([&] { top.array("sensitivity"); }), Catch::Equals("spec.toml: sensitivity: expected an array"));
}

TEST_CASE("JSON inputs: a key given twice in one object is refused, naming the key and the object") {
  const auto dup = [](const std::string& text) { return error_of([&] { check_unique_json_keys(text, "n.json"); }); };
  CHECK(dup(R"({"a": 1, "b": {"a": 2}, "c": [{"a": 1}, {"a": 2}]})").empty());  // the same key in other objects
  CHECK(dup(R"({"a": 1, "a": 2})") ==
        "n.json: key 'a' given twice in the top-level object (JSON would keep the last silently)");
  CHECK_THAT(dup(R"({"vessels": [{"x": 1}, {"v": {"R": 1, "C": 2, "R": 3}}]})"),
             Catch::Contains("key 'R' given twice in vessels[1].v"));
  CHECK_THAT(dup(R"([[1, {"k": 1, "k": 1}]])"), Catch::Contains("key 'k' given twice in [0][1]"));
  std::string many = "{";
  for (int i = 0; i < 100; ++i) many += "\"k" + std::to_string(i) + "\": " + std::to_string(i) + ", ";
  CHECK(dup(many + "\"last\": 0}").empty());  // beyond the short list: the hash set
  CHECK_THAT(dup(many + "\"k7\": 0}"), Catch::Contains("key 'k7' given twice in the top-level object"));
  CHECK(dup("{\"a\": 1, \"b\"").empty());  // not JSON: the reader's own parse reports it
}
