// The choice parameters as enums (common/choices.h): parsed once by the registry with the text keys' message,
// printed with the text keys' strings (canonical text, JSON), so the parameter hash of a table does not move.
#include <catch2/catch.hpp>

#include "common/choices.h"
#include "common/config.h"
#include "common/errors.h"
#include "common/table/table_io.h"
#include "support/json_values.h"

using namespace vasotone;

namespace {
std::string override_error(const std::string& assignment) {
  Parameters p;
  try {
    apply_override(p, assignment);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("choices: every name round-trips and names are distinct", "[config][choices]") {
  auto check = [](auto tag) {
    using E = decltype(tag);
    const std::vector<std::string> names = choice_names<E>();
    REQUIRE(names.size() >= 2);
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::optional<E> v = parse_choice<E>(names[i]);
      REQUIRE(v.has_value());
      CHECK(to_string(*v) == names[i]);
      for (std::size_t j = 0; j < i; ++j) CHECK(names[j] != names[i]);
    }
    CHECK_FALSE(parse_choice<E>("no-such-choice").has_value());
  };
  check(HeldConstant{});
  check(Pathology{});
  check(IntegrationMethod{});
  check(PeriodicAcceleration{});
  check(SectionShape{});
  check(ElastinEnergy{});
  check(LumenLoad{});
  check(RosBasal{});
  check(DiffusionConfiguration{});
  check(Dysfunction{});
  check(SurrogateLaw{});
  check(OutOfRange{});
  check(ScenarioMode{});
}

TEST_CASE("choices: the names and defaults the text keys had", "[config][choices]") {
  // Written out by hand (the strings of the text keys before the enums): the canonical text keeps them.
  const Parameters p;
  const std::string text = parameters_canonical(p, {});
  for (const char* line : {"heart.held_constant=\"stroke_volume\"\n", "integration.method=\"cvode\"\n",
                           "integration.periodic_acceleration=\"anderson\"\n", "geometry.shape=\"lobed\"\n",
                           "mechanics.elastin_energy=\"c10\"\n", "mechanics.lumen_load=\"unit_thickness\"\n",
                           "chemistry.ros_basal=\"derived\"\n", "chemistry.diffusion_configuration=\"current\"\n",
                           "endothelium.dysfunction=\"shear_response\"\n", "surrogate.law=\"pchip\"\n",
                           "surrogate.out_of_range=\"error\"\n", "scenario.mode=\"coupled\"\n",
                           "network.segments.active.pathology=\"healthy\"\n"})
    CHECK_THAT(text, Catch::Contains(line));
  CHECK(choice_names<IntegrationMethod>() == std::vector<std::string>{"cvode", "backward-euler", "sdirk3", "radau-iia"});
  CHECK(choice_names<LumenLoad>() == std::vector<std::string>{"unit_thickness", "current_thickness"});
  // The JSON holds the same strings (parsed, not searched as text).
  const std::string json = parameters_to_json(p).dump(2);
  CHECK(vasotone_test::has_value(json, "method", "\"cvode\""));
  CHECK(vasotone_test::has_value(json, "pathology", "\"healthy\""));
  CHECK(vasotone_test::has_value(json, "lumen_load", "\"unit_thickness\""));
}

TEST_CASE("choices: --set and TOML parse once into the enum, the canonical text prints the name", "[config][choices]") {
  Parameters p;
  apply_override(p, "integration.method=sdirk3");
  apply_override(p, "network.segments.active.pathology=calcified");
  apply_toml_text(p, "[surrogate]\nlaw = \"eq27\"\nout_of_range = \"note\"\n[scenario]\nmode = \"local\"\n", "t.toml");
  CHECK(p.integration.method == IntegrationMethod::Sdirk3);
  CHECK(p.network.segments.at("active").pathology == Pathology::Calcified);
  CHECK(p.surrogate.law == SurrogateLaw::Eq27);
  CHECK(p.surrogate.out_of_range == OutOfRange::Note);
  CHECK(p.scenario.mode == ScenarioMode::Local);
  const std::string text = parameters_canonical(p, {});
  CHECK_THAT(text, Catch::Contains("integration.method=\"sdirk3\"\n") &&
                       Catch::Contains("network.segments.active.pathology=\"calcified\"\n") &&
                       Catch::Contains("surrogate.law=\"eq27\"\n") && Catch::Contains("scenario.mode=\"local\"\n"));
}

TEST_CASE("choices: a wrong name keeps the text keys' message", "[config][choices][errors]") {
  CHECK(override_error("integration.method=rk4") ==
        "--set integration.method: must be one of \"cvode\", \"backward-euler\", \"sdirk3\", \"radau-iia\", got \"rk4\"");
  CHECK(override_error("network.segments.active.pathology=stenosed") ==
        "--set network.segments.active.pathology: must be one of \"healthy\", \"calcified\", got \"stenosed\"");
  Parameters p;
  CHECK_THROWS_WITH(apply_toml_text(p, "[scenario]\nmode = \"global\"\n", "s.toml"),
                    "s.toml: scenario.mode: must be one of \"coupled\", \"local\", got \"global\"");
  CHECK_THROWS_WITH(apply_toml_text(p, "[surrogate]\nlaw = 27\n", "s.toml"),
                    "s.toml: surrogate.law: expected a string");
  CHECK(p.scenario.mode == ScenarioMode::Coupled);  // unchanged by the refused values
  CHECK_THROWS_WITH(parse_pathology("stenosed"), "pathology must be \"healthy\" or \"calcified\", got \"stenosed\"");
  CHECK(parse_pathology("calcified") == Pathology::Calcified);
}

TEST_CASE("choices: the hashed text of the defaults is the one the shipped table was built from", "[config][choices]") {
  // FNV-1a 64 of the hashed sections' canonical text with the defaults, as before the enums (main at 861d953).
  CHECK(table::parameter_hash(Parameters{}) == "7c7e090fe359df83");
}
