// 7.3.4.1 vertex_map_data( ) and its decoding, clause 8.3.3: the output vertex of every Draco
// point of an intra_order_mode 4 I-mesh.
#pragma once

#include <cstdint>
#include <vector>

#include "bit_reader.h"
#include "canonical.h"
#include "tracer.h"

namespace d3dmc::dec {

// Returns Map[ j ] for every Draco point j. points and faces are the Draco mesh of clause 8.3.1
// (every face corner below points.size(), vertex_count <= points.size()). Leaves the reader
// after the last bit the arithmetic decoding engine consumed. Throws SyntaxFailure.
std::vector<uint32_t> decode_vertex_map(BitReader& reader, Tracer& trace, const std::vector<LatticePoint>& points,
                                        const std::vector<Triangle>& faces, uint32_t vertex_count);

}  // namespace d3dmc::dec
