// What the tests of the P-mesh header syntax (lean_header_test, compact_header_test) share: a
// tool set by name, the decoder's output checked against the encoder's reconstruction, and the
// header elements of every P-mesh read from the decoder's trace.
#pragma once

#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "decode_frames.h"
#include "decoder.h"
#include "encoder.h"

namespace d3dmc::test {

inline enc::CodingTools tools(const std::string& text) {
  enc::CodingTools t;
  std::string error;
  EXPECT_TRUE(enc::parse_tools(text, &t, &error)) << error;
  return t;
}

inline void expect_reconstruction(const enc::EncodeResult& result) {
  const std::vector<dec::DecodedFrame> decoded = decode(result.stream, verifying());
  ASSERT_EQ(decoded.size(), result.reconstruction.size());
  for (size_t i = 0; i < decoded.size(); ++i)
    ASSERT_EQ(decoded[i].frame.positions, result.reconstruction[i].positions) << "frame " << i;
}

// The P-mesh header elements of a stream, from the decoder's trace: one map per P-mesh, from the
// element's name (with its indices) to its value; the unit framing, frame hashes, mesh_* elements
// and the CABAC-coded data are left out.
inline std::vector<std::map<std::string, int64_t>> p_headers(const std::vector<uint8_t>& stream) {
  std::ostringstream trace;
  dec::DecoderOptions options;
  options.trace = &trace;
  decode(stream, options);
  std::vector<std::map<std::string, int64_t>> out;
  std::istringstream lines(trace.str());
  for (std::string line; std::getline(lines, line);) {
    std::istringstream fields(line);
    std::string position, name, descriptor, colon;
    int64_t value = 0;
    if (!(fields >> position >> name >> descriptor >> colon >> value) || colon != ":") continue;
    if (name == "mesh_time_delta_minus1") out.emplace_back();
    if (!out.empty() && name != "cabac_alignment_zero_bit" && descriptor != "ae(v)" &&
        name.rfind("frame_md5", 0) != 0 && name.rfind("mesh_", 0) != 0 && name.rfind("unit_", 0) != 0)
      out.back()[name] = value;
  }
  return out;
}

}  // namespace d3dmc::test
