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
};

PredictionTopology build_prediction_topology(uint32_t vertex_count, const std::vector<Triangle>& faces);

}  // namespace d3dmc::dec
