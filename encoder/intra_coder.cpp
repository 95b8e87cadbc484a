#include "intra_coder.h"

#include <memory>
#include <numeric>

#include "draco/compression/decode.h"
#include "draco/compression/encode.h"
#include "encoder.h"
#include "vertex_map_coder.h"

namespace d3dmc::enc {

namespace {

std::unique_ptr<draco::Mesh> build_mesh(const std::vector<LatticePoint>& points, const std::vector<Triangle>& faces) {
  auto mesh = std::make_unique<draco::Mesh>();
  mesh->set_num_points(uint32_t(points.size()));
  draco::GeometryAttribute position;
  position.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_INT32, false, sizeof(int32_t) * 3, 0);
  const int id = mesh->AddAttribute(position, true, uint32_t(points.size()));
  for (size_t i = 0; i < points.size(); ++i)
    mesh->attribute(id)->SetAttributeValue(draco::AttributeValueIndex(uint32_t(i)), points[i].data());
  mesh->SetNumFaces(faces.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    draco::Mesh::Face face;
    for (int k = 0; k < 3; ++k) face[k] = draco::PointIndex(faces[f][k]);
    mesh->SetFace(draco::FaceIndex(uint32_t(f)), face);
  }
  return mesh;
}

std::vector<uint8_t> encode_draco(const draco::Mesh& mesh, int method, int speed) {
  draco::Encoder encoder;
  encoder.SetSpeedOptions(speed, speed);
  encoder.SetEncodingMethod(method);
  draco::EncoderBuffer buffer;
  // 8.3.1: a mesh without faces is coded as a Draco point cloud.
  const draco::Status status = mesh.num_faces() == 0 ? encoder.EncodePointCloudToBuffer(mesh, &buffer)
                                                     : encoder.EncodeMeshToBuffer(mesh, &buffer);
  if (!status.ok()) throw EncodeError("Draco cannot encode the I-mesh: " + status.error_msg_string());
  return std::vector<uint8_t>(buffer.data(), buffer.data() + buffer.size());
}

struct DecodedDraco {
  std::vector<LatticePoint> points;
  std::vector<Triangle> faces;
};

DecodedDraco decode_draco(const std::vector<uint8_t>& bytes) {
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  draco::Decoder decoder;
  const auto geometry = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!geometry.ok()) throw EncodeError("Draco cannot read its own I-mesh: " + geometry.status().error_msg_string());
  DecodedDraco out;
  std::unique_ptr<draco::PointCloud> cloud;
  if (geometry.value() == draco::POINT_CLOUD) {
    auto decoded = decoder.DecodePointCloudFromBuffer(&buffer);
    if (!decoded.ok()) throw EncodeError("Draco cannot decode its own I-mesh: " + decoded.status().error_msg_string());
    cloud = std::move(decoded).value();
  } else {
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok()) throw EncodeError("Draco cannot decode its own I-mesh: " + decoded.status().error_msg_string());
    const draco::Mesh& mesh = *decoded.value();
    out.faces.resize(mesh.num_faces());
    for (uint32_t f = 0; f < mesh.num_faces(); ++f)
      for (int k = 0; k < 3; ++k) out.faces[f][k] = mesh.face(draco::FaceIndex(f))[k].value();
    cloud = std::move(decoded).value();
  }
  const draco::PointAttribute* position = cloud->GetNamedAttribute(draco::GeometryAttribute::POSITION);
  out.points.resize(cloud->num_points());
  for (uint32_t i = 0; i < cloud->num_points(); ++i) position->GetMappedValue(draco::PointIndex(i), out.points[i].data());
  return out;
}

// Edgebreaker's point order depends on connectivity only: coding the same faces with
// POSITION = ( i, 0, 0 ) reveals which input vertex each output point comes from.
std::vector<uint32_t> edgebreaker_sources(size_t vertex_count, const std::vector<Triangle>& faces, int speed) {
  std::vector<LatticePoint> labels(vertex_count);
  for (size_t i = 0; i < vertex_count; ++i) labels[i] = {int32_t(i), 0, 0};
  const DecodedDraco decoded =
      decode_draco(encode_draco(*build_mesh(labels, faces), draco::MESH_EDGEBREAKER_ENCODING, speed));
  std::vector<uint32_t> sources(decoded.points.size());
  for (size_t j = 0; j < sources.size(); ++j) sources[j] = uint32_t(decoded.points[j][0]);
  return sources;
}

bool is_permutation(const std::vector<uint32_t>& map, size_t count) {
  if (map.size() != count) return false;
  std::vector<bool> seen(count, false);
  for (uint32_t v : map) {
    if (v >= count || seen[v]) return false;
    seen[v] = true;
  }
  return true;
}

}  // namespace

uint64_t permutation_fixed_bits(const std::vector<uint32_t>& permutation) {
  return uint64_t(permutation.size()) * uint64_t(permutation_bits(uint32_t(permutation.size())));
}

uint64_t permutation_delta_bits(const std::vector<uint32_t>& permutation) {
  uint64_t bits = 0;
  int64_t previous = 0;
  for (uint32_t v : permutation) {
    const int64_t delta = int64_t(v) - previous;
    const uint64_t code = (delta > 0 ? uint64_t(2 * delta - 1) : uint64_t(-2 * delta)) + 1;
    int length = 0;
    while ((code >> length) > 1) ++length;
    bits += uint64_t(2 * length + 1);
    previous = v;
  }
  return bits;
}

// Every input vertex is some Draco point's source, and the faces survived edgebreaker: the
// point-to-vertex map of intra_order_mode 4 can restore the input.
bool mappable(const std::vector<uint32_t>& sources, size_t vertex_count, size_t face_count, size_t draco_faces) {
  if (draco_faces != face_count || sources.size() < vertex_count) return false;
  std::vector<bool> seen(vertex_count, false);
  size_t count = 0;
  for (uint32_t v : sources)
    if (v < vertex_count && !seen[v]) {
      seen[v] = true;
      ++count;
    }
  return count == vertex_count;
}

uint64_t bytes_of(uint64_t bits) { return (bits + 7) / 8; }

namespace {

IntraCoded encode_intra_at(const std::vector<LatticePoint>& points, const std::vector<Triangle>& faces,
                           bool preserve_order, int draco_speed, IntraOrderMode permutation_mode, bool vertex_map) {
  const std::unique_ptr<draco::Mesh> mesh = build_mesh(points, faces);
  IntraCoded out;
  if (!faces.empty()) {
    std::vector<uint32_t> sources = edgebreaker_sources(points.size(), faces, draco_speed);
    std::vector<uint8_t> draco = encode_draco(*mesh, draco::MESH_EDGEBREAKER_ENCODING, draco_speed);
    DecodedDraco decoded = decode_draco(draco);
    bool consistent = decoded.points.size() == sources.size();
    for (size_t j = 0; consistent && j < sources.size(); ++j)
      consistent = sources[j] < points.size() && decoded.points[j] == points[sources[j]];
    if (consistent && !preserve_order) {
      out.mode = IntraOrderMode::edgebreaker_native;
      out.draco = std::move(draco);
      out.source_vertex = std::move(sources);
      out.faces = std::move(decoded.faces);
      return out;
    }
    const bool permutation = consistent && is_permutation(sources, points.size());
    const bool forced_map = permutation_mode == IntraOrderMode::edgebreaker_mapped;
    const bool forced_permutation = permutation_mode == IntraOrderMode::edgebreaker_permuted ||
                                    permutation_mode == IntraOrderMode::edgebreaker_delta_permuted;
    // The codes of the order, in bits after draco_data (alignment bits not counted).
    IntraOrderMode best = IntraOrderMode::sequential;
    uint64_t best_bits = 0;
    if (permutation) {
      best = forced_permutation ? permutation_mode
             : permutation_delta_bits(sources) < permutation_fixed_bits(sources) ? IntraOrderMode::edgebreaker_delta_permuted
                                                                                 : IntraOrderMode::edgebreaker_permuted;
      best_bits = best == IntraOrderMode::edgebreaker_permuted ? permutation_fixed_bits(sources) : permutation_delta_bits(sources);
    }
    if ((vertex_map || forced_map) && consistent && mappable(sources, points.size(), faces.size(), decoded.faces.size())) {
      const uint64_t map_bits = vertex_map_bits(decoded.points, decoded.faces, uint32_t(points.size()), sources);
      if (forced_map || (!forced_permutation && (best == IntraOrderMode::sequential || bytes_of(map_bits) < bytes_of(best_bits)))) {
        best = IntraOrderMode::edgebreaker_mapped;
        best_bits = map_bits;
      }
    }
    // With the vertex map on, Draco sequential is taken only where it is smaller.
    if (vertex_map && best != IntraOrderMode::sequential && !forced_map && !forced_permutation) {
      const std::vector<uint8_t> sequential = encode_draco(*mesh, draco::MESH_SEQUENTIAL_ENCODING, draco_speed);
      if (sequential.size() <= draco.size() + bytes_of(best_bits)) best = IntraOrderMode::sequential;
    }
    if (best != IntraOrderMode::sequential) {
      out.mode = best;
      out.order_bits = best_bits;
      out.draco = std::move(draco);
      out.source_vertex.resize(points.size());
      std::iota(out.source_vertex.begin(), out.source_vertex.end(), 0u);
      out.faces = decoded.faces;
      for (Triangle& t : out.faces)
        for (uint32_t& v : t) v = sources[v];
      if (best == IntraOrderMode::edgebreaker_mapped) {
        out.map = std::move(sources);
        out.draco_points = std::move(decoded.points);
        out.draco_faces = std::move(decoded.faces);
      } else {
        out.permutation = std::move(sources);
      }
      return out;
    }
  }
  // Sequential coding keeps every vertex, in order, whatever the connectivity.
  out.mode = IntraOrderMode::sequential;
  out.draco = encode_draco(*mesh, faces.empty() ? int(draco::POINT_CLOUD_SEQUENTIAL_ENCODING) : int(draco::MESH_SEQUENTIAL_ENCODING),
                           draco_speed);
  DecodedDraco decoded = decode_draco(out.draco);
  if (decoded.points != points)
    throw EncodeError("Draco sequential coding did not keep the I-mesh's points");
  out.source_vertex.resize(points.size());
  std::iota(out.source_vertex.begin(), out.source_vertex.end(), 0u);
  out.faces = std::move(decoded.faces);
  return out;
}

uint64_t coded_bytes(const IntraCoded& coded) { return coded.draco.size() + bytes_of(coded.order_bits); }

}  // namespace

IntraCoded encode_intra(const std::vector<LatticePoint>& points, const std::vector<Triangle>& faces,
                        bool preserve_order, int draco_speed, IntraOrderMode permutation_mode, bool vertex_map) {
  if (draco_speed != kDracoSpeedSmallest)
    return encode_intra_at(points, faces, preserve_order, draco_speed, permutation_mode, vertex_map);
  IntraCoded at_0 = encode_intra_at(points, faces, preserve_order, 0, permutation_mode, vertex_map);
  IntraCoded at_2 = encode_intra_at(points, faces, preserve_order, 2, permutation_mode, vertex_map);
  // Equal sizes keep speed 0, whose code was the default.
  return coded_bytes(at_2) < coded_bytes(at_0) ? std::move(at_2) : std::move(at_0);
}

}  // namespace d3dmc::enc
