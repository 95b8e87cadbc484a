// Conformance cases of the vertex map (intra_order_mode 4, stream version 1.1).
#pragma once

#include <vector>

#include "conformance_case.h"

namespace d3dmc::conformance {

// MAP_A_1, MAP_B_1, MAP_C_1 and the reject cases MAPVERSION_A_1 and MAPRANGE_A_1.
std::vector<Case> vertex_map_cases(const CaseBuilders& build);

}  // namespace d3dmc::conformance
