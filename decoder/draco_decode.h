// What the I-mesh decoding (clause 8.3.1) asks of the Draco library, in two calls, so that
// another build of the same library can stand in for the C++ one (the WebAssembly build in
// web/ uses Draco's own WebAssembly decoder). draco_decode.cpp is the C++ library's.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace d3dmc::dec {

enum class DracoGeometry { invalid, point_cloud, triangular_mesh };

// A payload as Draco decoded it.
struct DracoPayload {
  std::string error;              // Draco's message when it did not decode the payload; then nothing else is set
  bool has_position = false;      // the geometry has a POSITION attribute
  bool position_3_int32 = false;  // ... of 3 components of type int32
  uint32_t point_count = 0;
  std::vector<int32_t> positions;  // when 3 x int32: x y z of POSITION's mapped value at every point
  std::vector<uint32_t> corners;   // triangular meshes: the 3 point indices of every face, in Draco's face order
};

// Draco's reading of the geometry type in the payload's header; false, with Draco's message in
// *error, when it cannot tell.
bool draco_geometry_type(const uint8_t* data, size_t size, DracoGeometry* type, std::string* error);

// Decodes the payload as a point cloud or as a triangular mesh.
DracoPayload draco_decode(const uint8_t* data, size_t size, bool point_cloud);

}  // namespace d3dmc::dec
