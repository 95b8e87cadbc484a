// The Draco calls of the I-mesh decoding (decoder/draco_decode.h) in the WebAssembly build: they
// go to Draco's own WebAssembly decoder (npm's draco3d, the same Draco release as the native
// build's), through the bridge in web/lib/draco_bridge.js that the JavaScript module installs as
// Module.d3dmcDraco. Draco decodes the payload with the same C++ function as natively
// (Decoder::DecodeBufferToGeometry); the POSITION values are read at every point's mapped index
// and the faces in Draco's face order, as draco_decode.cpp reads them.
#include <emscripten.h>

#include <cstring>

#include "draco_decode.h"

// Returns 0 invalid, 1 point cloud, 2 triangular mesh, -1 when Draco cannot tell.
EM_JS(int, d3dmc_js_draco_geometry_type, (const uint8_t* data, size_t size), {
  return Module["d3dmcDraco"].geometryType(HEAPU8.subarray(data, data + size));
});

// Decodes; the result stays in the bridge until d3dmc_js_draco_take. Writes to counts:
// error message bytes (0: decoded), has POSITION, 3 x int32, point count, face count.
EM_JS(void, d3dmc_js_draco_decode, (const uint8_t* data, size_t size, int point_cloud, uint32_t* counts), {
  const r = Module["d3dmcDraco"].decode(HEAPU8.subarray(data, data + size), point_cloud != 0);
  const c = counts >> 2;
  HEAPU32[c] = r.error ? lengthBytesUTF8(r.error) : 0;
  HEAPU32[c + 1] = r.hasPosition ? 1 : 0;
  HEAPU32[c + 2] = r.position3Int32 ? 1 : 0;
  HEAPU32[c + 3] = r.pointCount;
  HEAPU32[c + 4] = r.corners ? r.corners.length / 3 : 0;
});

// Copies the last result into the decoder's memory and lets it go.
EM_JS(void, d3dmc_js_draco_take, (int32_t* positions, uint32_t* corners, char* error, size_t error_size), {
  const r = Module["d3dmcDraco"].take();
  if (r.error) stringToUTF8(r.error, error, error_size);
  if (r.positions && positions) HEAP32.set(r.positions, positions >> 2);
  if (r.corners && corners) HEAPU32.set(r.corners, corners >> 2);
});

namespace d3dmc::dec {

bool draco_geometry_type(const uint8_t* data, size_t size, DracoGeometry* type, std::string* error) {
  const int value = d3dmc_js_draco_geometry_type(data, size);
  if (value < 0) {
    *error = "the payload's header does not give a geometry type";
    return false;
  }
  *type = value == 1 ? DracoGeometry::point_cloud : value == 2 ? DracoGeometry::triangular_mesh : DracoGeometry::invalid;
  return true;
}

DracoPayload draco_decode(const uint8_t* data, size_t size, bool point_cloud) {
  uint32_t counts[5] = {0, 0, 0, 0, 0};
  d3dmc_js_draco_decode(data, size, point_cloud ? 1 : 0, counts);
  DracoPayload out;
  std::string error(counts[0] + 1, '\0');
  out.has_position = counts[1] != 0;
  out.position_3_int32 = counts[2] != 0;
  out.point_count = counts[3];
  if (counts[0] == 0 && out.position_3_int32) out.positions.resize(3 * size_t(out.point_count));
  if (counts[0] == 0 && !point_cloud) out.corners.resize(3 * size_t(counts[4]));
  d3dmc_js_draco_take(out.positions.empty() ? nullptr : out.positions.data(),
                      out.corners.empty() ? nullptr : out.corners.data(), &error[0], error.size());
  if (counts[0] != 0) {
    error.resize(std::strlen(error.c_str()));
    DracoPayload failed;
    failed.error = error.empty() ? std::string("the payload does not decode") : error;
    return failed;
  }
  return out;
}

}  // namespace d3dmc::dec
