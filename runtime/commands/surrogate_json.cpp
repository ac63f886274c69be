#include "runtime/commands/surrogate_json.h"

#include "common/units.h"

namespace vasotone::commands {

Json eq27_json(const Surrogate& law) {
  const Eq27& s = law.coefficients;
  Json j = Json::object();
  j["a_cm2"] = s.a / units::cm2;
  j["b"] = s.b;
  j["c_mmHg"] = s.c / units::mmHg;
  j["d_cm2"] = s.d / units::cm2;
  return j;
}

Json lumen_law_json(const Surrogate& law) {
  Json j = Json::object();
  j["law"] = law.law_name();
  Json range = Json::array();
  range.push_back(Json(law.p_lo / units::mmHg));
  range.push_back(Json(law.p_hi / units::mmHg));
  j["range_mmHg"] = range;
  return j;
}

}  // namespace vasotone::commands
