// Conformance cases of the version 1.5 P-mesh header (clause 7.3.5): mv_range_shared_flag,
// mv_range_shared and octree_depth_reduction, and the rejection of their out-of-range values.
#pragma once

#include <vector>

#include "conformance_case.h"

namespace d3dmc::conformance {

// LEAN_A_1, LEAN_B_1 and the reject cases LEANRANGE_A_1, LEANDEPTH_A_1.
std::vector<Case> lean_header_cases(const CaseBuilders& build);

}  // namespace d3dmc::conformance
