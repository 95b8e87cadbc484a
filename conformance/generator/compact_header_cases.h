// Conformance cases of the version 1.6 P-mesh header (clause 7.3.5): p_header_inherit_flag and the
// mv_range differences from the previous P-mesh of the GOM, and the rejection of a difference that
// leaves the range of mv_range.
#pragma once

#include <vector>

#include "conformance_case.h"

namespace d3dmc::conformance {

// COMPACT_A_1, COMPACT_B_1 and the reject cases COMPACTRANGE_A_1 and UNITSIZE_A_1 to UNITSIZE_C_1
// (the unit_size of version 1.6).
std::vector<Case> compact_header_cases(const CaseBuilders& build);

}  // namespace d3dmc::conformance
