// Conformance cases of the texture coordinates of version 1.8 (clauses 7.3.4.2 and 8.3.5): the UVs
// of every face corner carried with each I-mesh.
#pragma once

#include <vector>

#include "conformance_case.h"
#include "mesh_io.h"

namespace d3dmc::conformance {

// Per-corner UVs with seams for every frame, made from the first frame's positions: each face is
// projected along the axis its normal is closest to, each of the six charts in its own square of
// the texture, so that vertices between charts have several UVs.
void add_chart_texcoords(std::vector<meshio::Mesh>* frames);

// TEXCOORD_A_1 (UVs with seams, GOMs of 4), TEXCOORD_B_1 (24-bit UVs, Draco's vertex order, a GOM
// without UVs), TEXCOORD_C_1 (a version 1.8 stream with texcoord_enabled_flag 0), rejects
// TEXBITS_A_1, TEXSTEP_A_1 and TEXTRUNC_A_1.
std::vector<Case> texcoord_cases(const CaseBuilders& build);

}  // namespace d3dmc::conformance
