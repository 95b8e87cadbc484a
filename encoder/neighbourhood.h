// The encoder's mirror of clause 8.4.7: each vertex's mesh neighbours and the prediction order
// of a GOM, for spatial prediction (cell_mode predicted).
#pragma once

#include <cstdint>
#include <vector>

#include "canonical.h"

namespace d3dmc::enc {

struct Neighbourhood {
  std::vector<uint32_t> first;       // neighbours of v: neighbours[ first[ v ] .. first[ v + 1 ] ), increasing
  std::vector<uint32_t> neighbours;
  std::vector<uint32_t> order;       // PredictionOrder
  std::vector<uint32_t> rank;        // rank[ order[ i ] ] = i
};

Neighbourhood build_neighbourhood(uint32_t vertex_count, const std::vector<Triangle>& faces);

}  // namespace d3dmc::enc
