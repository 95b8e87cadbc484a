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

// Version 1.8: the static texture coordinates of a GOM (clause 8.3.5), as integers on their own
// lattice: corner k of face f has the coordinate values[ corners[ f ][ k ] ], whose float value
// is origin[ c ] + step * values[ i ][ c ].
using TexCoordPoint = std::array<int32_t, 2>;
struct TexCoordSet {
  int bits = 0;  // texcoord_bits
  double origin[2] = {0, 0};
  double step = 1;
  std::vector<TexCoordPoint> values;  // in the order the corners first use them
  std::vector<Triangle> corners;      // per face, indices into values
};

struct LatticeFrame {
  uint32_t mesh_index = 0;
  uint32_t mesh_time = 0;
  std::vector<LatticePoint> positions;
  // Shared by every frame of a GOM.
  std::shared_ptr<const std::vector<Triangle>> faces;
  // Shared by every frame of a GOM; null where the GOM carries none (every stream before 1.8).
  std::shared_ptr<const TexCoordSet> texcoords;
};

// frame_record( ) of 8.6, every field a little-endian 32-bit word: vertex_count, face_count
// (plus 2^31 where the GOM carries texture coordinates, version 1.8), the faces, then with
// texture coordinates their count, the values (u, v) and the three value indices of every face,
// then mesh_index, mesh_time, the positions. Connectivity comes first so that a hash can
// resume from the state after it for every frame of a GOM.
std::vector<uint8_t> canonical_record(const LatticeFrame& frame);

// Feeds the record to an MD5 without building it.
void hash_record(const LatticeFrame& frame, Md5* md5);

// Frame hashes of the frames of one GOM: the connectivity is hashed once, when the first of
// them is hashed (not at all when none is).
class FrameHasher {
 public:
  void set_connectivity(uint32_t vertex_count, const std::vector<Triangle>* faces,
                        const TexCoordSet* texcoords = nullptr);
  Md5Digest frame_md5(const LatticeFrame& frame) const;

 private:
  mutable Md5 after_connectivity_;
  mutable bool hashed_ = false;
  const std::vector<Triangle>* faces_ = nullptr;
  const TexCoordSet* texcoords_ = nullptr;
  uint32_t vertex_count_ = 0;
};

Md5Digest frame_md5(const LatticeFrame& frame);

}  // namespace d3dmc
