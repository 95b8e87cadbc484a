// The affine key geometry (version 1.7, clause 8.4.7.1): the fits of a GOM on its I-mesh's
// positions (KeyPos), decoded as the encoder reconstructs them whatever the ridges, GOMs and
// temporal references, and the decoder's kept fits against decoding from a later I-mesh.
#include <gtest/gtest.h>

#include "decode_frames.h"
#include "encoder.h"
#include "stream_test_util.h"
#include "syntax.h"
#include "test_sequences.h"

using namespace d3dmc;

namespace {

std::vector<meshio::Mesh> sample(size_t n) { return test::load_frames(std::string(D3DMC_SAMPLE_DIR) + "/fox-walk", n); }

enc::EncodeResult encode(const std::vector<meshio::Mesh>& frames, const std::string& tool_list, int gom_length,
                         const enc::StreamOverrides* overrides = nullptr) {
  enc::EncoderConfig config;
  std::string error;
  if (!enc::parse_tools(tool_list, &config.tools, &error)) throw std::runtime_error(error);
  config.lambda = 5e-6;  // cells of every mode: the known neighbours of a vertex change between meshes
  // Each quantization chosen with D counted once, as these streams were first written: with the
  // flag cleared they still parse.
  config.quant_distortion_weight = 1;
  config.gom_length = gom_length;
  config.overrides = overrides;
  config.measure_quality = false;
  return enc::encode_sequence(frames, config);
}

// The last byte of the sequence header: the six tool flags, affine_key_geometry_flag, reserved_zero_1bit.
uint8_t& tool_byte(std::vector<test::Unit>& units) {
  EXPECT_EQ(units[0].type, int(UnitType::sequence_header));
  return units[0].payload.back();
}

void expect_reconstruction(const enc::EncodeResult& result, const std::string& what) {
  const std::vector<dec::DecodedFrame> decoded = test::decode(result.stream, test::verifying());
  ASSERT_EQ(decoded.size(), result.reconstruction.size()) << what;
  for (size_t i = 0; i < decoded.size(); ++i)
    ASSERT_EQ(decoded[i].frame.positions, result.reconstruction[i].positions) << what << ", frame " << i;
}

TEST(AffineKey, TheFlagIsSetAndTheDecoderTakesTheFitsFromTheIMesh) {
  const std::vector<meshio::Mesh> frames = sample(8);
  const enc::EncodeResult key = encode(frames, "all", 0);
  ASSERT_EQ(key.stream[5], kAffineKeyGeometryVersionMinor);
  std::vector<test::Unit> units = test::split_units(key.stream);
  EXPECT_EQ(tool_byte(units) & 3, 2) << "affine_key_geometry_flag 1, reserved_zero_1bit 0";
  expect_reconstruction(key, "key geometry");
  // The same stream read with the flag cleared fits on the reference mesh: other predictions,
  // other frames, so the frame hashes the encoder wrote fail.
  tool_byte(units) = uint8_t(tool_byte(units) & ~2);
  const std::vector<uint8_t> cleared = test::join_units(key.stream, units);
  EXPECT_THROW(test::decode(cleared, test::verifying()), dec::DecodeError);
  dec::DecoderOptions unchecked;
  unchecked.check_hashes = false;
  const std::vector<dec::DecodedFrame> other = test::decode(cleared, unchecked);
  ASSERT_EQ(other.size(), frames.size());
  size_t differing = 0;
  for (size_t i = 1; i < other.size(); ++i) differing += other[i].frame.positions != key.reconstruction[i].positions;
  EXPECT_GT(differing, 0u);
  // Without the tool, a version 1.6 stream, whose sequence header has reserved_zero_2bits there.
  const enc::EncodeResult reference = encode(frames, "all,-affine-key", 0);
  EXPECT_EQ(reference.stream[5], kCompactHeaderVersionMinor);
  expect_reconstruction(reference, "fit on the reference");
}

TEST(AffineKey, RidgesGomsAndTemporalReferencesDecodeToTheReconstruction) {
  const std::vector<meshio::Mesh> frames = sample(13);
  enc::StreamOverrides overrides;
  overrides.affine_ridge = [](uint32_t mesh) { return int((mesh * 5 / 2) % 4); };
  const enc::EncodeResult result = encode(frames, "all", 4, &overrides);
  ASSERT_EQ(result.stream[5], kAffineKeyGeometryVersionMinor);
  int intra = 0, extrapolated = 0;
  for (const auto& m : result.meshes) {
    intra += m.intra;
    extrapolated += m.temporal_weight != 0;
  }
  EXPECT_GE(intra, 3) << "GOMs of 4 meshes";
  EXPECT_GE(extrapolated, 1) << "a P-mesh predicted from its extrapolated reference, the fit still on KeyPos";
  expect_reconstruction(result, "ridges forced");
}

TEST(AffineKey, DecodingFromALaterIMeshGivesTheSameFrames) {
  const std::vector<meshio::Mesh> frames = sample(12);
  enc::StreamOverrides overrides;
  overrides.affine_ridge = [](uint32_t mesh) { return int(1 + mesh % 3); };
  const enc::EncodeResult result = encode(frames, "all", 4, &overrides);
  const std::vector<dec::DecodedFrame> all = test::decode(result.stream, test::verifying());
  ASSERT_EQ(all.size(), frames.size());
  for (uint32_t start : {4u, 8u}) {
    ASSERT_TRUE(result.meshes[start].intra) << start;
    dec::DecoderOptions options = test::verifying();
    options.start_mesh_index = start;
    const std::vector<dec::DecodedFrame> later = test::decode(result.stream, options);
    ASSERT_EQ(later.size(), frames.size() - start);
    for (size_t i = 0; i < later.size(); ++i)
      EXPECT_EQ(later[i].frame.positions, all[start + i].frame.positions) << "from " << start << ", frame " << i;
  }
}

}  // namespace
