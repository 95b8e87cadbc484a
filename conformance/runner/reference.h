// The reference decoder library run in-process: what every stream decodes to, and how every
// reject stream is rejected, to check the suite and to locate a third-party decoder's mismatch.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "canonical.h"

namespace d3dmc::conformance {

struct ReferenceDecode {
  bool rejected = false;
  std::string error_class;    // when rejected
  std::string error_message;  // when rejected
  std::vector<LatticeFrame> frames;
  std::vector<std::string> frame_md5;  // hex, one per frame
  std::string stream_md5;              // hex
};

// verify: a frame without a matching frame_md5 rejects the stream (hash_mismatch), as d3dmc-dec --verify.
// level: the decoder level of clause 10.4 (0: the default).
ReferenceDecode reference_decode(const std::vector<uint8_t>& stream, uint32_t start_mesh_index, bool verify,
                                 int level = 0);

}  // namespace d3dmc::conformance
