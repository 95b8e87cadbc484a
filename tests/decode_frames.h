// The tests' one way to decode a whole stream into its frames (throws dec::DecodeError).
#pragma once

#include <cstdint>
#include <vector>

#include "decoder.h"

namespace d3dmc::test {

inline std::vector<dec::DecodedFrame> decode(const std::vector<uint8_t>& stream, dec::DecoderOptions options = {}) {
  std::vector<dec::DecodedFrame> frames;
  dec::decode_stream(stream.data(), stream.size(), options, [&](const dec::DecodedFrame& f) { frames.push_back(f); });
  return frames;
}

// Options under which every frame must match its frame_md5.
inline dec::DecoderOptions verifying() {
  dec::DecoderOptions options;
  options.verify = true;
  return options;
}

}  // namespace d3dmc::test
