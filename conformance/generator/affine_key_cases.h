// Conformance cases of the affine key geometry (version 1.7, clause 8.4.7.1): the affine fit of a
// predicted vertex taken on the positions of the I-mesh of its GOM (KeyPos).
#pragma once

#include <vector>

#include "conformance_case.h"

namespace d3dmc::conformance {

// KEYAFFINE_A_1 (every tool, as the reference encoder uses them), KEYAFFINE_B_1 (ridges, GOMs and
// the temporal reference varied, so that a decoder keeping fits across meshes must keep them
// right), KEYAFFINE_C_1 (a version 1.7 stream with the flag 0).
std::vector<Case> affine_key_cases(const CaseBuilders& build);

}  // namespace d3dmc::conformance
