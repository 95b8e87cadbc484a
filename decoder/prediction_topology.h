// 8.4.7: the mesh neighbours of every vertex and the prediction order of a GOM, which spatial
// prediction (cell_mode predicted) uses. Derived from the I-mesh's faces, once per GOM.
#pragma once

#include <cstdint>
#include <vector>

#include "canonical.h"

namespace d3dmc::dec {

struct PredictionTopology {
  // Neighbours( v ) = neighbours[ first[ v ] .. first[ v + 1 ] ), in increasing order.
  std::vector<uint32_t> first;
  std::vector<uint32_t> neighbours;
  std::vector<uint32_t> order;  // PredictionOrder: breadth first from the lowest unvisited vertex
  // The same in PredictionOrder's terms, for the decoding of predicted vertices (8.4.7), whose
  // records it keeps in that order: rank[ v ] is v's place in order, and the neighbours of
  // order[ i ], by rank but still in increasing vertex index, are
  // ranked_neighbours[ ranked_first[ i ] .. ranked_first[ i + 1 ] ). Breadth-first neighbours
  // lie near each other in that order, where in the vertices' own order they may be anywhere.
  std::vector<uint32_t> rank;
  std::vector<uint32_t> ranked_first;
  std::vector<uint32_t> ranked_neighbours;
};

PredictionTopology build_prediction_topology(uint32_t vertex_count, const std::vector<Triangle>& faces);

}  // namespace d3dmc::dec
