// The lean P-mesh header of version 1.5 (clause 7.3.5): the encoder's tool lean-header writes it,
// the decoder derives mv_range and octree_max_depth from it, streams without the tool keep their
// version and bytes, the header shrinks, and an octree_depth_reduction above RootLog2 is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

#include "bit_reader.h"
#include "bit_writer.h"
#include "decode_frames.h"
#include "decoder.h"
#include "encoder.h"
#include "syntax.h"
#include "p_header_test_util.h"
#include "stream_test_util.h"
#include "test_sequences.h"

using namespace d3dmc;
using test::expect_reconstruction;
using test::p_headers;
using test::tools;

namespace {

std::vector<meshio::Mesh> sample(size_t n) { return test::load_frames(std::string(D3DMC_SAMPLE_DIR) + "/fox-walk", n); }

enc::EncodeResult encode(const std::vector<meshio::Mesh>& frames, const enc::CodingTools& set, double lambda = 5e-5,
                         const enc::StreamOverrides* overrides = nullptr) {
  enc::EncoderConfig config;
  config.tools = set;
  config.lambda = lambda;
  config.measure_quality = false;
  config.overrides = overrides;
  return enc::encode_sequence(frames, config);
}

TEST(LeanHeader, TheSpecsWorkedExampleHasTheBitsItPrints) {
  // Clause 7.4.5: mesh_time_delta_minus1 0, mv_quant_bits 9, mv_range_shared_flag 1,
  // mv_range_shared 300, octree_depth_reduction 0, mv_unary_cutoff 16, mv_eg_order 3.
  enc::BitWriter w;
  w.write_ue(0);
  w.write_bits(9, 4);
  w.write_bits(1, 1);
  w.write_ue(300);
  w.write_ue(0);
  w.write_bits(16, 5);
  w.write_bits(3, 4);
  EXPECT_EQ(w.position(), 33u);
  while (!w.byte_aligned()) w.write_bit(0);
  EXPECT_EQ(w.bytes(), (std::vector<uint8_t>{0xCC, 0x02, 0x5B, 0x81, 0x80}));
  // The same header in version 1.4: three mv_range and octree_max_depth 5 in u(5).
  enc::BitWriter v14;
  v14.write_ue(0);
  v14.write_bits(9, 4);
  for (int c = 0; c < 3; ++c) v14.write_ue(300);
  v14.write_bits(5, 5);
  v14.write_bits(16, 5);
  v14.write_bits(3, 4);
  EXPECT_EQ(v14.position(), 70u);
}

TEST(LeanHeader, TheToolMakesVersion15AndOffLeavesVersion14) {
  const std::vector<meshio::Mesh> frames = sample(6);
  const enc::EncodeResult lean = encode(frames, tools("all,-compact-header"));
  const enc::EncodeResult full = encode(frames, tools("all,-lean-header,-compact-header"));
  EXPECT_EQ(lean.stream[5], 5) << "version_minor with the lean header";
  EXPECT_EQ(full.stream[5], 4) << "version_minor without it";
  expect_reconstruction(lean);
  expect_reconstruction(full);
  // The planning does not see the header: both streams decode to the same frames.
  ASSERT_EQ(lean.reconstruction.size(), full.reconstruction.size());
  for (size_t i = 0; i < lean.reconstruction.size(); ++i)
    EXPECT_EQ(lean.reconstruction[i].positions, full.reconstruction[i].positions) << "frame " << i;
  // The lean header alone is no tool of version 1.1: the paper's stream stays version 1.0.
  EXPECT_EQ(encode(sample(3), tools("paper,lean-header")).stream, encode(sample(3), tools("paper")).stream);
}

TEST(LeanHeader, WithoutTheToolAVersion14ConformanceStreamIsWrittenByteForByte) {
  // AFFINE_C_1: up_to_version_1_3 tools, version_minor forced to 4, fox-walk frames 0-3.
  const std::vector<uint8_t> committed = test::conformance_stream("AFFINE_C_1");
  ASSERT_GT(committed.size(), 6u);
  enc::StreamOverrides overrides;
  overrides.min_version_minor = 4;
  enc::EncoderConfig config;
  config.tools = enc::CodingTools::up_to_version_1_3();
  config.overrides = &overrides;
  config.measure_quality = false;
  config.threads = 1;
  config.intra_switch = false;
  config.quant_distortion_weight = 1;  // as the suite's streams are written
  EXPECT_FALSE(config.tools.lean_header);
  EXPECT_EQ(enc::encode_sequence(sample(4), config).stream, committed);
  config.tools.lean_header = true;
  const enc::EncodeResult lean = enc::encode_sequence(sample(4), config);
  EXPECT_EQ(lean.stream[5], 5);
  EXPECT_LT(lean.stream.size(), committed.size());
  expect_reconstruction(lean);
}

TEST(LeanHeader, TheHeaderCodesOneRangeWhereTheThreeAreEqualAndIsSmaller) {
  const std::vector<meshio::Mesh> frames = sample(8);
  for (double lambda : {5e-5, 3e-4}) {
    SCOPED_TRACE("lambda " + std::to_string(lambda));
    const enc::EncodeResult lean = encode(frames, tools("all,-compact-header"), lambda);
    const enc::EncodeResult full = encode(frames, tools("all,-lean-header,-compact-header"), lambda);
    const auto lean_headers = p_headers(lean.stream), full_headers = p_headers(full.stream);
    ASSERT_EQ(lean_headers.size(), frames.size() - 1);
    ASSERT_EQ(full_headers.size(), frames.size() - 1);
    double lean_bits = 0, full_bits = 0;
    for (size_t m = 0; m < lean_headers.size(); ++m) {
      const auto& l = lean_headers[m];
      const auto& f = full_headers[m];
      // The uniform step makes the three ranges equal on the walk (every component moves).
      ASSERT_EQ(l.count("mv_range_shared_flag"), 1u) << "P-mesh " << m + 1;
      EXPECT_EQ(l.at("mv_range_shared_flag"), 1) << "P-mesh " << m + 1;
      EXPECT_EQ(l.count("mv_range[0]"), 0u);
      EXPECT_EQ(l.at("mv_range_shared"), f.at("mv_range[0]"));
      EXPECT_EQ(f.at("mv_range[1]"), f.at("mv_range[0]"));
      EXPECT_EQ(f.at("mv_range[2]"), f.at("mv_range[0]"));
      EXPECT_EQ(l.at("octree_depth_reduction"), 0) << "the encoder splits down to RootLog2";
      EXPECT_EQ(l.count("octree_max_depth"), 0u);
      EXPECT_EQ(f.count("mv_range_shared_flag"), 0u);
      lean_bits += lean.meshes[m + 1].bits_header;
      full_bits += full.meshes[m + 1].bits_header;
    }
    // The statistics count the header: two ue(v) ranges and four bits less, less a flag, per
    // P-mesh, in whole bytes after the alignment.
    EXPECT_LE(lean_bits, full_bits - 16.0 * double(lean_headers.size()));
    EXPECT_LT(lean.stream.size(), full.stream.size());
  }
}

TEST(LeanHeader, UnequalRangesAreCodedPerComponent) {
  const std::vector<meshio::Mesh> frames = sample(6);
  const enc::EncodeResult result = encode(frames, tools("all,-uniform-step,-compact-header"));
  EXPECT_EQ(result.stream[5], 5);
  expect_reconstruction(result);
  int per_component = 0;
  for (const auto& h : p_headers(result.stream)) {
    if (h.at("mv_range_shared_flag") == 0) {
      ++per_component;
      EXPECT_FALSE(h.at("mv_range[0]") == h.at("mv_range[1]") && h.at("mv_range[1]") == h.at("mv_range[2]"))
          << "three equal ranges coded per component";
    } else {
      EXPECT_EQ(h.count("mv_range[0]"), 0u);
    }
  }
  EXPECT_GT(per_component, 0) << "each component of the walk has its own range without the uniform step";
}

TEST(LeanHeader, ForcedRangesPerComponentAndDepthReductionsRoundTrip) {
  const std::vector<meshio::Mesh> frames = sample(7);
  enc::StreamOverrides overrides;
  overrides.per_component_range = [](uint32_t mesh) { return mesh % 2 == 1; };
  overrides.depth_reduction = [](uint32_t mesh) { return mesh % 3 == 1 ? 13 : mesh % 3 == 2 ? 24 : 0; };
  // Without spatial prediction, whose predicted root cell can stand for a whole octree, the RD
  // search splits this walk to depth 6: a limit of RootLog2 - 13 = 4 binds.
  const enc::EncodeResult result = encode(frames, tools("all,-spatial,-compact-header"), 1e-5, &overrides);
  EXPECT_EQ(result.stream[5], 5);
  expect_reconstruction(result);
  // Per P-mesh: the deepest leaf and RootLog2 (a leaf's depth plus its log2 size), from the
  // decoder's leaves.
  std::map<uint32_t, int> deepest, root_log2;
  const dec::OctreeLeafSink leaves = [&](const dec::OctreeLeaf& leaf) {
    deepest[leaf.mesh_index] = std::max(deepest.count(leaf.mesh_index) ? deepest[leaf.mesh_index] : 0, leaf.depth);
    root_log2[leaf.mesh_index] = leaf.depth + leaf.log2_size;
  };
  dec::DecoderOptions options;
  options.octree_leaves = &leaves;
  test::decode(result.stream, options);
  const auto headers = p_headers(result.stream);
  ASSERT_EQ(headers.size(), frames.size() - 1);
  std::set<int64_t> reductions;
  int deepest_at_limit = 0;
  for (size_t m = 0; m < headers.size(); ++m) {
    const uint32_t mesh = uint32_t(m + 1);
    SCOPED_TRACE("P-mesh " + std::to_string(mesh));
    ASSERT_EQ(root_log2.count(mesh), 1u);
    const int64_t reduction = headers[m].at("octree_depth_reduction");
    reductions.insert(reduction);
    EXPECT_EQ(headers[m].at("mv_range_shared_flag"), mesh % 2 == 1 ? 0 : 1);
    const int64_t expected = mesh % 3 == 1 ? 13 : mesh % 3 == 2 ? root_log2[mesh] : 0;
    EXPECT_EQ(reduction, expected);
    // No leaf below the derived octree_max_depth.
    EXPECT_LE(deepest[mesh], root_log2[mesh] - reduction);
    deepest_at_limit += mesh % 3 == 1 && deepest[mesh] == root_log2[mesh] - reduction;
  }
  EXPECT_GT(deepest_at_limit, 0) << "some reduced octree is split down to its limit";
  EXPECT_EQ(reductions.size(), 3u);
}

// The stream with its first P-mesh's octree_depth_reduction set to `reduction`, for a stream
// whose P-mesh headers carry no temporal, mesh lattice or spatial elements.
std::vector<uint8_t> with_reduction(const std::vector<uint8_t>& s, uint64_t reduction) {
  std::vector<test::Unit> units = test::split_units(s);
  size_t p = 0;
  while (units[p].type != int(UnitType::p_mesh)) ++p;
  const std::vector<uint8_t>& old = units[p].payload;
  dec::BitReader r(old.data(), old.size());
  enc::BitWriter w;
  w.write_ue(r.read_ue());             // mesh_time_delta_minus1
  w.write_bits(r.read_bits(4), 4);     // mv_quant_bits
  const uint64_t shared = r.read_bits(1);
  w.write_bits(shared, 1);
  for (int c = 0; c < (shared ? 1 : 3); ++c) w.write_ue(r.read_ue());
  r.read_ue();
  w.write_ue(reduction);
  w.write_bits(r.read_bits(9), 9);     // mv_unary_cutoff, mv_eg_order
  while (!w.byte_aligned()) w.write_bit(0);
  std::vector<uint8_t> payload = w.bytes();
  payload.insert(payload.end(), old.begin() + std::ptrdiff_t((r.position() + 7) / 8), old.end());
  units[p].payload = std::move(payload);
  return test::join_units(s, units);
}

TEST(LeanHeader, AReductionAboveRootLog2IsOutOfRange) {
  enc::EncoderConfig config;
  config.tools = tools("paper,order-map,uniform-step,lean-header");
  config.position_bits = 12;
  config.measure_quality = false;
  const enc::EncodeResult result = enc::encode_sequence(sample(3), config);
  ASSERT_EQ(result.stream[5], 5);
  ASSERT_FALSE(result.meshes[1].intra);
  // RootLog2 of the first P-mesh: of the I-mesh's positions.
  int64_t extent = 0;
  for (int c = 0; c < 3; ++c) {
    int32_t lo = INT32_MAX, hi = INT32_MIN;
    for (const LatticePoint& p : result.reconstruction[0].positions) {
      lo = std::min(lo, p[c]);
      hi = std::max(hi, p[c]);
    }
    extent = std::max<int64_t>(extent, hi - lo);
  }
  int root_log2 = 0;
  while ((int64_t{1} << root_log2) <= extent) ++root_log2;
  ASSERT_GT(root_log2, 2);
  EXPECT_EQ(with_reduction(result.stream, 0), result.stream) << "the edit keeps an unchanged header";
  // RootLog2 itself is allowed (octree_max_depth 0; the data no longer match, so only the header is
  // checked here: the failure, if any, is not the reduction's).
  try {
    test::decode(with_reduction(result.stream, uint64_t(root_log2)));
  } catch (const dec::DecodeError& e) {
    EXPECT_EQ(std::string(e.what()).find("octree_depth_reduction"), std::string::npos) << e.what();
  }
  try {
    test::decode(with_reduction(result.stream, uint64_t(root_log2 + 1)));
    ADD_FAILURE() << "a reduction of RootLog2 + 1 decodes";
  } catch (const dec::DecodeError& e) {
    EXPECT_EQ(e.error_class(), dec::ErrorClass::out_of_range) << e.what();
    EXPECT_NE(std::string(e.what()).find("octree_depth_reduction = " + std::to_string(root_log2 + 1) +
                                         " is outside [0, " + std::to_string(root_log2) + "]"),
              std::string::npos)
        << e.what();
  }
  // Above the static range (24) the element itself is refused as it is read.
  try {
    test::decode(with_reduction(result.stream, 25));
    ADD_FAILURE() << "a reduction of 25 decodes";
  } catch (const dec::DecodeError& e) {
    EXPECT_EQ(e.error_class(), dec::ErrorClass::out_of_range) << e.what();
  }
}

}  // namespace
