// libFuzzer target: a whole stream, as d3dmc-dec reads it (CRCs included).
#include <cstddef>
#include <cstdint>

#include "decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  d3dmc::dec::DecoderOptions options;
  options.limits = *d3dmc::level_limits(2);
  try {
    d3dmc::dec::decode_stream(data, size, options, [](const d3dmc::dec::DecodedFrame&) {});
  } catch (const d3dmc::dec::DecodeError&) {
  }
  return 0;
}
