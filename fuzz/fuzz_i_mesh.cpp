// libFuzzer target: one I-mesh payload (its header, the Draco payload, the permutation or the
// vertex map) after the sequence header of a conformance stream chosen by the first byte; the
// CRC is made right by the harness.
#include <cstddef>
#include <cstdint>

#include "decoder.h"
#include "fuzz_seeds.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const auto& seeds = d3dmc::fuzz::seeds();
  const d3dmc::fuzz::Seed& seed = seeds[data[0] % seeds.size()];
  if (seed.sequence_unit.empty()) return 0;
  std::vector<uint8_t> s = seed.stream_header;
  s.insert(s.end(), seed.sequence_unit.begin(), seed.sequence_unit.end());
  d3dmc::fuzz::append_unit(s, 2, data + 1, size - 1);
  d3dmc::fuzz::append_unit(s, 5, nullptr, 0);
  d3dmc::dec::DecoderOptions options;
  options.limits = *d3dmc::level_limits(2);
  try {
    d3dmc::dec::decode_stream(s.data(), s.size(), options, [](const d3dmc::dec::DecodedFrame&) {});
  } catch (const d3dmc::dec::DecodeError&) {
  }
  return 0;
}
