#pragma once
// JSON blocks that several commands print (global, tables query, local sweep): one writer each, so the keys stay
// the same everywhere.
#include "common/json.h"
#include "common/surrogate.h"

namespace vasotone::commands {

// The Eq. 27 coefficients in the paper's units: {"a_cm2", "b", "c_mmHg", "d_cm2"}.
Json eq27_json(const Surrogate& s);
// The runtime lumen law: {"law": name, "range_mmHg": [p_lo, p_hi]}.
Json lumen_law_json(const Surrogate& law);

}  // namespace vasotone::commands
