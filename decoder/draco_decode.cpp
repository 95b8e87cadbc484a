// The Draco calls of the I-mesh decoding, with the C++ library (draco/compression/decode.h).
#include "draco_decode.h"

#include <memory>

#include "draco/compression/decode.h"

namespace d3dmc::dec {

bool draco_geometry_type(const uint8_t* data, size_t size, DracoGeometry* type, std::string* error) {
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(data), size);
  const auto geometry = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!geometry.ok()) {
    *error = geometry.status().error_msg_string();
    return false;
  }
  *type = geometry.value() == draco::POINT_CLOUD       ? DracoGeometry::point_cloud
          : geometry.value() == draco::TRIANGULAR_MESH ? DracoGeometry::triangular_mesh
                                                       : DracoGeometry::invalid;
  return true;
}

DracoPayload draco_decode(const uint8_t* data, size_t size, bool point_cloud) {
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(data), size);
  draco::Decoder decoder;
  DracoPayload out;
  std::unique_ptr<draco::PointCloud> cloud;
  if (point_cloud) {
    auto decoded = decoder.DecodePointCloudFromBuffer(&buffer);
    if (!decoded.ok()) {
      out.error = decoded.status().error_msg_string();
      return out;
    }
    cloud = std::move(decoded).value();
  } else {
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok()) {
      out.error = decoded.status().error_msg_string();
      return out;
    }
    cloud = std::move(decoded).value();
  }
  out.point_count = cloud->num_points();
  const draco::PointAttribute* position = cloud->GetNamedAttribute(draco::GeometryAttribute::POSITION);
  out.has_position = position != nullptr;
  if (!position) return out;
  out.position_3_int32 = position->num_components() == 3 && position->data_type() == draco::DT_INT32;
  if (!out.position_3_int32) return out;
  out.positions.resize(3 * size_t(out.point_count));
  for (uint32_t i = 0; i < out.point_count; ++i) position->GetMappedValue(draco::PointIndex(i), &out.positions[3 * size_t(i)]);
  if (!point_cloud) {
    const draco::Mesh& mesh = static_cast<const draco::Mesh&>(*cloud);
    out.corners.resize(3 * size_t(mesh.num_faces()));
    for (uint32_t f = 0; f < mesh.num_faces(); ++f) {
      const draco::Mesh::Face& face = mesh.face(draco::FaceIndex(f));
      for (int k = 0; k < 3; ++k) out.corners[3 * size_t(f) + k] = face[k].value();
    }
  }
  return out;
}

}  // namespace d3dmc::dec
