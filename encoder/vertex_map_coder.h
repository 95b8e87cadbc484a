// vertex_map_data( ) of intra_order_mode 4 (7.3.4.1; its decoding is clause 8.3.3), encoder side.
#pragma once

#include <cstdint>
#include <vector>

#include "bit_writer.h"
#include "canonical.h"
#include "trace_format.h"

namespace d3dmc::enc {

// Writes the vertex map: Draco point j (of points and faces, as Draco decodes them) is output
// vertex map[ j ]. Every vertex 0 … vertex_count − 1 has a point, and the points of a vertex have
// its position. Starts at writer's current position (byte aligned) and ends with the terminating
// bin and its flush; the caller adds the alignment bits.
void write_vertex_map(BitWriter& writer, Tracer& trace, const std::vector<LatticePoint>& points,
                      const std::vector<Triangle>& faces, uint32_t vertex_count, const std::vector<uint32_t>& map);

// Bits write_vertex_map writes.
uint64_t vertex_map_bits(const std::vector<LatticePoint>& points, const std::vector<Triangle>& faces,
                         uint32_t vertex_count, const std::vector<uint32_t>& map);

}  // namespace d3dmc::enc
