// The counts a Draco payload declares in its header (clause 8.3.1), read before Draco decodes
// it, so that a payload declaring more than the I-mesh header can be refused before Draco
// allocates anything for it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace d3dmc::dec {

struct DracoHeaderCounts {
  bool mesh = false;          // a triangular mesh (else a point cloud)
  bool edgebreaker = false;   // meshes: edgebreaker connectivity (else sequential)
  uint32_t faces = 0;         // meshes: the number of faces
  uint32_t points = 0;        // point clouds and sequential meshes: the number of points;
                              // edgebreaker: the number of encoded vertices
  uint32_t split_symbols = 0; // edgebreaker: vertices added by split symbols
};

// Reads the header and connectivity counts of a Draco 2.2 mesh or 2.3 point cloud bitstream.
// Returns an empty string, or what is wrong (the payload is then not one clause 8.3.1 allows).
std::string read_draco_header(const uint8_t* data, size_t size, DracoHeaderCounts* counts);

}  // namespace d3dmc::dec
