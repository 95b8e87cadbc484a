// Frame records of the canonical output (clause 8.6.1), read back from a decoder's output file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace d3dmc::conformance {

// One frame_record: vertex_count, face_count (bit 31: HasTexCoords, version 1.8), the faces,
// with texture coordinates their count, values and per-face indices, mesh_index, mesh_time, the
// positions, all little-endian 32-bit words.
struct RecordView {
  const uint8_t* data = nullptr;
  size_t offset = 0;  // in the output file
  size_t size = 0;
  uint32_t word(size_t i) const;
  uint32_t vertex_count() const { return word(0); }
  uint32_t face_count() const { return word(1) & 0x7FFFFFFF; }
  bool has_texcoords() const { return (word(1) >> 31) != 0; }
  uint32_t face(uint32_t f, int n) const { return word(2 + 3 * size_t(f) + n); }
  // The texture coordinate section (8.6.1): 1 + 2 NumTexValues + 3 face_count words, or none.
  size_t texcoord_start() const { return 2 + 3 * size_t(face_count()); }
  uint32_t texcoord_count() const { return has_texcoords() ? word(texcoord_start()) : 0; }
  size_t texcoord_words() const { return has_texcoords() ? 1 + 2 * size_t(texcoord_count()) + 3 * size_t(face_count()) : 0; }
  uint32_t texcoord_word(size_t i) const { return word(texcoord_start() + 1 + i); }  // values, then indices
  uint32_t mesh_index() const { return word(texcoord_start() + texcoord_words()); }
  uint32_t mesh_time() const { return word(texcoord_start() + texcoord_words() + 1); }
  uint32_t position(uint32_t v, int c) const { return word(texcoord_start() + texcoord_words() + 2 + 3 * size_t(v) + c); }
};

// Splits an output into frame records. Returns what is wrong when it is not a whole number of
// well-formed records (views of the records before the defect are still in *records).
std::optional<std::string> split_records(const std::vector<uint8_t>& bytes, std::vector<RecordView>* records);

// The first difference between two records, as "frame M vertex V: expected (x,y,z) got (x,y,z)",
// "frame M face F: ..." or "frame M: mesh_time expected A got B"; empty when they are identical.
std::string first_difference(const RecordView& expected, const RecordView& actual, uint32_t label_index);

}  // namespace d3dmc::conformance
