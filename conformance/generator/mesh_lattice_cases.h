// Conformance cases of the mesh lattice (clause 8.4.8, stream version 1.2).
#pragma once

#include <vector>

#include "conformance_case.h"

namespace d3dmc::conformance {

// MESHLAT_A_1, MESHLAT_B_1, MESHLAT_C_1 and the reject case MESHLATRANGE_A_1.
std::vector<Case> mesh_lattice_cases(const CaseBuilders& build);

}  // namespace d3dmc::conformance
