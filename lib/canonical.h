// The canonical decoded output (clause 8.6): the lattice frame every conforming decoder produces,
// its byte serialization and its MD5 frame hash.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "md5.h"

namespace d3dmc {

using LatticePoint = std::array<int32_t, 3>;
using Triangle = std::array<uint32_t, 3>;

struct LatticeFrame {
  uint32_t mesh_index = 0;
  uint32_t mesh_time = 0;
  std::vector<LatticePoint> positions;
  // Shared by every frame of a GOM.
  std::shared_ptr<const std::vector<Triangle>> faces;
};

// frame_record( ) of 8.6, every field a little-endian 32-bit word: vertex_count, face_count,
// the faces, mesh_index, mesh_time, the positions. Connectivity comes first so that a hash can
// resume from the state after it for every frame of a GOM.
std::vector<uint8_t> canonical_record(const LatticeFrame& frame);

// Feeds the record to an MD5 without building it.
void hash_record(const LatticeFrame& frame, Md5* md5);

// Frame hashes of the frames of one GOM: the connectivity is hashed once, when the first of
// them is hashed (not at all when none is).
class FrameHasher {
 public:
  void set_connectivity(uint32_t vertex_count, const std::vector<Triangle>* faces);
  Md5Digest frame_md5(const LatticeFrame& frame) const;

 private:
  mutable Md5 after_connectivity_;
  mutable bool hashed_ = false;
  const std::vector<Triangle>* faces_ = nullptr;
  uint32_t vertex_count_ = 0;
};

Md5Digest frame_md5(const LatticeFrame& frame);

}  // namespace d3dmc
