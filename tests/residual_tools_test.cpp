// The residual tools of version 1.3: the context classes of clause 9.3.2 as the spec's example
// gives them, and residual prediction decoded to the encoder's reconstruction at every weight.
#include <gtest/gtest.h>

#include <regex>
#include <sstream>

#include "contexts.h"
#include "decode_frames.h"
#include "encoder.h"
#include "test_sequences.h"

using namespace d3dmc;

namespace {

std::vector<meshio::Mesh> sample(size_t n) { return test::load_frames(std::string(D3DMC_SAMPLE_DIR) + "/fox-walk", n); }

TEST(ResidualContexts, ClassesFollowTheMeanMagnitudeOfTheNeighbours) {
  EXPECT_EQ(residual_context_class(0, 0), 0) << "no neighbour with a residual";
  EXPECT_EQ(residual_context_class(2, 5), 3) << "the example of clause 9.3.2: mean 2.5";
  EXPECT_EQ(residual_context_class(2, 1), 1);
  EXPECT_EQ(residual_context_class(2, 2), 2) << "mean 1 is not below 1";
  EXPECT_EQ(residual_context_class(2, 4), 2);
  EXPECT_EQ(residual_context_class(1, 5), 3);
  EXPECT_EQ(residual_context_class(1, 6), 4) << "mean 6 is not below 6";
  // The classes lie in context rows of their own, after those of version 1.2.
  EXPECT_EQ(residual_prefix_context(0, 1), kCtxResidualPrefix + kMvPrefixContextsPerComponent);
  EXPECT_EQ(residual_prefix_context(1, 0), 107);
  EXPECT_EQ(residual_prefix_context(4, 2) + kMvPrefixContextsPerComponent, kContextCount);
  // Every count and magnitude sum a vertex can have against 9.3.2's thresholds on the mean, and
  // the classes' prefixes in consecutive rows of 3 components.
  for (int64_t n = 0; n <= 64; ++n)
    for (int64_t sum = 0; sum <= 8 * 64 + 9; ++sum) {
      const int expected = n == 0 ? 0 : 2 * sum < 2 * n ? 1 : 2 * sum < 5 * n ? 2 : sum < 6 * n ? 3 : 4;
      ASSERT_EQ(residual_context_class(n, sum), expected) << n << " neighbours, sum " << sum;
    }
  for (int k = 0; k < kResidualContextClasses; ++k)
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(residual_prefix_context(k, c), kCtxResidualPrefix + (3 * k + c) * kMvPrefixContextsPerComponent);
}

TEST(ResidualPrediction, EveryWeightDecodesToTheReconstruction) {
  const std::vector<meshio::Mesh> frames = sample(5);
  std::vector<std::vector<uint8_t>> streams;
  for (int weight = 0; weight < 4; ++weight) {
    enc::StreamOverrides overrides;
    overrides.residual_weight = [weight](uint32_t) { return weight; };
    enc::EncoderConfig config;
    config.tools = enc::CodingTools::paper();
    config.tools.spatial_prediction = config.tools.residual_prediction = config.tools.residual_context = true;
    config.overrides = &overrides;
    config.lambda = 5e-6;
    config.measure_quality = false;
    const enc::EncodeResult result = enc::encode_sequence(frames, config);
    EXPECT_EQ(result.stream[5], 3) << "version_minor";
    const std::vector<dec::DecodedFrame> decoded = test::decode(result.stream, test::verifying());
    ASSERT_EQ(decoded.size(), frames.size());
    for (size_t i = 0; i < decoded.size(); ++i)
      ASSERT_EQ(decoded[i].frame.positions, result.reconstruction[i].positions) << "weight " << weight << " frame " << i;
    streams.push_back(result.stream);
  }
  for (int weight = 1; weight < 4; ++weight) EXPECT_NE(streams[size_t(weight)], streams[0]) << "weight " << weight;
}

TEST(ResidualTools, WithoutSpatialPredictionTheStreamStaysVersion11) {
  enc::EncoderConfig config = {};
  config.tools = enc::CodingTools::all();
  config.tools.spatial_prediction = false;
  config.tools.lean_header = false;
  config.tools.compact_header = false;
  config.measure_quality = false;
  EXPECT_EQ(enc::encode_sequence(sample(3), config).stream[5], 1) << "the residual tools code nothing without it";
  // With the lean header the stream is version 1.5, and still enables no residual tool.
  config.tools.lean_header = true;
  ASSERT_FALSE(config.tools.compact_header);
  const std::vector<uint8_t> lean = enc::encode_sequence(sample(3), config).stream;
  EXPECT_EQ(lean[5], 5);
  std::ostringstream trace;
  dec::DecoderOptions options;
  options.trace = &trace;
  dec::decode_stream(lean.data(), lean.size(), options, [](const dec::DecodedFrame&) {});
  EXPECT_TRUE(std::regex_search(trace.str(), std::regex(R"(residual_context_enabled_flag +u\(1\) +: 0\n)")));
  EXPECT_TRUE(std::regex_search(trace.str(), std::regex(R"(residual_prediction_enabled_flag +u\(1\) +: 0\n)")));
  EXPECT_NE(trace.str().find("mv_range_shared_flag"), std::string::npos);
  EXPECT_EQ(trace.str().find("residual_unary_cutoff"), std::string::npos);
}

}  // namespace
