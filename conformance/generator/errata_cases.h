// Conformance cases of the specification's errata: the rules that only a non-conforming stream
// (or a decoder level) reaches, and the order of detection of clause 10.3 where two readings of
// the text could report different classes.
#pragma once

#include <vector>

#include "conformance_case.h"

namespace d3dmc::conformance {

// ORDER_D_1 and the reject cases listed in conformance/README.md under "Errata".
std::vector<Case> errata_cases(const CaseBuilders& build);

}  // namespace d3dmc::conformance
