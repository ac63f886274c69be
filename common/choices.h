#pragma once
// The choice parameters (deal.II Patterns::Selection, svZeroDSolver's enums): each is an enum class whose
// names are listed once, in Choice<E>::names, in the order the messages and docs/parameters.md give them.
// The parameter registry (common/schema.h, KeyList::choice) and the spec readers (TomlFields::choice,
// common/schema_toml.h) parse a config or --set value once, with the message "KEY: must be one of "a", "b",
// got "x""; the CLI binds its choice options to the same names (app/commands.h, choice_option). The registry
// prints to_string(value) into the canonical text and the JSON: the same strings the text keys printed, so the
// parameter hash of a table does not move.
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace vasotone {

enum class HeldConstant { StrokeVolume, CardiacOutput };        // heart.held_constant (Eq. 31b)
enum class Pathology : int { Healthy = 0, Calcified = 1 };      // network.segments.NAME.pathology, table variants
enum class IntegrationMethod { Cvode, BackwardEuler, Sdirk3, RadauIIA };  // integration.method
enum class PeriodicAcceleration { Anderson, None };             // integration.periodic_acceleration
enum class FixedPointMethod { Aitken, Secant };                 // coupling.fixed_point
enum class PeriodicWarmStart { Step, Evaluation };              // coupling.periodic_warm_start
enum class SectionShape { Lobed, Circular };                    // geometry.shape (Appendix A)
enum class ElastinEnergy { C10, Half };                         // mechanics.elastin_energy
enum class LumenLoad { UnitThickness, CurrentThickness };       // mechanics.lumen_load
enum class RosBasal { Derived, Printed };                       // chemistry.ros_basal (Eq. 28)
enum class DiffusionConfiguration { Current, Reference };       // chemistry.diffusion_configuration
enum class Dysfunction { ShearResponse, TotalProduction };      // endothelium.dysfunction (Eq. 29)
enum class SurrogateLaw { Pchip, Eq27 };                        // surrogate.law
enum class OutOfRange { Error, Note };                          // surrogate.out_of_range
enum class ScenarioMode { Coupled, Local };                     // scenario.mode
enum class NetworkFileUnits { MmHgMlS, Cgs, Si };               // network.file_units
enum class Fallback : int { Full = 0, Error = 1 };              // --fallback (not a parameter: a run option)
// The choices of the spec files (runtime/analysis/sensitivity_analysis.h, offline/calibration/calibration_spec.h), read by
// TomlFields::choice (common/schema_toml.h) with the registry's message.
enum class SensitivityModel { Scenario, Ishigami, Linear };   // [sensitivity] model
enum class OnFailure { Stop, Exclude };                       // [sensitivity] on_failure
enum class DistributionKind { Uniform, Normal, LogUniform };  // [[parameters]] distribution
enum class CalibrationResidual { Relative, Absolute };        // residual
enum class GlobalOptimizer { Crs2Lm, DirectL, Isres, None };  // [optimizer] global (NLopt's names)
enum class CurveToneState { Basal, Min, Max };                // [curves.ID] tone

// The one list of names per enum.
template <class E>
struct Choice;
template <class E>
using ChoiceNames = std::pair<E, const char*>;
template <>
struct Choice<HeldConstant> {
  static constexpr ChoiceNames<HeldConstant> names[] = {{HeldConstant::StrokeVolume, "stroke_volume"},
                                                        {HeldConstant::CardiacOutput, "cardiac_output"}};
};
template <>
struct Choice<Pathology> {
  static constexpr ChoiceNames<Pathology> names[] = {{Pathology::Healthy, "healthy"},
                                                     {Pathology::Calcified, "calcified"}};
};
template <>
struct Choice<IntegrationMethod> {
  static constexpr ChoiceNames<IntegrationMethod> names[] = {{IntegrationMethod::Cvode, "cvode"},
                                                             {IntegrationMethod::BackwardEuler, "backward-euler"},
                                                             {IntegrationMethod::Sdirk3, "sdirk3"},
                                                             {IntegrationMethod::RadauIIA, "radau-iia"}};
};
template <>
struct Choice<PeriodicAcceleration> {
  static constexpr ChoiceNames<PeriodicAcceleration> names[] = {{PeriodicAcceleration::Anderson, "anderson"},
                                                                {PeriodicAcceleration::None, "none"}};
};
template <>
struct Choice<FixedPointMethod> {
  static constexpr ChoiceNames<FixedPointMethod> names[] = {{FixedPointMethod::Aitken, "aitken"},
                                                            {FixedPointMethod::Secant, "secant"}};
};
template <>
struct Choice<PeriodicWarmStart> {
  static constexpr ChoiceNames<PeriodicWarmStart> names[] = {{PeriodicWarmStart::Step, "step"},
                                                             {PeriodicWarmStart::Evaluation, "evaluation"}};
};
template <>
struct Choice<SectionShape> {
  static constexpr ChoiceNames<SectionShape> names[] = {{SectionShape::Lobed, "lobed"},
                                                        {SectionShape::Circular, "circular"}};
};
template <>
struct Choice<ElastinEnergy> {
  static constexpr ChoiceNames<ElastinEnergy> names[] = {{ElastinEnergy::C10, "c10"}, {ElastinEnergy::Half, "half"}};
};
template <>
struct Choice<LumenLoad> {
  static constexpr ChoiceNames<LumenLoad> names[] = {{LumenLoad::UnitThickness, "unit_thickness"},
                                                     {LumenLoad::CurrentThickness, "current_thickness"}};
};
template <>
struct Choice<RosBasal> {
  static constexpr ChoiceNames<RosBasal> names[] = {{RosBasal::Derived, "derived"}, {RosBasal::Printed, "printed"}};
};
template <>
struct Choice<DiffusionConfiguration> {
  static constexpr ChoiceNames<DiffusionConfiguration> names[] = {{DiffusionConfiguration::Current, "current"},
                                                                  {DiffusionConfiguration::Reference, "reference"}};
};
template <>
struct Choice<Dysfunction> {
  static constexpr ChoiceNames<Dysfunction> names[] = {{Dysfunction::ShearResponse, "shear_response"},
                                                       {Dysfunction::TotalProduction, "total_production"}};
};
template <>
struct Choice<SurrogateLaw> {
  static constexpr ChoiceNames<SurrogateLaw> names[] = {{SurrogateLaw::Pchip, "pchip"}, {SurrogateLaw::Eq27, "eq27"}};
};
template <>
struct Choice<OutOfRange> {
  static constexpr ChoiceNames<OutOfRange> names[] = {{OutOfRange::Error, "error"}, {OutOfRange::Note, "note"}};
};
template <>
struct Choice<ScenarioMode> {
  static constexpr ChoiceNames<ScenarioMode> names[] = {{ScenarioMode::Coupled, "coupled"},
                                                        {ScenarioMode::Local, "local"}};
};

template <>
struct Choice<NetworkFileUnits> {
  static constexpr ChoiceNames<NetworkFileUnits> names[] = {
      {NetworkFileUnits::MmHgMlS, "mmHg-mL-s"}, {NetworkFileUnits::Cgs, "cgs"}, {NetworkFileUnits::Si, "SI"}};
};

template <>
struct Choice<Fallback> {
  static constexpr ChoiceNames<Fallback> names[] = {{Fallback::Full, "full"}, {Fallback::Error, "error"}};
};

template <>
struct Choice<SensitivityModel> {
  static constexpr ChoiceNames<SensitivityModel> names[] = {{SensitivityModel::Scenario, "scenario"},
                                                            {SensitivityModel::Ishigami, "ishigami"},
                                                            {SensitivityModel::Linear, "linear"}};
};
template <>
struct Choice<OnFailure> {
  static constexpr ChoiceNames<OnFailure> names[] = {{OnFailure::Stop, "stop"}, {OnFailure::Exclude, "exclude"}};
};
template <>
struct Choice<DistributionKind> {
  static constexpr ChoiceNames<DistributionKind> names[] = {{DistributionKind::Uniform, "uniform"},
                                                            {DistributionKind::Normal, "normal"},
                                                            {DistributionKind::LogUniform, "log-uniform"}};
};
template <>
struct Choice<CalibrationResidual> {
  static constexpr ChoiceNames<CalibrationResidual> names[] = {{CalibrationResidual::Relative, "relative"},
                                                               {CalibrationResidual::Absolute, "absolute"}};
};
template <>
struct Choice<GlobalOptimizer> {
  static constexpr ChoiceNames<GlobalOptimizer> names[] = {{GlobalOptimizer::Crs2Lm, "GN_CRS2_LM"},
                                                           {GlobalOptimizer::DirectL, "GN_DIRECT_L"},
                                                           {GlobalOptimizer::Isres, "GN_ISRES"},
                                                           {GlobalOptimizer::None, "none"}};
};
template <>
struct Choice<CurveToneState> {
  static constexpr ChoiceNames<CurveToneState> names[] = {
      {CurveToneState::Basal, "basal"}, {CurveToneState::Min, "min"}, {CurveToneState::Max, "max"}};
};

// A type with a Choice<E> list.
template <class E, class = void>
struct is_choice : std::false_type {};
template <class E>
struct is_choice<E, std::void_t<decltype(Choice<E>::names)>> : std::true_type {};

// The name of a value (what the config, the canonical text and the JSON say).
template <class E, class = std::enable_if_t<is_choice<E>::value>>
const char* to_string(E value) {
  for (const auto& [v, name] : Choice<E>::names)
    if (v == value) return name;
  return "?";  // not reached when Choice<E>::names lists every enumerator (keep it complete when adding one)
}

// The value of a name; nullopt if it is none of them.
template <class E>
std::optional<E> parse_choice(const std::string& name) {
  for (const auto& [v, n] : Choice<E>::names)
    if (name == n) return v;
  return std::nullopt;
}

// All names in order.
template <class E>
std::vector<std::string> choice_names() {
  std::vector<std::string> out;
  for (const auto& entry : Choice<E>::names) out.emplace_back(entry.second);
  return out;
}

// Throws InputError "WHERE: must be one of "a", "b", got "x"": the registry's message (exit 2 at the CLI).
[[noreturn]] void throw_choice_error(const std::string& where, const std::vector<std::string>& names,
                                     const std::string& got);

// The value of a name; throw_choice_error(where, ...) otherwise.
template <class E>
E parse(const std::string& name, const std::string& where) {
  if (auto v = parse_choice<E>(name)) return *v;
  throw_choice_error(where, choice_names<E>(), name);
}

// Pathology names outside the registry (tables query --pathology, the Python module, table variants):
// InputError "pathology must be "healthy" or "calcified", got "x"" otherwise.
Pathology parse_pathology(const std::string& name);

}  // namespace vasotone
