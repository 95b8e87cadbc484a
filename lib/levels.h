// Decoder levels (clause 10.4): the most a decoder of a level must decode. A decoder announces
// the level it supports and may refuse, before allocating anything for it, a stream that needs
// more; the refusal is the error class limit_exceeded, not a verdict on the stream's conformance.
#pragma once

#include <cstdint>

namespace d3dmc {

struct DecoderLimits {
  int level = 0;                // the level these limits are (0: limits of no level)
  uint32_t max_vertices = 0;    // vertex_count of an I-mesh
  uint32_t max_faces = 0;       // face_count of an I-mesh
  uint32_t max_frames = 0;      // frame_count of the sequence header
  uint32_t max_unit_bytes = 0;  // unit_size of a unit
};

// Table 10-2. Level 3 is every stream the syntax allows (Table 7-1 maxima): the reference
// decoder's default.
inline constexpr DecoderLimits kLevels[] = {
    {1, 65536, 131072, 65536, 16u << 20},
    {2, 1048576, 2097152, 1048576, 256u << 20},
    {3, 16777216, 33554432, 0x7FFFFFFF, 0x7FFFFFFF},
};
inline constexpr int kLevelCount = int(sizeof(kLevels) / sizeof(kLevels[0]));
inline constexpr DecoderLimits kDefaultLimits = kLevels[kLevelCount - 1];

// The limits of level `level` (1 to kLevelCount), or nullptr.
inline const DecoderLimits* level_limits(int level) {
  return level >= 1 && level <= kLevelCount ? &kLevels[level - 1] : nullptr;
}

}  // namespace d3dmc
