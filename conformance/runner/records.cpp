#include "records.h"

namespace d3dmc::conformance {

uint32_t RecordView::word(size_t i) const {
  const uint8_t* p = data + 4 * i;
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

std::optional<std::string> split_records(const std::vector<uint8_t>& bytes, std::vector<RecordView>* records) {
  records->clear();
  size_t offset = 0;
  while (offset < bytes.size()) {
    const size_t remaining = bytes.size() - offset;
    const std::string where = "frame record " + std::to_string(records->size()) + " at byte " + std::to_string(offset);
    if (remaining < 16)
      return "the output ends with " + std::to_string(remaining) + " bytes after " + std::to_string(records->size()) +
             " frame records, fewer than the 16 of a record";
    RecordView view{bytes.data() + offset, offset, 0};
    // 64-bit arithmetic: garbage counts must not wrap around into a plausible size.
    uint64_t size = 16 + 12 * (uint64_t(view.vertex_count()) + uint64_t(view.face_count()));
    if (view.has_texcoords() && size + 4 <= remaining)
      size += 4 + 8 * uint64_t(view.word(view.texcoord_start())) + 12 * uint64_t(view.face_count());
    else if (view.has_texcoords())
      size += 4;
    if (size > remaining)
      return where + ": vertex_count " + std::to_string(view.vertex_count()) + " and face_count " +
             std::to_string(view.face_count()) + " need " + std::to_string(size) + " bytes, " +
             std::to_string(remaining) + " remain";
    view.size = size_t(size);
    records->push_back(view);
    offset += view.size;
  }
  return std::nullopt;
}
namespace {
std::string triple(uint32_t a, uint32_t b, uint32_t c) {
  return "(" + std::to_string(a) + "," + std::to_string(b) + "," + std::to_string(c) + ")";
}
}  // namespace

std::string first_difference(const RecordView& expected, const RecordView& actual, uint32_t label_index) {
  const std::string frame = "frame " + std::to_string(label_index);
  auto field = [&](const char* name, uint32_t e, uint32_t a) {
    return frame + ": " + name + " expected " + std::to_string(e) + " got " + std::to_string(a);
  };
  if (expected.vertex_count() != actual.vertex_count())
    return field("vertex_count", expected.vertex_count(), actual.vertex_count());
  if (expected.face_count() != actual.face_count())
    return field("face_count", expected.face_count(), actual.face_count());
  for (uint32_t f = 0; f < expected.face_count(); ++f)
    for (int n = 0; n < 3; ++n)
      if (expected.face(f, n) != actual.face(f, n))
        return frame + " face " + std::to_string(f) + ": expected " +
               triple(expected.face(f, 0), expected.face(f, 1), expected.face(f, 2)) + " got " +
               triple(actual.face(f, 0), actual.face(f, 1), actual.face(f, 2));
  if (expected.has_texcoords() != actual.has_texcoords())
    return field("HasTexCoords", expected.has_texcoords(), actual.has_texcoords());
  if (expected.texcoord_count() != actual.texcoord_count())
    return field("NumTexValues", expected.texcoord_count(), actual.texcoord_count());
  for (size_t i = 0; i + 1 < expected.texcoord_words(); ++i)
    if (expected.texcoord_word(i) != actual.texcoord_word(i)) {
      const size_t values = 2 * size_t(expected.texcoord_count());
      return frame + (i < values ? " texture coordinate value " + std::to_string(i / 2) + " component " + std::to_string(i % 2)
                                 : " texture coordinate index of face " + std::to_string((i - values) / 3) + " corner " +
                                       std::to_string((i - values) % 3)) +
             ": expected " + std::to_string(expected.texcoord_word(i)) + " got " + std::to_string(actual.texcoord_word(i));
    }
  if (expected.mesh_index() != actual.mesh_index()) return field("mesh_index", expected.mesh_index(), actual.mesh_index());
  if (expected.mesh_time() != actual.mesh_time()) return field("mesh_time", expected.mesh_time(), actual.mesh_time());
  const uint32_t vertices = expected.vertex_count();
  uint32_t first = vertices, differing = 0;
  for (uint32_t v = 0; v < vertices; ++v) {
    bool same = true;
    for (int c = 0; c < 3; ++c) same = same && expected.position(v, c) == actual.position(v, c);
    if (!same) {
      if (first == vertices) first = v;
      ++differing;
    }
  }
  if (first == vertices) return "";
  std::string text = frame + " vertex " + std::to_string(first) + ": expected " +
                     triple(expected.position(first, 0), expected.position(first, 1), expected.position(first, 2)) +
                     " got " + triple(actual.position(first, 0), actual.position(first, 1), actual.position(first, 2));
  // How many differ tells a single bit flip from a drifting prediction.
  if (differing > 1) text += " (" + std::to_string(differing) + " of " + std::to_string(vertices) + " vertices differ)";
  return text;
}

}  // namespace d3dmc::conformance
