// I-mesh coding through Draco (clause 8.3 is its decoding), with the vertex order carried
// or given up.
#pragma once

#include <cstdint>
#include <vector>

#include "canonical.h"
#include "encoder.h"
#include "syntax.h"

namespace d3dmc::enc {

struct IntraCoded {
  IntraOrderMode mode = IntraOrderMode::sequential;
  std::vector<uint8_t> draco;
  std::vector<uint32_t> permutation;    // permuted modes: Draco point j is output vertex permutation[ j ]
  std::vector<uint32_t> map;            // mapped mode: Draco point j is output vertex map[ j ] ...
  std::vector<LatticePoint> draco_points;  // ... of the Draco mesh as decoded, before the map
  std::vector<Triangle> draco_faces;
  std::vector<uint32_t> source_vertex;  // output vertex i is input vertex source_vertex[ i ]
  std::vector<Triangle> faces;          // as the decoder outputs them, in output vertex indices
  uint64_t order_bits = 0;              // the code of the order after draco_data (alignment not counted)
};

// preserve_order: the output keeps the input's vertex order and count (edgebreaker with a
// permutation where edgebreaker keeps the point count, Draco sequential where it does not); the
// permutation is coded fixed-length or as differences, whichever is shorter, unless
// permutation_mode forces one (edgebreaker_permuted or edgebreaker_delta_permuted).
// vertex_map (a 1.1 tool) adds the CABAC-coded point-to-vertex map of intra_order_mode 4, which
// also keeps the order where edgebreaker splits vertices, and Draco sequential where it is
// smaller; the smallest code is taken, or mode 4 where permutation_mode is edgebreaker_mapped.
// Otherwise the output is in edgebreaker's order.
// draco_speed: Draco's encoder speed, or kDracoSpeedSmallest for the smaller code of speeds 0 and
// 2 (Draco's two edgebreaker set-ups that differ most: speed 0 is the smaller on large meshes,
// speed 2 on some small ones, by 3 to 4 % on the shared sequences).
IntraCoded encode_intra(const std::vector<LatticePoint>& points, const std::vector<Triangle>& faces,
                        bool preserve_order, int draco_speed,
                        IntraOrderMode permutation_mode = IntraOrderMode::sequential, bool vertex_map = false);

// Bits of the permutation in each code of 7.3.4.
uint64_t permutation_fixed_bits(const std::vector<uint32_t>& permutation);
uint64_t permutation_delta_bits(const std::vector<uint32_t>& permutation);

}  // namespace d3dmc::enc
