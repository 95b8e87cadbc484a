#include "i_mesh_decoder.h"

#include <memory>
#include <vector>

#include "coverage.h"
#include "draco_decode.h"
#include "draco_header.h"
#include "syntax.h"
#include "texcoord_decoder.h"
#include "vertex_map_decoder.h"

namespace d3dmc::dec {

namespace {

[[noreturn]] void fail(ErrorClass error_class, const std::string& message) {
  throw SyntaxFailure{error_class, message};
}

uint64_t read_u(BitReader& reader, Tracer& trace, SyntaxElement se, const std::string& indices = "") {
  const SyntaxElementInfo& element = info(se);
  const uint64_t position = reader.stream_position();
  const uint64_t value = reader.read_bits(element.bits);
  if (reader.error()) fail(ErrorClass::truncated, std::string("unit ends inside ") + element.name);
  trace.element(position, se, int64_t(value), indices);
  if (int64_t(value) < element.min || int64_t(value) > element.max)
    fail(ErrorClass::out_of_range, std::string(element.name) + " = " + std::to_string(value) +
                                       " is outside [" + std::to_string(element.min) + ", " +
                                       std::to_string(element.max) + "]");
  return value;
}

struct DracoMesh {
  std::vector<LatticePoint> points;
  std::vector<Triangle> faces;
};

// 8.3.1 check 0: the Draco header (version, encoder type and the counts it declares), before
// Draco allocates anything for them.
void check_draco_header(const uint8_t* data, size_t size, uint32_t vertex_count, uint32_t face_count, bool mapped) {
  DracoHeaderCounts declared;
  const std::string problem = read_draco_header(data, size, &declared);
  if (!problem.empty()) fail(ErrorClass::intra_payload, "Draco header: " + problem);
  if (face_count == 0 && declared.mesh) {
    D3DMC_COVER("rule:draco_mesh_for_point_cloud");
    fail(ErrorClass::intra_payload, "face_count is 0 but the Draco payload is not a point cloud");
  }
  if (face_count > 0 && !declared.mesh) {
    D3DMC_COVER("rule:draco_point_cloud_for_mesh");
    fail(ErrorClass::intra_payload, "the Draco payload is not a triangular mesh");
  }
  // From here a failure is a count the header declares: the payload is not decoded (10.3).
  if (declared.mesh && declared.faces != face_count) {
    D3DMC_COVER("rule:draco_header_counts");
    fail(ErrorClass::intra_payload, "the Draco header declares " + std::to_string(declared.faces) +
                                        " faces, face_count is " + std::to_string(face_count));
  }
  const uint64_t most_points = 3 * uint64_t(face_count);
  if (declared.edgebreaker) {
    // Edgebreaker's vertices before splitting and deduplication: every one is a face corner.
    if (declared.points > most_points || uint64_t(declared.points) + declared.split_symbols > most_points) {
      D3DMC_COVER("rule:draco_header_counts");
      fail(ErrorClass::intra_payload, "the Draco header declares " + std::to_string(declared.points) + " vertices and " +
                                          std::to_string(declared.split_symbols) + " split vertices, more than 3 x face_count = " +
                                          std::to_string(most_points));
    }
  } else if (mapped ? declared.points < vertex_count || declared.points > most_points : declared.points != vertex_count) {
    D3DMC_COVER("rule:draco_header_counts");
    fail(ErrorClass::intra_payload, "the Draco header declares " + std::to_string(declared.points) + " points, vertex_count is " +
                                        std::to_string(vertex_count));
  }
}

// 8.3.1: the payload is a Draco mesh (a Draco point cloud when face_count is 0) whose POSITION
// attribute holds the lattice points.
DracoMesh decode_draco(const uint8_t* data, size_t size, int position_bits, bool point_cloud) {
  DracoGeometry geometry = DracoGeometry::invalid;
  std::string error;
  if (!draco_geometry_type(data, size, &geometry, &error)) fail(ErrorClass::intra_payload, "Draco: " + error);
  const DracoGeometry expected = point_cloud ? DracoGeometry::point_cloud : DracoGeometry::triangular_mesh;
  if (geometry != expected)
    fail(ErrorClass::intra_payload, point_cloud ? "face_count is 0 but the Draco payload is not a point cloud"
                                                : "the Draco payload is not a triangular mesh");
  const DracoPayload payload = draco_decode(data, size, point_cloud);
  if (!payload.error.empty()) fail(ErrorClass::intra_payload, "Draco: " + payload.error);
  if (!payload.has_position) fail(ErrorClass::intra_payload, "Draco mesh has no POSITION attribute");
  if (!payload.position_3_int32) fail(ErrorClass::intra_payload, "Draco POSITION attribute is not 3 x int32");
  DracoMesh out;
  out.points.resize(payload.point_count);
  const int32_t lattice_max = (int32_t{1} << position_bits) - 1;
  for (uint32_t i = 0; i < payload.point_count; ++i) {
    for (int c = 0; c < 3; ++c) {
      const int32_t value = payload.positions[3 * size_t(i) + c];
      if (value == 0) D3DMC_COVER("lattice:coordinate_0");
      if (value == lattice_max) D3DMC_COVER("lattice:coordinate_max");
      if (value < 0 || value > lattice_max)
        fail(ErrorClass::out_of_range, "I-mesh point " + std::to_string(i) + " coordinate " +
                                           std::to_string(value) + " is outside the lattice [0, " +
                                           std::to_string(lattice_max) + "]");
      out.points[i][c] = value;
    }
  }
  if (!point_cloud) {
    out.faces.resize(payload.corners.size() / 3);
    for (size_t f = 0; f < out.faces.size(); ++f) {
      for (int k = 0; k < 3; ++k) {
        out.faces[f][k] = payload.corners[3 * f + k];
        if (out.faces[f][k] >= out.points.size())
          fail(ErrorClass::intra_payload, "Draco face " + std::to_string(f) + " corner " + std::to_string(k) +
                                              " refers to point " + std::to_string(out.faces[f][k]) + " of " +
                                              std::to_string(out.points.size()));
      }
    }
  }
  return out;
}

}  // namespace

void decode_i_mesh(BitReader& reader, const SequenceHeader& sequence, const DecoderLimits& limits, Tracer& trace,
                   LatticeFrame* frame) {
  frame->mesh_index = uint32_t(read_u(reader, trace, SyntaxElement::mesh_index));
  frame->mesh_time = uint32_t(read_u(reader, trace, SyntaxElement::mesh_time));
  const uint32_t vertex_count = uint32_t(read_u(reader, trace, SyntaxElement::vertex_count));
  const uint32_t face_count = uint32_t(read_u(reader, trace, SyntaxElement::face_count));
  // 10.4: a decoder refuses counts beyond its level before it allocates anything for them.
  if (vertex_count > limits.max_vertices || face_count > limits.max_faces)
    fail(ErrorClass::limit_exceeded, std::to_string(vertex_count) + " vertices and " + std::to_string(face_count) +
                                         " faces exceed the decoder's limits of " + std::to_string(limits.max_vertices) +
                                         " vertices and " + std::to_string(limits.max_faces) + " faces (level " +
                                         std::to_string(limits.level) + ")");
  // 7.4.4: from version 1.1 on, the Draco positions are on a lattice 2^intra_lattice_shift coarser.
  int shift = 0;
  if (sequence.version_minor >= 1) {
    shift = int(read_u(reader, trace, SyntaxElement::intra_lattice_shift));
    if (shift >= sequence.position_bits)
      fail(ErrorClass::out_of_range, "intra_lattice_shift = " + std::to_string(shift) + " is not below position_bits " +
                                         std::to_string(sequence.position_bits));
    D3DMC_COVER(shift == 0 ? "intra_shift:0" : "intra_shift:nonzero");
  }
  const auto order_mode = IntraOrderMode(read_u(reader, trace, SyntaxElement::intra_order_mode));
  // 7.4.4: mode 4 exists from version 1.1 on.
  if (int(order_mode) > max_intra_order_mode(sequence.version_minor))
    fail(ErrorClass::out_of_range, "intra_order_mode = " + std::to_string(int(order_mode)) + " is outside [0, " +
                                       std::to_string(max_intra_order_mode(sequence.version_minor)) +
                                       "] in a version 1." + std::to_string(sequence.version_minor) + " stream");
  D3DMC_COVER("intra_order_mode:" + std::to_string(int(order_mode)));
  if (vertex_count == 1) D3DMC_COVER("mesh:single_vertex");
  if (face_count == 0) D3DMC_COVER("mesh:no_faces");
  if (vertex_count >= 65536) D3DMC_COVER("mesh:large");
  const uint32_t draco_size = uint32_t(read_u(reader, trace, SyntaxElement::draco_size));
  if (reader.bits_left() < uint64_t(draco_size) * 8)
    fail(ErrorClass::truncated, "draco_size " + std::to_string(draco_size) + " exceeds the unit");
  // draco_data is byte aligned: every element before it has a whole number of bytes.
  {
    const uint64_t position = reader.stream_position();
    std::vector<uint8_t> bytes(draco_size);
    for (uint32_t i = 0; i < draco_size; ++i) bytes[i] = uint8_t(reader.read_bits(8));
    trace.element(position, SyntaxElement::draco_data, draco_size, "[0.." + std::to_string(draco_size) + ")");
    try {
      check_draco_header(bytes.data(), bytes.size(), vertex_count, face_count,
                         order_mode == IntraOrderMode::edgebreaker_mapped);
    } catch (const SyntaxFailure&) {
      // Coverage only: a payload that check 0 refuses and whose decoded positions would also be
      // outside the lattice (check 3) shows that check 0 comes first (10.3).
      if constexpr (coverage::kEnabled) {
        try {
          decode_draco(bytes.data(), bytes.size(), sequence.position_bits - shift, face_count == 0);
        } catch (const SyntaxFailure& later) {
          if (later.error_class == ErrorClass::out_of_range) D3DMC_COVER("order:draco_header_before_decode");
        }
      }
      throw;
    }
    DracoMesh mesh = decode_draco(bytes.data(), bytes.size(), sequence.position_bits - shift, face_count == 0);
    const bool mapped = order_mode == IntraOrderMode::edgebreaker_mapped;
    if (mapped) {
      // 8.3.1: with a vertex map, several points may be one vertex; every point is a face corner.
      if (mesh.points.size() < vertex_count || mesh.points.size() > 3 * uint64_t(face_count))
        fail(ErrorClass::intra_payload, "Draco mesh has " + std::to_string(mesh.points.size()) +
                                            " points, outside [vertex_count, 3 x face_count] = [" +
                                            std::to_string(vertex_count) + ", " + std::to_string(3 * uint64_t(face_count)) + "]");
    } else if (mesh.points.size() != vertex_count) {
      fail(ErrorClass::intra_payload, "Draco mesh has " + std::to_string(mesh.points.size()) +
                                          " points, vertex_count is " + std::to_string(vertex_count));
    }
    if (mesh.faces.size() != face_count)
      fail(ErrorClass::intra_payload, "Draco mesh has " + std::to_string(mesh.faces.size()) +
                                          " faces, face_count is " + std::to_string(face_count));
    const bool permuted = order_mode == IntraOrderMode::edgebreaker_permuted ||
                          order_mode == IntraOrderMode::edgebreaker_delta_permuted;
    if (permuted) {
      // 8.3.2: Draco point j is output vertex Permutation[ j ], coded as vertex_permutation[ j ]
      // (mode 1) or as the difference from Permutation[ j - 1 ], Permutation[ -1 ] = 0 (mode 3).
      const bool deltas = order_mode == IntraOrderMode::edgebreaker_delta_permuted;
      const int bits = permutation_bits(vertex_count);
      if (!deltas && bits == 0) D3DMC_COVER("intra_order_mode:1_single_vertex");  // elements of 0 bits
      std::vector<uint32_t> permutation(vertex_count);
      std::vector<bool> seen(vertex_count, false);
      int64_t previous = 0;
      for (uint32_t j = 0; j < vertex_count; ++j) {
        const uint64_t position = reader.stream_position();
        const SyntaxElement se = deltas ? SyntaxElement::vertex_permutation_delta : SyntaxElement::vertex_permutation;
        const int64_t coded = deltas ? reader.read_se() : int64_t(reader.read_bits(bits));
        if (reader.error()) fail(ErrorClass::truncated, std::string("unit ends inside ") + info(se).name);
        if (trace.on()) trace.element(position, se, coded, "[" + std::to_string(j) + "]");
        const int64_t value = deltas ? previous + coded : coded;
        if (value < 0 || value >= int64_t(vertex_count) || seen[size_t(value)])
          fail(ErrorClass::out_of_range, "Permutation[" + std::to_string(j) + "] = " + std::to_string(value) +
                                             " is not a new index below vertex_count");
        seen[size_t(value)] = true;
        permutation[j] = uint32_t(value);
        previous = value;
      }
      frame->positions.assign(vertex_count, LatticePoint{});
      for (uint32_t j = 0; j < vertex_count; ++j) frame->positions[permutation[j]] = mesh.points[j];
      for (Triangle& t : mesh.faces)
        for (uint32_t& v : t) v = permutation[v];
    } else if (mapped) {
      // 8.3.3: Draco point j is output vertex Map[ j ]; the points of one vertex share its position.
      const std::vector<uint32_t> map = decode_vertex_map(reader, trace, mesh.points, mesh.faces, vertex_count);
      if (mesh.points.size() > vertex_count) D3DMC_COVER("vertex_map:merged");
      frame->positions.assign(vertex_count, LatticePoint{});
      for (size_t j = 0; j < map.size(); ++j) frame->positions[map[j]] = mesh.points[j];
      for (Triangle& t : mesh.faces)
        for (uint32_t& v : t) v = map[v];
    } else {
      frame->positions = std::move(mesh.points);
    }
    // 8.3.4: each coarse coordinate names the middle of its 2^shift fine coordinates.
    if (shift > 0) {
      const int64_t lattice_max = (int64_t{1} << sequence.position_bits) - 1;
      for (LatticePoint& p : frame->positions)
        for (int c = 0; c < 3; ++c)
          p[c] = int32_t(std::min<int64_t>((int64_t(p[c]) << shift) + ((int64_t{1} << shift) >> 1), lattice_max));
    }
    frame->faces = std::make_shared<const std::vector<Triangle>>(std::move(mesh.faces));
  }
  while (!reader.byte_aligned()) {
    const uint64_t position = reader.stream_position();
    const uint32_t bit = reader.read_bit();
    trace.element(position, SyntaxElement::alignment_zero_bit, bit);
    if (bit != 0) {
      D3DMC_COVER("rule:i_mesh_alignment_bit");
      // 10.3: the alignment bits are checked before the bytes after them.
      if (reader.bits_left() > (8 - reader.position() % 8) % 8) D3DMC_COVER("order:alignment_before_trailing");
      fail(ErrorClass::out_of_range, "alignment_zero_bit is 1");
    }
  }
  // 7.3.4.2 (version 1.8): the corners' texture coordinates, byte aligned after the I-mesh syntax.
  if (sequence.texcoord_enabled && face_count > 0)
    frame->texcoords = decode_texcoords(reader, trace, vertex_count, *frame->faces);
  if (sequence.texcoord_enabled && face_count == 0) D3DMC_COVER("texcoord:point_cloud");
  if (reader.bits_left() != 0)
    fail(ErrorClass::trailing_data, std::to_string(reader.bits_left() / 8) + " bytes after the I-mesh syntax");
}

}  // namespace d3dmc::dec
