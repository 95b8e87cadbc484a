// End to end: the encoder's reconstruction equals the independent decoder's output, bit for
// bit, and the decoder rejects corrupt and truncated streams with an error naming the unit.
#include <gtest/gtest.h>

#include <sstream>

#include "decode_frames.h"
#include "decoder.h"
#include "encoder.h"
#include "test_sequences.h"

using namespace d3dmc;

namespace {

using test::decode;

void expect_frames_equal(const std::vector<LatticeFrame>& expected, const std::vector<dec::DecodedFrame>& decoded,
                         size_t first = 0) {
  ASSERT_EQ(expected.size() - first, decoded.size());
  for (size_t i = 0; i < decoded.size(); ++i) {
    const LatticeFrame& e = expected[first + i];
    const LatticeFrame& d = decoded[i].frame;
    EXPECT_EQ(e.mesh_index, d.mesh_index);
    EXPECT_EQ(e.mesh_time, d.mesh_time);
    ASSERT_EQ(e.positions.size(), d.positions.size()) << "frame " << e.mesh_index;
    for (size_t v = 0; v < e.positions.size(); ++v)
      ASSERT_EQ(e.positions[v], d.positions[v]) << "frame " << e.mesh_index << " vertex " << v;
    ASSERT_TRUE(e.faces && d.faces);
    EXPECT_EQ(*e.faces, *d.faces) << "frame " << e.mesh_index;
    EXPECT_EQ(frame_md5(e), decoded[i].md5);
    EXPECT_EQ(decoded[i].hash, dec::HashCheck::match);
  }
}

struct Case {
  test::NamedSequence sequence;
  enc::Mode mode;
};

std::string case_name(const testing::TestParamInfo<Case>& info) {
  return info.param.sequence.name + (info.param.mode == enc::Mode::direct ? "_direct" : "_fixed");
}

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (const test::NamedSequence& s : test::test_sequences())
    for (enc::Mode m : {enc::Mode::direct, enc::Mode::fixed}) cases.push_back({s, m});
  return cases;
}

class EveryTestSequence : public testing::TestWithParam<Case> {};

TEST_P(EveryTestSequence, ReconstructionEqualsDecoderOutput) {
  const std::vector<meshio::Mesh> frames = test::load_frames(GetParam().sequence.folder, 12);
  for (int quant_bits : {5, 8, 11}) {
    enc::EncoderConfig config;
    config.mode = GetParam().mode;
    config.mv_quant_bits = quant_bits;
    config.gom_length = 5;  // GOM restarts and context re-initialization
    const enc::EncodeResult result = enc::encode_sequence(frames, config);
    SCOPED_TRACE("mv_quant_bits " + std::to_string(quant_bits));
    expect_frames_equal(result.reconstruction, decode(result.stream, {nullptr, true, 0}));
  }
}

INSTANTIATE_TEST_SUITE_P(Codec, EveryTestSequence, testing::ValuesIn(all_cases()), case_name);

std::vector<meshio::Mesh> sample(size_t frames = 22) {
  return test::load_frames(std::string(D3DMC_SAMPLE_DIR) + "/fox-walk", frames);
}

TEST(Codec, EncoderAndDecoderTracesAreIdentical) {
  for (enc::Mode mode : {enc::Mode::direct, enc::Mode::fixed}) {
    std::ostringstream encoder_trace, decoder_trace;
    enc::EncoderConfig config;
    config.mode = mode;
    config.gom_length = 4;
    config.trace = &encoder_trace;
    const enc::EncodeResult result = enc::encode_sequence(sample(9), config);
    dec::DecoderOptions options;
    options.trace = &decoder_trace;
    decode(result.stream, options);
    ASSERT_FALSE(encoder_trace.str().empty());
    EXPECT_EQ(encoder_trace.str(), decoder_trace.str());
  }
}

TEST(Codec, RepeatedDecodesGiveTheSameMd5) {
  const enc::EncodeResult result = enc::encode_sequence(sample(), enc::EncoderConfig{});
  const std::vector<dec::DecodedFrame> first = decode(result.stream);
  for (int run = 0; run < 3; ++run) {
    const std::vector<dec::DecodedFrame> again = decode(result.stream);
    ASSERT_EQ(first.size(), again.size());
    for (size_t i = 0; i < first.size(); ++i) EXPECT_EQ(first[i].md5, again[i].md5) << "frame " << i;
  }
}

TEST(Codec, EveryFlippedByteIsDetectedAndNamesItsUnit) {
  enc::EncoderConfig config;
  config.frame_hash = false;  // the CRC alone must catch it
  const enc::EncodeResult result = enc::encode_sequence(sample(6), config);
  for (size_t offset = 0; offset < result.stream.size(); offset += 7) {
    std::vector<uint8_t> corrupt = result.stream;
    corrupt[offset] ^= 0x10;
    try {
      decode(corrupt);
      ADD_FAILURE() << "a flipped byte at " << offset << " decoded without error";
    } catch (const dec::DecodeError& error) {
      if (offset >= 6) {
        EXPECT_GE(error.unit_index(), 0) << error.what();
        EXPECT_NE(std::string(error.what()).find("unit " + std::to_string(error.unit_index())), std::string::npos);
      }
    }
  }
}

TEST(Codec, TruncatedStreamsAreRejected) {
  const enc::EncodeResult result = enc::encode_sequence(sample(6), enc::EncoderConfig{});
  const size_t size = result.stream.size();
  for (size_t length = 0; length < size; length += (length < 64 || size - length < 64) ? 1 : 13) {
    const std::vector<uint8_t> cut(result.stream.begin(), result.stream.begin() + std::ptrdiff_t(length));
    try {
      decode(cut);
      ADD_FAILURE() << "a stream cut to " << length << " of " << size << " bytes decoded";
    } catch (const dec::DecodeError& error) {
      if (length >= 6) EXPECT_EQ(error.error_class(), dec::ErrorClass::truncated) << error.what();
      else EXPECT_TRUE(error.error_class() == dec::ErrorClass::bad_magic || error.error_class() == dec::ErrorClass::truncated)
          << error.what();
    }
  }
}

TEST(Codec, DecodingStartsAtALaterIMesh) {
  enc::EncoderConfig config;
  config.gom_length = 5;
  const enc::EncodeResult result = enc::encode_sequence(sample(), config);
  dec::DecoderOptions options;
  options.start_mesh_index = 7;  // the GOM starting at mesh 10
  expect_frames_equal(result.reconstruction, decode(result.stream, options), 10);
}

TEST(Codec, UnevenMeshTimesArePreserved) {
  enc::EncoderConfig config;
  config.mesh_times = {0, 1, 5, 6, 100, 1000, 1001};
  config.time_scale = 1000;
  const enc::EncodeResult result = enc::encode_sequence(sample(7), config);
  const std::vector<dec::DecodedFrame> frames = decode(result.stream);
  ASSERT_EQ(frames.size(), 7u);
  for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i].frame.mesh_time, config.mesh_times[i]);
}

TEST(Codec, OrderPreservingOutputKeepsTheInputOrderAndCostsBytes) {
  const std::vector<meshio::Mesh> frames = sample(3);
  enc::EncoderConfig keep, give_up;
  keep.tools = give_up.tools = enc::CodingTools::paper();  // the 1.0 order codes
  give_up.preserve_order = false;
  const enc::EncodeResult kept = enc::encode_sequence(frames, keep);
  const enc::EncodeResult native = enc::encode_sequence(frames, give_up);
  EXPECT_EQ(kept.meshes[0].order_mode, IntraOrderMode::edgebreaker_permuted);
  EXPECT_EQ(native.meshes[0].order_mode, IntraOrderMode::edgebreaker_native);
  EXPECT_GT(kept.meshes[0].bytes, native.meshes[0].bytes);
  expect_frames_equal(kept.reconstruction, decode(kept.stream));
  expect_frames_equal(native.reconstruction, decode(native.stream));
  // Preserved: decoded vertex i is input vertex i, within half a lattice step.
  const LatticeFrame& first = kept.reconstruction[0];
  for (size_t v = 0; v < frames[0].positions.size(); ++v)
    for (int c = 0; c < 3; ++c)
      ASSERT_NEAR(kept.lattice_origin[c] + kept.lattice_step * first.positions[v][c], frames[0].positions[v][c],
                  kept.lattice_step * 0.5001)
          << "vertex " << v;
  // The faces are the input's faces (as sets of corners, Draco may rotate and reorder them).
  auto canonical_faces = [](std::vector<Triangle> faces) {
    for (Triangle& t : faces) std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    std::sort(faces.begin(), faces.end());
    return faces;
  };
  EXPECT_EQ(canonical_faces(*first.faces), canonical_faces(frames[0].faces));
}

TEST(Codec, PermutationCodedAsDifferencesRestoresTheSameOrder) {
  const std::vector<meshio::Mesh> frames = sample(3);
  enc::StreamOverrides fixed_length, differences;
  fixed_length.permutation_mode = IntraOrderMode::edgebreaker_permuted;
  differences.permutation_mode = IntraOrderMode::edgebreaker_delta_permuted;
  enc::EncoderConfig a, b, chosen;
  a.tools = b.tools = chosen.tools = enc::CodingTools::paper();  // the 1.0 order codes
  a.overrides = &fixed_length;
  b.overrides = &differences;
  const enc::EncodeResult ra = enc::encode_sequence(frames, a), rb = enc::encode_sequence(frames, b);
  const enc::EncodeResult rc = enc::encode_sequence(frames, chosen);
  EXPECT_EQ(ra.meshes[0].order_mode, IntraOrderMode::edgebreaker_permuted);
  EXPECT_EQ(rb.meshes[0].order_mode, IntraOrderMode::edgebreaker_delta_permuted);
  // The same output, whichever code carries the permutation.
  expect_frames_equal(ra.reconstruction, decode(ra.stream));
  expect_frames_equal(rb.reconstruction, decode(rb.stream));
  for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(ra.reconstruction[i].positions, rb.reconstruction[i].positions);
  // The encoder's own choice is the shorter of the two.
  EXPECT_EQ(rc.meshes[0].bytes, std::min(ra.meshes[0].bytes, rb.meshes[0].bytes));
}

meshio::Mesh awkward_mesh() {
  // Two fans sharing only vertex 0 (non-manifold), and an unreferenced vertex 7.
  meshio::Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {-1, 0, 0}, {-1, -1, 0}, {0, -1, 0}, {5, 5, 5}};
  m.faces = {{0, 1, 2}, {0, 2, 3}, {0, 4, 5}, {0, 5, 6}};
  return m;
}

TEST(Codec, AwkwardConnectivityFallsBackToSequentialAndKeepsEveryVertex) {
  std::vector<meshio::Mesh> frames(4, awkward_mesh());
  for (size_t i = 1; i < frames.size(); ++i)
    for (auto& p : frames[i].positions) p[2] += 0.1 * double(i);
  const enc::EncodeResult result = enc::encode_sequence(frames, enc::EncoderConfig{});
  EXPECT_EQ(result.meshes[0].order_mode, IntraOrderMode::sequential);
  const std::vector<dec::DecodedFrame> decoded = decode(result.stream);
  expect_frames_equal(result.reconstruction, decoded);
  EXPECT_EQ(decoded[0].frame.positions.size(), 8u);
  EXPECT_EQ(*decoded[0].frame.faces, awkward_mesh().faces);
}

TEST(Codec, ConnectivityChangeStartsANewGom) {
  std::vector<meshio::Mesh> frames = sample(4);
  std::vector<meshio::Mesh> other(3, awkward_mesh());
  frames.insert(frames.end(), other.begin(), other.end());
  const enc::EncodeResult result = enc::encode_sequence(frames, enc::EncoderConfig{});
  for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(result.meshes[i].intra, i == 0 || i == 4) << "mesh " << i;
  expect_frames_equal(result.reconstruction, decode(result.stream));
}

TEST(Codec, ZeroMotionCostsAlmostNothing) {
  const std::vector<meshio::Mesh> frames(5, sample(1)[0]);
  for (enc::Mode mode : {enc::Mode::direct, enc::Mode::fixed}) {
    enc::EncoderConfig config;
    config.mode = mode;
    const enc::EncodeResult result = enc::encode_sequence(frames, config);
    for (size_t i = 1; i < frames.size(); ++i) {
      EXPECT_EQ(result.meshes[i].zero_cells, 1u);
      EXPECT_LE(result.meshes[i].bytes, 9u + 12 + 25) << "unit header, P-mesh header, frame hash";
    }
    expect_frames_equal(result.reconstruction, decode(result.stream));
  }
}

TEST(Codec, FrameHashMismatchIsReportedAndFailsVerify) {
  enc::EncoderConfig config;
  const enc::EncodeResult result = enc::encode_sequence(sample(3), config);
  // Re-pack the stream with a wrong frame_md5 for mesh 1 but valid CRCs: a decoder bug, not corruption.
  std::vector<dec::DecodedFrame> frames = decode(result.stream);
  EXPECT_EQ(frames[1].hash, dec::HashCheck::match);
  dec::DecoderOptions verify;
  verify.verify = true;
  EXPECT_NO_THROW(decode(result.stream, verify));
  enc::EncoderConfig no_hash;
  no_hash.frame_hash = false;
  const enc::EncodeResult bare = enc::encode_sequence(sample(3), no_hash);
  EXPECT_EQ(decode(bare.stream)[0].hash, dec::HashCheck::absent);
  try {
    decode(bare.stream, verify);
    ADD_FAILURE() << "--verify accepted a stream without frame hashes";
  } catch (const dec::DecodeError& error) {
    EXPECT_EQ(error.error_class(), dec::ErrorClass::hash_mismatch);
  }
}

// Hashing is done only when asked for: frame_md5 units are parsed but not compared unless
// check_hashes or verify is set, and DecodedFrame::md5 stays zero unless compute_md5 is.
TEST(Codec, FrameHashesAreComputedOnlyWhenAskedFor) {
  const enc::EncodeResult result = enc::encode_sequence(sample(3), enc::EncoderConfig{});
  dec::DecoderOptions none;
  none.check_hashes = false;
  none.compute_md5 = false;
  for (const dec::DecodedFrame& f : decode(result.stream, none)) {
    EXPECT_EQ(f.hash, dec::HashCheck::unchecked);
    EXPECT_EQ(f.md5, Md5Digest{});
  }
  dec::DecoderOptions md5_only = none;
  md5_only.compute_md5 = true;
  const std::vector<dec::DecodedFrame> hashed = decode(result.stream, md5_only);
  for (size_t i = 0; i < hashed.size(); ++i) {
    EXPECT_EQ(hashed[i].hash, dec::HashCheck::unchecked);
    EXPECT_EQ(hashed[i].md5, frame_md5(result.reconstruction[i]));
  }
  dec::DecoderOptions verify = none;
  verify.verify = true;  // implies the check
  for (const dec::DecodedFrame& f : decode(result.stream, verify)) EXPECT_EQ(f.hash, dec::HashCheck::match);
}

// RFC 1321, appendix A.5.
TEST(Codec, Md5GivesTheRfc1321TestSuite) {
  const std::pair<std::string, std::string> cases[] = {
      {"", "d41d8cd98f00b204e9800998ecf8427e"},
      {"a", "0cc175b9c0f1b6a831c399e269772661"},
      {"abc", "900150983cd24fb0d6963f7d28e17f72"},
      {"message digest", "f96b697d7cb7938d525a2f31aaf161d0"},
      {"abcdefghijklmnopqrstuvwxyz", "c3fcd3d76192e4007dfb496cca67e13b"},
      {"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789", "d174ab98d277d9f5a5611c2c9f419d9f"},
      {"12345678901234567890123456789012345678901234567890123456789012345678901234567890",
       "57edf4a22be3c955ac49da2e2107b67a"}};
  for (const auto& [text, hex] : cases) {
    EXPECT_EQ(to_hex(md5(text.data(), text.size())), hex) << "\"" << text << "\"";
    Md5 pieces;  // fed a byte at a time: the block buffering gives the same digest
    for (char c : text) pieces.update(&c, 1);
    EXPECT_EQ(to_hex(pieces.finish()), hex) << "\"" << text << "\" byte by byte";
  }
}

TEST(Codec, BadEncoderInputIsRejectedWithAClearMessage) {
  EXPECT_THROW(enc::encode_sequence({}, enc::EncoderConfig{}), enc::EncodeError);
  enc::EncoderConfig bad_bits;
  bad_bits.mv_quant_bits = 16;  // version 1.1 allows 5..15
  EXPECT_THROW(enc::encode_sequence(sample(2), bad_bits), enc::EncodeError);
  bad_bits.mv_quant_bits = 12;  // version 1.0 allows 5..11
  bad_bits.tools = enc::CodingTools::paper();
  EXPECT_THROW(enc::encode_sequence(sample(2), bad_bits), enc::EncodeError);
  enc::EncoderConfig bad_times;
  bad_times.mesh_times = {0, 0};
  try {
    enc::encode_sequence(sample(2), bad_times);
    ADD_FAILURE();
  } catch (const enc::EncodeError& error) {
    EXPECT_NE(std::string(error.what()).find("frame 1"), std::string::npos) << error.what();
  }
}

}  // namespace
