// Conformance cases of the prediction tools of versions 1.3 (residual contexts and residual
// prediction, clauses 8.4.7 and 9.3.2) and 1.4 (affine prediction, clause 8.4.7.1).
#pragma once

#include <vector>

#include "conformance_case.h"

namespace d3dmc::conformance {

// RESID_A_1 .. RESID_D_1 and AFFINE_A_1 .. AFFINE_C_1.
std::vector<Case> prediction_tool_cases(const CaseBuilders& build);

}  // namespace d3dmc::conformance
