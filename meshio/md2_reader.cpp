// Quake II MD2 models: every frame's vertices as bytes of that frame's scale and offset, one set
// of triangles. Frames are read in file order; a position is byte * scale + offset, computed in
// double so that each frame lies exactly on its own grid. MD2 triangles wind clockwise; they are
// turned to the counter-clockwise order of OBJ and glTF (corners 0, 2, 1). Texture coordinates
// (per corner, indexed separately) and the normal indices are not read.

#include "animation_io.h"
#include "binary_input.h"

namespace d3dmc::meshio {

namespace {

using namespace detail;

constexpr uint32_t kHeaderSize = 68;
constexpr uint32_t kFrameHeaderSize = 40;  // scale, translate, name[16]

}  // namespace

Animation read_md2(const std::string& path, const ReadOptions& options) {
  const std::string data = read_binary_file(path, options);
  const BinaryInput in(path, data);
  in.need(0, 1, kHeaderSize, "the MD2 header");
  if (data.compare(0, 4, "IDP2") != 0) in.fail_at(0, "not an MD2 file (no IDP2 magic)");
  if (in.i32le(4) != 8) in.fail_at(4, "MD2 version " + std::to_string(in.i32le(4)) + " (only version 8 is read)");
  const char* field_names[] = {"skin width", "skin height", "frame size", "skin count", "vertex count",
                               "texture coordinate count", "triangle count", "GL command count", "frame count",
                               "skin offset", "texture coordinate offset", "triangle offset", "frame offset",
                               "GL command offset", "end offset"};
  int32_t field[15];
  for (int i = 0; i < 15; ++i) {
    field[i] = in.i32le(8 + 4 * uint32_t(i));
    if (field[i] < 0) in.fail_at(8 + 4 * uint64_t(i), std::string("negative ") + field_names[i]);
  }
  const uint32_t frame_size = uint32_t(field[2]), vertex_count = uint32_t(field[4]), triangle_count = uint32_t(field[6]),
                 frame_count = uint32_t(field[8]), triangle_offset = uint32_t(field[11]),
                 frame_offset = uint32_t(field[12]);
  if (vertex_count == 0) in.fail_at(24, "no vertices");
  if (frame_count == 0) in.fail_at(40, "no frames");
  if (frame_size < kFrameHeaderSize + 4 * uint64_t(vertex_count))
    in.fail_at(16, "frame size " + std::to_string(frame_size) + " is too small for " + std::to_string(vertex_count) +
                       " vertices (needs " + std::to_string(kFrameHeaderSize + 4 * uint64_t(vertex_count)) + ")");
  in.need(triangle_offset, triangle_count, 12, "the triangles");
  in.need(frame_offset, frame_count, frame_size, "the frames");

  Animation animation;
  Mesh first;
  size_t degenerate = 0;
  for (uint32_t t = 0; t < triangle_count; ++t) {
    const uint64_t at = triangle_offset + 12 * uint64_t(t);
    std::array<uint32_t, 3> corner{};
    for (int k = 0; k < 3; ++k) {
      corner[k] = in.u16le(at + 2 * uint64_t(k));
      if (corner[k] >= vertex_count)
        in.fail_at(at + 2 * uint64_t(k), "triangle " + std::to_string(t) + " refers to vertex " +
                                             std::to_string(corner[k]) + " of " + std::to_string(vertex_count));
    }
    if (corner[0] == corner[1] || corner[1] == corner[2] || corner[0] == corner[2]) {
      ++degenerate;
      continue;
    }
    first.faces.push_back({corner[0], corner[2], corner[1]});
  }
  if (degenerate) animation.notes.push_back(std::to_string(degenerate) + " degenerate triangles dropped");

  animation.frames.reserve(frame_count);
  for (uint32_t f = 0; f < frame_count; ++f) {
    const uint64_t at = frame_offset + uint64_t(f) * frame_size;
    double scale[3], offset[3];
    for (int axis = 0; axis < 3; ++axis) {
      scale[axis] = in.f32le(at + 4 * uint64_t(axis));
      offset[axis] = in.f32le(at + 12 + 4 * uint64_t(axis));
      if (!std::isfinite(scale[axis]) || !std::isfinite(offset[axis]))
        in.fail_at(at, "frame " + std::to_string(f) + " has a scale or offset that is not finite");
    }
    const char* name = data.data() + at + 24;
    animation.frame_names.emplace_back(name, strnlen(name, 16));
    Mesh mesh;
    mesh.faces = first.faces;
    mesh.positions.resize(vertex_count);
    const unsigned char* packed = reinterpret_cast<const unsigned char*>(data.data() + at + kFrameHeaderSize);
    for (uint32_t v = 0; v < vertex_count; ++v)
      for (int axis = 0; axis < 3; ++axis) mesh.positions[v][axis] = packed[4 * v + uint32_t(axis)] * scale[axis] + offset[axis];
    animation.frames.push_back(std::move(mesh));
  }
  return animation;
}

}  // namespace d3dmc::meshio
