// Conformance streams as the fuzz harnesses' starting points: read once, split into units.
#pragma once

#include <zlib.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace d3dmc::fuzz {

struct Seed {
  std::vector<uint8_t> stream_header;    // magic and version, 6 bytes
  std::vector<uint8_t> sequence_unit;    // the whole sequence_header unit
  std::vector<uint8_t> first_i_mesh;     // the whole first i_mesh unit
};

inline void append_unit(std::vector<uint8_t>& out, int type, const uint8_t* payload, size_t size) {
  const size_t start = out.size();
  out.push_back(uint8_t(type));
  for (int i = 0; i < 4; ++i) out.push_back(uint8_t(uint32_t(size) >> (24 - 8 * i)));
  out.insert(out.end(), payload, payload + size);
  const uint32_t crc = uint32_t(crc32(crc32(0L, Z_NULL, 0), out.data() + start, uInt(out.size() - start)));
  for (int i = 0; i < 4; ++i) out.push_back(uint8_t(crc >> (24 - 8 * i)));
}

inline Seed load_seed(const std::string& name) {
  std::ifstream in(std::string(D3DMC_SOURCE_DIR) + "/conformance/streams/" + name + "/stream.d3dmc", std::ios::binary);
  const std::vector<uint8_t> s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Seed seed;
  if (s.size() < 6) return seed;
  seed.stream_header.assign(s.begin(), s.begin() + 6);
  for (size_t at = 6; at + 9 <= s.size();) {
    const size_t size = size_t(s[at + 1]) << 24 | size_t(s[at + 2]) << 16 | size_t(s[at + 3]) << 8 | s[at + 4];
    if (at + 9 + size > s.size()) break;
    std::vector<uint8_t> unit(s.begin() + long(at), s.begin() + long(at + 9 + size));
    if (s[at] == 1 && seed.sequence_unit.empty()) seed.sequence_unit = unit;
    if (s[at] == 2 && seed.first_i_mesh.empty()) seed.first_i_mesh = unit;
    at += 9 + size;
  }
  return seed;
}

// Streams of every version and tool, chosen by the first byte of a fuzz input.
inline const std::vector<Seed>& seeds() {
  static const std::vector<Seed> all = {load_seed("BASIC_A_1"), load_seed("TOOLS_A_1"), load_seed("TOOLS_C_1"),
                                        load_seed("TOOLS_D_1"), load_seed("MODES_A_1"), load_seed("MAP_B_1"),
                                        load_seed("RESID_A_1"), load_seed("AFFINE_A_1"),
                                        load_seed("LEAN_A_1")};
  return all;
}

}  // namespace d3dmc::fuzz
