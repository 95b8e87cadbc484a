// The encoder's automatic lattice resolution (EncoderConfig::position_bits = 0): chosen from
// lambda, written in the sequence header, decoded as any other.
#include <gtest/gtest.h>

#include "decoder.h"
#include "encoder.h"
#include "test_sequences.h"

using namespace d3dmc;

namespace {

TEST(LatticeChoice, FollowsLambda) {
  enc::EncoderConfig config;
  config.tools = enc::CodingTools::paper();
  config.position_bits = 12;
  EXPECT_EQ(enc::position_bits_for(config), 12);
  config.position_bits = 0;
  config.lambda = 2e-5;
  EXPECT_EQ(enc::position_bits_for(config), 15);
  config.lambda = 1e-2;
  EXPECT_EQ(enc::position_bits_for(config), 8);
  int previous = kMaxPositionBits;
  for (double lambda = 1e-9; lambda < 1; lambda *= 2) {
    config.lambda = lambda;
    const int bits = enc::position_bits_for(config);
    EXPECT_LE(bits, previous) << "lambda " << lambda;
    EXPECT_GE(bits, 6);
    EXPECT_LE(bits, 20);
    previous = bits;
  }
  // With the I-mesh on a coarser lattice where that pays, one bit finer.
  config.tools.intra_shift = true;
  config.lambda = 2e-5;
  EXPECT_EQ(enc::position_bits_for(config), 16);
  config.mode = enc::Mode::fixed;
  EXPECT_EQ(enc::position_bits_for(config), 14);
}

TEST(LatticeChoice, TheChosenResolutionIsTheStreams) {
  const std::vector<meshio::Mesh> frames = test::load_frames(std::string(D3DMC_SAMPLE_DIR) + "/fox-walk", 3);
  enc::EncoderConfig config;
  config.tools = enc::CodingTools::paper();  // the lattice alone decides the I-mesh's size
  config.position_bits = 0;
  config.lambda = 2e-3;
  config.threads = 1;
  const enc::EncodeResult coarse = enc::encode_sequence(frames, config);
  EXPECT_EQ(coarse.position_bits, 10);
  dec::DecoderOptions options;
  size_t i = 0;
  const dec::SequenceHeader header =
      dec::decode_stream(coarse.stream.data(), coarse.stream.size(), options, [&](const dec::DecodedFrame& f) {
        EXPECT_EQ(f.frame.positions, coarse.reconstruction[i].positions);
        ++i;
      });
  EXPECT_EQ(header.position_bits, 10);
  EXPECT_EQ(i, frames.size());
  // A coarser lattice, a smaller I-mesh.
  config.position_bits = 14;
  const enc::EncodeResult fine = enc::encode_sequence(frames, config);
  EXPECT_LT(coarse.meshes[0].bytes, fine.meshes[0].bytes);
}

}  // namespace
