// The coding tools of version 1.1: every tool set decodes to the encoder's reconstruction on
// every sequence, the paper configuration is a version 1.0 stream, the encoder's mirror of the
// prediction order equals the decoder's, and each tool pays for itself on the sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "decode_frames.h"
#include "decoder.h"
#include "encoder.h"
#include "neighbourhood.h"
#include "prediction_topology.h"
#include "rd_curve.h"
#include "test_sequences.h"

using namespace d3dmc;

namespace {


enc::CodingTools tools(const std::string& text) {
  enc::CodingTools t;
  std::string error;
  EXPECT_TRUE(enc::parse_tools(text, &t, &error)) << error;
  return t;
}

class ToolsOnEverySequence : public testing::TestWithParam<test::NamedSequence> {};

TEST_P(ToolsOnEverySequence, EveryToolSetDecodesToTheReconstruction) {
  const std::vector<meshio::Mesh> frames = test::load_frames(GetParam().folder, 6);
  for (const char* set : {"paper", "spatial", "temporal", "all"})
    for (double lambda : {0.0, 3e-6, 3e-4}) {
      enc::EncoderConfig config;
      config.tools = tools(set);
      config.lambda = lambda;
      config.measure_quality = false;
      SCOPED_TRACE(std::string(set) + " lambda " + std::to_string(lambda));
      const enc::EncodeResult result = enc::encode_sequence(frames, config);
      const std::vector<dec::DecodedFrame> decoded = test::decode(result.stream, test::verifying());
      ASSERT_EQ(decoded.size(), result.reconstruction.size());
      for (size_t i = 0; i < decoded.size(); ++i)
        ASSERT_EQ(decoded[i].frame.positions, result.reconstruction[i].positions) << "frame " << i;
    }
}

TEST_P(ToolsOnEverySequence, EncoderAndDecoderDeriveTheSamePredictionOrder) {
  const std::vector<meshio::Mesh> frames = test::load_frames(GetParam().folder, 1);
  const uint32_t count = uint32_t(frames[0].positions.size());
  const enc::Neighbourhood e = enc::build_neighbourhood(count, frames[0].faces);
  const dec::PredictionTopology d = dec::build_prediction_topology(count, frames[0].faces);
  EXPECT_EQ(e.first, d.first);
  EXPECT_EQ(e.neighbours, d.neighbours);
  ASSERT_EQ(e.order, d.order);
  ASSERT_EQ(e.order.size(), count);
  for (uint32_t i = 0; i < count; ++i) ASSERT_EQ(e.rank[e.order[i]], i);
  // The decoder's records by rank: the same neighbours, in the same (vertex index) order.
  ASSERT_EQ(d.rank, e.rank);
  ASSERT_EQ(d.ranked_first.size(), size_t(count) + 1);
  for (uint32_t i = 0; i < count; ++i) {
    const uint32_t v = d.order[i];
    std::vector<uint32_t> by_rank;
    for (uint32_t k = d.ranked_first[i]; k < d.ranked_first[i + 1]; ++k) by_rank.push_back(d.order[d.ranked_neighbours[k]]);
    ASSERT_EQ(by_rank, std::vector<uint32_t>(d.neighbours.begin() + d.first[v], d.neighbours.begin() + d.first[v + 1]))
        << "vertex " << v;
  }
}

INSTANTIATE_TEST_SUITE_P(Tools, ToolsOnEverySequence, testing::ValuesIn(test::test_sequences()),
                         [](const testing::TestParamInfo<test::NamedSequence>& info) { return info.param.name; });

std::vector<meshio::Mesh> sample(size_t n) { return test::load_frames(std::string(D3DMC_SAMPLE_DIR) + "/fox-walk", n); }

TEST(Tools, ThePaperConfigurationIsAVersion10Stream) {
  enc::EncoderConfig config;
  config.measure_quality = false;
  config.tools = enc::CodingTools::paper();
  EXPECT_EQ(enc::encode_sequence(sample(3), config).stream[5], 0);
  config.tools.lean_header = true;
  EXPECT_EQ(enc::encode_sequence(sample(3), config).stream[5], 0) << "the lean header alone leaves version 1.0";
  config.tools.lean_header = false;
  config.tools.compact_header = true;
  EXPECT_EQ(enc::encode_sequence(sample(3), config).stream[5], 0) << "the compact header alone leaves version 1.0";
  config.tools.compact_header = false;
  config.tools.affine_key_geometry = true;
  EXPECT_EQ(enc::encode_sequence(sample(3), config).stream[5], 0) << "the affine key geometry alone leaves version 1.0";
  config.tools = enc::CodingTools::all();
  EXPECT_EQ(enc::encode_sequence(sample(3), config).stream[5], 7) << "the affine key geometry is version 1.7";
  config.tools.affine_key_geometry = false;
  EXPECT_EQ(enc::encode_sequence(sample(3), config).stream[5], 6) << "the compact header is version 1.6";
  config.tools = enc::CodingTools::up_to_version_1_6();
  EXPECT_EQ(enc::encode_sequence(sample(3), config).stream[5], 6) << "the tools of version 1.6";
  config.tools = enc::CodingTools::all();
  config.tools.compact_header = false;
  EXPECT_EQ(enc::encode_sequence(sample(3), config).stream[5], 5)
      << "the lean header is version 1.5 (the key geometry needs the compact header)";
  config.tools = enc::CodingTools::up_to_version_1_5();
  EXPECT_EQ(enc::encode_sequence(sample(3), config).stream[5], 5) << "the tools of version 1.5";
  config.tools = enc::CodingTools::all();
  config.tools.compact_header = config.tools.lean_header = false;
  EXPECT_EQ(enc::encode_sequence(sample(3), config).stream[5], 4) << "affine prediction is version 1.4";
  config.tools = enc::CodingTools::up_to_version_1_4();
  EXPECT_EQ(enc::encode_sequence(sample(3), config).stream[5], 4) << "the tools of version 1.4";
  config.tools = enc::CodingTools::all();
  config.tools.lean_header = config.tools.compact_header = false;
  config.tools.affine_prediction = false;
  EXPECT_EQ(enc::encode_sequence(sample(3), config).stream[5], 3) << "the residual tools are version 1.3";
  config.tools.residual_context = config.tools.residual_prediction = false;
  EXPECT_EQ(enc::encode_sequence(sample(3), config).stream[5], 1);
}

TEST(Tools, ToolListsParseAndBadOnesAreNamed) {
  EXPECT_EQ(tools("all"), enc::CodingTools::all());
  EXPECT_EQ(tools("paper"), enc::CodingTools::paper());
  enc::CodingTools t = tools("all,-temporal");
  EXPECT_TRUE(t.spatial_prediction);
  EXPECT_FALSE(t.temporal_prediction);
  EXPECT_TRUE(t.order_map);
  EXPECT_TRUE(t.intra_shift);
  EXPECT_EQ(enc::tools_text(t), "spatial,order-map,intra-shift,lattice,residual-contexts,affine-prediction,uniform-step,"
                                "lean-header,compact-header,affine-key");
  // The lean header: in all, not in the tools of version 1.4, and alone no version 1.1 tool.
  EXPECT_TRUE(tools("all").lean_header);
  EXPECT_FALSE(enc::CodingTools::up_to_version_1_4().lean_header);
  EXPECT_FALSE(tools("all,-lean-header").lean_header);
  EXPECT_FALSE(tools("paper,lean-header").any());
  EXPECT_EQ(enc::tools_text(tools("paper,spatial,lean-header")), "spatial,lean-header");
  // The compact header likewise: in all, not in the tools of version 1.5.
  EXPECT_TRUE(tools("all").compact_header);
  EXPECT_FALSE(enc::CodingTools::up_to_version_1_5().compact_header);
  EXPECT_TRUE(enc::CodingTools::up_to_version_1_5().lean_header);
  EXPECT_FALSE(enc::CodingTools::up_to_version_1_4().compact_header);
  EXPECT_FALSE(tools("all,-compact-header").compact_header);
  EXPECT_FALSE(tools("paper,compact-header").any());
  // Residual prediction no longer pays: not in all, and still there by name.
  EXPECT_FALSE(tools("all").residual_prediction);
  EXPECT_TRUE(tools("all,residual-prediction").residual_prediction);
  // The encoder-only uniform step needs no stream version beyond the paper's.
  EXPECT_TRUE(tools("paper,uniform-step").uniform_step);
  EXPECT_FALSE(tools("paper,uniform-step").any());
  EXPECT_FALSE(tools("all,-uniform-step").uniform_step);
  std::string error;
  EXPECT_FALSE(enc::parse_tools("spatial,bogus", &t, &error));
  EXPECT_NE(error.find("bogus"), std::string::npos);
  EXPECT_FALSE(enc::parse_tools("spatial,all", &t, &error));
  EXPECT_FALSE(enc::parse_tools("", &t, &error));
}

// The mv_range values of each P-mesh header, from the encoder's trace.
std::vector<std::vector<int64_t>> traced_mv_ranges(const std::vector<meshio::Mesh>& frames, const enc::CodingTools& set) {
  std::ostringstream trace;
  enc::EncoderConfig config;
  config.tools = set;
  config.lambda = 5e-5;
  config.measure_quality = false;
  config.trace = &trace;
  enc::encode_sequence(frames, config);
  std::vector<std::vector<int64_t>> meshes;
  std::istringstream lines(trace.str());
  for (std::string line; std::getline(lines, line);) {
    const bool shared = line.find(" mv_range_shared ") != std::string::npos;  // version 1.5: one for the three
    if (line.find(" mv_range[") == std::string::npos && !shared) continue;
    if (line.find("mv_range[0]") != std::string::npos || shared) meshes.emplace_back();
    meshes.back().resize(meshes.back().size() + (shared ? 3 : 1), std::stoll(line.substr(line.rfind(':') + 1)));
  }
  return meshes;
}

TEST(Tools, TheUniformStepGivesTheThreeComponentsOneRange) {
  const std::vector<meshio::Mesh> frames = sample(6);
  // Without the compact header, whose ranges after the first P-mesh are differences.
  const auto uniform = traced_mv_ranges(frames, tools("all,-compact-header"));
  const auto own = traced_mv_ranges(frames, tools("all,-uniform-step,-compact-header"));
  ASSERT_EQ(uniform.size(), frames.size() - 1);
  ASSERT_EQ(own.size(), frames.size() - 1);
  int unequal = 0;
  for (size_t m = 0; m < uniform.size(); ++m) {
    ASSERT_EQ(uniform[m].size(), 3u);
    const int64_t widest = *std::max_element(uniform[m].begin(), uniform[m].end());
    for (int64_t r : uniform[m]) EXPECT_TRUE(r == widest || r == 0) << "P-mesh " << m + 1 << ": " << r << " of " << widest;
    unequal += own[m][0] != own[m][1] || own[m][1] != own[m][2];
  }
  EXPECT_GT(unequal, 0) << "the sample's walk moves each component by its own range";
}

using test::RdPoint;  // bits: the whole stream's
using test::rate_at;
using test::within;

std::vector<RdPoint> curve(const std::vector<meshio::Mesh>& frames, const enc::CodingTools& set) {
  std::vector<RdPoint> points;
  for (double lambda = 2e-6; lambda < 1e-3; lambda *= 2.5) {
    enc::EncoderConfig config;
    config.tools = set;
    config.lambda = lambda;
    config.frame_hash = false;
    // Each tool measured with each quantization chosen with D counted once: the weight of a
    // mesh's persisting error moves the sample's curves by more than a header tool's few bits.
    config.quant_distortion_weight = 1;
    const enc::EncodeResult r = enc::encode_sequence(frames, config);
    points.push_back({8.0 * double(r.stream.size()), r.quality.mean_distance});
  }
  return points;
}


TEST(Tools, EachToolPaysForItselfOnTheSample) {
  const std::vector<meshio::Mesh> frames = sample(12);
  const std::vector<RdPoint> paper = curve(frames, enc::CodingTools::paper());
  const std::vector<RdPoint> all = curve(frames, enc::CodingTools::all());
  int compared = 0;
  double log_ratio = 0;
  for (const RdPoint& p : paper) {
    if (!within(all, p.error)) continue;  // outside the other curve's range
    const double r = rate_at(all, p.error);
    ++compared;
    log_ratio += std::log(r / p.bits);
    EXPECT_LE(r, p.bits * 1.02) << "all tools need more rate than the paper's configuration at d_m " << p.error;
  }
  ASSERT_GE(compared, 3);
  // On average over the shared range, all tools save at least 5 % of the paper's rate.
  EXPECT_LT(std::exp(log_ratio / compared), 0.95);
  for (const enc::ToolInfo& t : enc::coding_tool_table()) {
    if (!t.in_all) continue;  // left out of all because it does not
    enc::CodingTools without = enc::CodingTools::all();
    without.*t.flag = false;
    const std::vector<RdPoint> partial = curve(frames, without);
    double sum = 0;
    int n = 0;
    for (const RdPoint& p : partial) {
      if (!within(all, p.error)) continue;
      const double r = rate_at(all, p.error);
      sum += std::log(r / p.bits);
      ++n;
    }
    ASSERT_GE(n, 3) << t.name;
    if (t.for_speed)
      EXPECT_LT(std::exp(sum / n), 1.01) << "switching " << t.name << " on (for decoding speed) costs over 1 % rate";
    else
      EXPECT_LT(std::exp(sum / n), 1.0) << "switching " << t.name << " on does not lower the rate";
  }
}

}  // namespace
