#include "runtime/network/factory.h"

#include <map>

#include "common/errors.h"
#include "runtime/network/active_vessel.h"
#include "runtime/network/blood_vessel.h"
#include "runtime/network/blood_vessel_crl.h"
#include "runtime/network/blood_vessel_junction.h"
#include "runtime/network/coronary_bc.h"
#include "runtime/network/coronary_var_res_bc.h"
#include "runtime/network/flow_bc.h"
#include "runtime/network/junction.h"
#include "runtime/network/pressure_bc.h"
#include "runtime/network/rcr_bc.h"
#include "runtime/network/resistance_bc.h"
#include "runtime/network/resistive_junction.h"

namespace vasotone::network {

namespace {
using Maker = std::unique_ptr<Element> (*)(BlockValues&);
template <class Kind>
std::unique_ptr<Element> make(BlockValues& v) {
  return std::make_unique<Kind>(v);
}
const std::map<std::string, Maker>& table() {
  static const std::map<std::string, Maker> kinds = {
      {"BloodVessel", make<BloodVessel>},
      {"BloodVesselCRL", make<BloodVesselCRL>},
      {"NORMAL_JUNCTION", make<Junction>},
      {"BloodVesselJunction", make<BloodVesselJunction>},
      {"resistive_junction", make<ResistiveJunction>},
      {"FLOW", make<FlowBC>},
      {"PRESSURE", make<PressureBC>},
      {"RESISTANCE", make<ResistanceBC>},
      {"RCR", make<RcrBC>},
      {"CORONARY", make<CoronaryBC>},
      {"CORONARY_VAR_RES", make<CoronaryVarResBC>},
      {"ActiveVessel", make<ActiveVessel>},
  };
  return kinds;
}
}  // namespace

std::unique_ptr<Element> make_element(BlockValues& v) {
  auto it = table().find(v.kind());
  if (it == table().end()) {
    std::string known;
    for (const auto& kv : table()) known += (known.empty() ? "" : ", ") + kv.first;
    throw InputError("block '" + v.block() + "': unknown type '" + v.kind() + "' (known: " + known + ")");
  }
  std::unique_ptr<Element> e = it->second(v);
  v.finish();
  return e;
}

std::vector<std::string> element_kinds() {
  std::vector<std::string> k;
  for (const auto& kv : table()) k.push_back(kv.first);
  return k;
}

}  // namespace vasotone::network
