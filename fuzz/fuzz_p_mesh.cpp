// libFuzzer target: one P-mesh payload after the I-mesh of a conformance stream, the CRC made
// right by the harness so that every input reaches the P-mesh parser. The first byte chooses
// the stream (versions 1.0 to 1.5, the coding tools); the rest is the payload, decoded twice in
// a row so that the second P-mesh predicts from the first.
#include <cstddef>
#include <cstdint>

#include "decoder.h"
#include "fuzz_seeds.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const auto& seeds = d3dmc::fuzz::seeds();
  const d3dmc::fuzz::Seed& seed = seeds[data[0] % seeds.size()];
  if (seed.first_i_mesh.empty()) return 0;
  std::vector<uint8_t> s = seed.stream_header;
  s.insert(s.end(), seed.sequence_unit.begin(), seed.sequence_unit.end());
  s.insert(s.end(), seed.first_i_mesh.begin(), seed.first_i_mesh.end());
  d3dmc::fuzz::append_unit(s, 3, data + 1, size - 1);
  d3dmc::fuzz::append_unit(s, 3, data + 1, size - 1);
  d3dmc::fuzz::append_unit(s, 5, nullptr, 0);
  try {
    d3dmc::dec::decode_stream(s.data(), s.size(), {}, [](const d3dmc::dec::DecodedFrame&) {});
  } catch (const d3dmc::dec::DecodeError&) {
  }
  return 0;
}
