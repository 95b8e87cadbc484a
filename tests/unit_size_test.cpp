// The unit_size of version 1.6 (clause 7.3.2): 1 to 5 bytes of seven bits each, most significant
// first, in place of u(32); the shortest code only; every unit parser reads it.
#include <gtest/gtest.h>

#include <sstream>

#include "decode_frames.h"
#include "decoder.h"
#include "encoder.h"
#include "stream_test_util.h"
#include "syntax.h"
#include "test_sequences.h"

using namespace d3dmc;

namespace {

std::vector<uint8_t> bytes_of(const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); }

TEST(UnitSize, CodesAreTheShortestSevenBitGroupsMostSignificantFirst) {
  EXPECT_EQ(bytes_of(unit_size_code(6, 0)), (std::vector<uint8_t>{0x00}));
  EXPECT_EQ(bytes_of(unit_size_code(6, 127)), (std::vector<uint8_t>{0x7F}));
  EXPECT_EQ(bytes_of(unit_size_code(6, 128)), (std::vector<uint8_t>{0x81, 0x00}));
  EXPECT_EQ(bytes_of(unit_size_code(6, 300)), (std::vector<uint8_t>{0x82, 0x2C})) << "the example of clause 7.4.2";
  EXPECT_EQ(bytes_of(unit_size_code(6, 16384)), (std::vector<uint8_t>{0x81, 0x80, 0x00}));
  EXPECT_EQ(bytes_of(unit_size_code(6, 0x7FFFFFFF)), (std::vector<uint8_t>{0x87, 0xFF, 0xFF, 0xFF, 0x7F}));
  EXPECT_EQ(bytes_of(unit_size_code(5, 300)), (std::vector<uint8_t>{0x00, 0x00, 0x01, 0x2C})) << "u(32) before 1.6";
  for (uint64_t size : {uint64_t(0), uint64_t(1), uint64_t(127), uint64_t(128), uint64_t(16383), uint64_t(16384),
                        uint64_t(2097151), uint64_t(2097152), uint64_t(0x7FFFFFFF)}) {
    const std::vector<uint8_t> code = bytes_of(unit_size_code(6, size));
    EXPECT_EQ(int(code.size()) + 1, unit_header_bytes(6, size)) << size;
    uint64_t parsed = 0;
    int bytes = 0;
    ASSERT_EQ(parse_unit_size(code.data(), code.size(), 6, &parsed, &bytes), UnitSizeCode::ok) << size;
    EXPECT_EQ(parsed, size);
    EXPECT_EQ(bytes, int(code.size()));
    EXPECT_EQ(parse_unit_size(code.data(), code.size() - 1, 6, &parsed, &bytes), UnitSizeCode::incomplete) << size;
  }
  uint64_t parsed = 0;
  int bytes = 0;
  const uint8_t leading[] = {0x80, 0x05};
  EXPECT_EQ(parse_unit_size(leading, 2, 6, &parsed, &bytes), UnitSizeCode::leading_zero);
  const uint8_t six[] = {0x81, 0x80, 0x80, 0x80, 0x80, 0x00};
  EXPECT_EQ(parse_unit_size(six, 6, 6, &parsed, &bytes), UnitSizeCode::too_long);
  EXPECT_EQ(parse_unit_size(six, 5, 6, &parsed, &bytes), UnitSizeCode::too_long) << "known at the fifth byte";
}

TEST(UnitSize, AVersion16StreamFramesEveryUnitInTheShortestCode) {
  const std::vector<meshio::Mesh> frames = test::load_frames(std::string(D3DMC_SAMPLE_DIR) + "/fox-walk", 8);
  enc::EncoderConfig config;
  config.lambda = 3e-4;
  config.measure_quality = false;
  const enc::EncodeResult result = enc::encode_sequence(frames, config);
  ASSERT_EQ(result.stream[5], 7) << "all tools: version 1.7, framed as version 1.6";
  const std::vector<test::Unit> units = test::split_units(result.stream);
  size_t framed = 6, with_u32 = 6, two_byte = 0;
  for (const test::Unit& u : units) {
    const size_t n = u.payload.size() < 128 ? 1 : u.payload.size() < 16384 ? 2 : 3;
    two_byte += n == 2;
    framed += 1 + n + u.payload.size() + 4;
    with_u32 += 9 + u.payload.size();
  }
  EXPECT_EQ(result.stream.size(), framed);
  EXPECT_GE(two_byte, 2u) << "the I-mesh and the larger P-meshes of the walk have 128 to 16383 bytes";
  EXPECT_GT(units.size(), two_byte + 8) << "the sequence header, frame hashes and end_of_stream take one byte";
  EXPECT_EQ(with_u32 - result.stream.size(), 3 * units.size() - two_byte) << "3 bytes less per unit, 2 per P-mesh";
  EXPECT_EQ(test::join_units(result.stream, units), result.stream);
  // The decoder's trace has the two elements of each unit_size byte, and agrees with the encoder's.
  std::ostringstream encoder_trace, decoder_trace;
  config.trace = &encoder_trace;
  enc::encode_sequence(frames, config);
  dec::DecoderOptions options;
  options.trace = &decoder_trace;
  test::decode(result.stream, options);
  EXPECT_EQ(encoder_trace.str(), decoder_trace.str());
  EXPECT_NE(decoder_trace.str().find("unit_size_more_flag"), std::string::npos);
  EXPECT_EQ(decoder_trace.str().find(" unit_size "), std::string::npos);
}

// Decodes and insists on the class and a message naming the check.
void expect_rejected(const std::vector<uint8_t>& s, dec::ErrorClass error_class, const std::string& message) {
  try {
    test::decode(s);
    ADD_FAILURE() << "decodes: " << message;
  } catch (const dec::DecodeError& e) {
    EXPECT_EQ(e.error_class(), error_class) << e.what();
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

TEST(UnitSize, MisCodedSizesAreRejectedAsTheHeaderIsRead) {
  const std::vector<meshio::Mesh> frames = test::load_frames(std::string(D3DMC_SAMPLE_DIR) + "/fox-walk", 3);
  enc::EncoderConfig config;
  config.measure_quality = false;
  const std::vector<uint8_t> s = enc::encode_sequence(frames, config).stream;
  ASSERT_EQ(s[5], 7) << "all tools: version 1.7, framed as version 1.6";
  ASSERT_EQ(s[6], uint8_t(UnitType::sequence_header));
  ASSERT_EQ(s[7], 42) << "one byte of unit_size for the sequence header";
  // The sequence header's unit_size with a leading zero group, then with six bytes.
  std::vector<uint8_t> leading = s;
  leading.insert(leading.begin() + 7, 0x80);
  expect_rejected(leading, dec::ErrorClass::out_of_range, "unit_size starts with a zero group");
  std::vector<uint8_t> six(s.begin(), s.begin() + 7);
  for (uint8_t b : {0x80 | 1, 0x80, 0x80, 0x80, 0x80, 0}) six.push_back(uint8_t(b));
  six.insert(six.end(), s.begin() + 8, s.end());
  expect_rejected(six, dec::ErrorClass::out_of_range, "unit_size takes more than 5 bytes");
  // The stream cut inside a unit_size of two bytes (the first I-mesh's).
  const size_t i_mesh = 6 + 1 + 1 + 42 + 4;
  ASSERT_EQ(s[i_mesh], uint8_t(UnitType::i_mesh));
  ASSERT_NE(s[i_mesh + 1] & 0x80, 0);
  expect_rejected(std::vector<uint8_t>(s.begin(), s.begin() + long(i_mesh + 2)), dec::ErrorClass::truncated,
                  "the stream ends inside a unit header");
  // Two bytes where one would do, CRC and all right, is still refused.
  std::vector<uint8_t> recoded = s;
  recoded[7] = 0x80;
  recoded.insert(recoded.begin() + 8, 42);
  expect_rejected(recoded, dec::ErrorClass::out_of_range, "zero group");
}

}  // namespace
