// The compact P-mesh header of version 1.6 (clauses 7.3.5, 8.4.1): after the first P-mesh of a GOM
// a header may inherit the previous P-mesh's quantization and binarizations (p_header_inherit_flag)
// and codes its motion ranges as differences from the previous ones; the state is emptied at every
// I-mesh, streams without the tool keep version 1.5, the header shrinks, and a difference that
// leaves [ 0, LatticeMax ] is refused.
#include <gtest/gtest.h>

#include <map>
#include <sstream>

#include "bit_reader.h"
#include "bit_writer.h"
#include "decode_frames.h"
#include "decoder.h"
#include "encoder.h"
#include "p_header_test_util.h"
#include "stream_test_util.h"
#include "syntax.h"
#include "test_sequences.h"

using namespace d3dmc;
using test::expect_reconstruction;
using test::p_headers;
using test::tools;

namespace {

std::vector<meshio::Mesh> sample(size_t n) { return test::load_frames(std::string(D3DMC_SAMPLE_DIR) + "/fox-walk", n); }

enc::EncodeResult encode(const std::vector<meshio::Mesh>& frames, const enc::CodingTools& set, double lambda = 5e-5,
                         const enc::StreamOverrides* overrides = nullptr, uint32_t gom_length = 0) {
  enc::EncoderConfig config;
  config.tools = set;
  config.lambda = lambda;
  config.measure_quality = false;
  config.overrides = overrides;
  config.gom_length = gom_length;
  return enc::encode_sequence(frames, config);
}

const char* const kInherited[] = {"mv_quant_bits", "octree_depth_reduction", "mv_unary_cutoff", "mv_eg_order",
                                  "residual_unary_cutoff", "residual_eg_order"};

TEST(CompactHeader, TheSpecsWorkedExampleHasTheBitsItPrints) {
  // Clause 7.4.5: mesh_time_delta_minus1 0, p_header_inherit_flag 1, mv_range_shared_flag 1,
  // mv_range_shared_delta -4.
  enc::BitWriter w;
  w.write_ue(0);
  w.write_bits(1, 1);
  w.write_bits(1, 1);
  w.write_se(-4);
  EXPECT_EQ(w.position(), 10u);
  while (!w.byte_aligned()) w.write_bit(0);
  EXPECT_EQ(w.bytes(), (std::vector<uint8_t>{0xE2, 0x40}));
  dec::BitReader r(w.bytes().data(), w.bytes().size());
  r.read_bits(3);
  EXPECT_EQ(r.read_se(), -4);
}

TEST(CompactHeader, TheToolMakesVersion16AndOffLeavesVersion15) {
  const std::vector<meshio::Mesh> frames = sample(6);
  // Without the affine key geometry of version 1.7, which builds on the compact header.
  const enc::EncodeResult compact = encode(frames, tools("all,-affine-key"));
  const enc::EncodeResult lean = encode(frames, tools("all,-compact-header"));
  EXPECT_EQ(compact.stream[5], 6) << "version_minor with the compact header";
  EXPECT_EQ(lean.stream[5], 5) << "version_minor without it";
  EXPECT_EQ(encode(sample(3), tools("all")).stream[5], encode(sample(3), enc::CodingTools::all()).stream[5]);
  EXPECT_FALSE(enc::CodingTools::up_to_version_1_5().compact_header);
  EXPECT_EQ(encode(sample(3), tools("all,-lean-header")).stream[5], 4) << "the compact header extends the lean one";
  EXPECT_TRUE(enc::CodingTools::up_to_version_1_5().lean_header);
  EXPECT_TRUE(enc::CodingTools::all().compact_header);
  expect_reconstruction(compact);
  expect_reconstruction(lean);
  // Up to the first P-mesh whose header differs (whose binarization, once inherited, leaves other
  // context states to the next mesh's RD search) both decode to the same frames.
  EXPECT_EQ(compact.reconstruction[1].positions, lean.reconstruction[1].positions);
  EXPECT_EQ(compact.reconstruction[2].positions, lean.reconstruction[2].positions);
  // Alone it is no tool of version 1.1: the paper's stream stays version 1.0, byte for byte.
  EXPECT_EQ(encode(sample(3), tools("paper,compact-header")).stream, encode(sample(3), tools("paper")).stream);
}

TEST(CompactHeader, RangesAreDifferencesAndInheritedFieldsAreLeftOut) {
  // Forced: mv_quant_bits 6, and 7 for mesh % 4 = 3 (no inheritance across a change); inheritance
  // off for mesh % 3 = 2; a step per component for mesh % 5 = 3 or 4 (two in a row); GOMs of 5 meshes.
  const std::vector<meshio::Mesh> frames = sample(13);
  enc::StreamOverrides overrides;
  overrides.mv_quant_bits = [](uint32_t mesh) { return mesh % 4 == 3 ? 7 : 6; };
  overrides.header_inherit = [](uint32_t mesh) { return mesh % 3 == 2 ? 0 : 1; };
  overrides.per_component_range = [](uint32_t mesh) { return mesh % 5 >= 3; };
  const enc::EncodeResult compact = encode(frames, tools("all,-affine-key"), 5e-5, &overrides, 5);
  const enc::EncodeResult lean = encode(frames, tools("all,-compact-header"), 5e-5, &overrides, 5);
  ASSERT_EQ(compact.stream[5], 6);
  expect_reconstruction(compact);
  const auto c = p_headers(compact.stream), l = p_headers(lean.stream);
  ASSERT_EQ(c.size(), l.size());
  // The ranges and parameters the decoder derives, P-mesh by P-mesh (the decoder's frames equal the
  // encoder's, so it derives what the encoder coded).
  std::map<std::string, int64_t> previous;
  int64_t previous_range[3] = {0, 0, 0};
  int inherited = 0, coded = 0, first_of_gom = 0;
  size_t p = 0;
  for (size_t mesh = 1; mesh < frames.size(); ++mesh) {
    if (compact.meshes[mesh].intra) {
      previous.clear();
      continue;
    }
    SCOPED_TRACE("mesh " + std::to_string(mesh));
    ASSERT_LT(p, c.size());
    const auto& h = c[p];
    const auto& ref = l[p];
    ++p;
    int64_t range[3];
    const bool shared = h.at("mv_range_shared_flag") == 1;
    EXPECT_EQ(shared, mesh % 5 < 3);
    if (previous.empty()) {
      // The first P-mesh of a GOM: the header of version 1.5, nothing to inherit.
      ++first_of_gom;
      EXPECT_EQ(h.count("p_header_inherit_flag"), 0u);
      EXPECT_EQ(h.count("mv_range_shared_delta") + h.count("mv_range_delta[0]"), 0u);
      EXPECT_EQ(h, ref) << "the same header as without the tool (and the same GOM start)";
      for (int k = 0; k < 3; ++k) range[k] = shared ? h.at("mv_range_shared") : h.at("mv_range[" + std::to_string(k) + "]");
      previous = h;
    } else {
      ASSERT_EQ(h.count("p_header_inherit_flag"), 1u);
      EXPECT_EQ(h.count("mv_range_shared") + h.count("mv_range[0]"), 0u) << "no absolute range after the first";
      for (int k = 0; k < 3; ++k)
        range[k] = shared ? previous_range[0] + h.at("mv_range_shared_delta")
                          : previous_range[k] + h.at("mv_range_delta[" + std::to_string(k) + "]");
      const bool quant_changed = (mesh % 4 == 3) != ((mesh - 1) % 4 == 3);
      const bool inherit = h.at("p_header_inherit_flag") == 1;
      EXPECT_EQ(inherit, mesh % 3 != 2 && !quant_changed);
      for (const char* name : kInherited) {
        EXPECT_EQ(h.count(name), inherit ? 0u : 1u) << name;
        if (!inherit) previous[name] = h.at(name);
      }
      inherited += inherit;
      coded += !inherit;
      EXPECT_EQ(previous.at("mv_quant_bits"), mesh % 4 == 3 ? 7 : 6) << "the forced mv_quant_bits, inherited or not";
    }
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(range[k], 0);
      EXPECT_LE(range[k], (int64_t{1} << 24) - 1);
      previous_range[k] = range[k];
    }
    if (shared) {
      EXPECT_TRUE(range[0] == range[1] && range[1] == range[2]);
    }
  }
  EXPECT_EQ(p, c.size());
  EXPECT_GE(first_of_gom, 2) << "several GOMs";
  EXPECT_GT(inherited, 0);
  EXPECT_GT(coded, 0);
}

TEST(CompactHeader, TheEncoderInheritsOnTheWalkAndTheHeaderShrinks) {
  const std::vector<meshio::Mesh> frames = sample(12);
  for (double lambda : {2e-4, 3e-4}) {
    SCOPED_TRACE("lambda " + std::to_string(lambda));
    const enc::EncodeResult compact = encode(frames, tools("all"), lambda);
    const enc::EncodeResult lean = encode(frames, tools("all,-compact-header"), lambda);
    expect_reconstruction(compact);
    int inherited = 0;
    for (const auto& h : p_headers(compact.stream)) inherited += h.count("p_header_inherit_flag") && h.at("p_header_inherit_flag");
    EXPECT_GT(inherited, 0) << "the walk's binarizations are kept from mesh to mesh";
    double compact_bits = 0, lean_bits = 0;
    for (size_t m = 1; m < frames.size(); ++m) {
      compact_bits += compact.meshes[m].bits_header;
      lean_bits += lean.meshes[m].bits_header;
    }
    EXPECT_LT(compact_bits, lean_bits);
    EXPECT_LT(compact.stream.size(), lean.stream.size());
  }
}

TEST(CompactHeader, DecodingFromALaterIMeshGivesTheSameFrames) {
  const std::vector<meshio::Mesh> frames = sample(10);
  const enc::EncodeResult result = encode(frames, tools("all"), 3e-4, nullptr, 4);
  ASSERT_EQ(result.stream[5], 7) << "all tools: version 1.7, with the compact header of 1.6";
  ASSERT_TRUE(result.meshes[4].intra);
  const std::vector<dec::DecodedFrame> all = test::decode(result.stream, test::verifying());
  dec::DecoderOptions options = test::verifying();
  options.start_mesh_index = 4;
  const std::vector<dec::DecodedFrame> later = test::decode(result.stream, options);
  ASSERT_EQ(later.size(), all.size() - 4);
  for (size_t i = 0; i < later.size(); ++i) EXPECT_EQ(later[i].frame.positions, all[i + 4].frame.positions);
  int inherited_after_restart = 0;
  const auto headers = p_headers(result.stream);
  // P-meshes 5..7 are headers 3..5 (P-meshes 1..3 come first); the GOM's first has no flag.
  ASSERT_GE(headers.size(), 6u);
  EXPECT_EQ(headers[3].count("p_header_inherit_flag"), 0u);
  for (size_t k = 4; k < 6; ++k) inherited_after_restart += headers[k].count("p_header_inherit_flag") ? 1 : 0;
  EXPECT_EQ(inherited_after_restart, 2);
}

// The stream with the shared range difference of its second P-mesh replaced, for a stream whose
// P-mesh headers carry no temporal, mesh lattice or spatial elements and share their ranges.
std::vector<uint8_t> with_second_delta(const std::vector<uint8_t>& s, int64_t delta, int64_t* first_range) {
  std::vector<test::Unit> units = test::split_units(s);
  size_t p = 0;
  while (units[p].type != int(UnitType::p_mesh)) ++p;
  {
    const std::vector<uint8_t>& first = units[p].payload;
    dec::BitReader r(first.data(), first.size());
    r.read_ue();
    r.read_bits(4);
    EXPECT_EQ(r.read_bits(1), 1u) << "the first P-mesh shares its range";
    *first_range = int64_t(r.read_ue());
  }
  ++p;
  while (units[p].type != int(UnitType::p_mesh)) ++p;
  const std::vector<uint8_t>& old = units[p].payload;
  dec::BitReader r(old.data(), old.size());
  enc::BitWriter w;
  w.write_ue(r.read_ue());  // mesh_time_delta_minus1
  const uint64_t inherit = r.read_bits(1);
  w.write_bits(inherit, 1);
  if (!inherit) w.write_bits(r.read_bits(4), 4);
  EXPECT_EQ(r.read_bits(1), 1u) << "the second P-mesh shares its range";
  w.write_bits(1, 1);
  r.read_se();
  w.write_se(delta);
  if (!inherit) {
    w.write_ue(r.read_ue());
    w.write_bits(r.read_bits(9), 9);
  }
  while (!w.byte_aligned()) w.write_bit(0);
  std::vector<uint8_t> payload = w.bytes();
  payload.insert(payload.end(), old.begin() + std::ptrdiff_t((r.position() + 7) / 8), old.end());
  units[p].payload = std::move(payload);
  return test::join_units(s, units);
}

TEST(CompactHeader, ADifferenceOutsideTheLatticeIsOutOfRange) {
  enc::EncoderConfig config;
  config.tools = tools("paper,order-map,uniform-step,lean-header,compact-header");
  config.position_bits = 12;
  config.measure_quality = false;
  const enc::EncodeResult result = enc::encode_sequence(sample(4), config);
  ASSERT_EQ(result.stream[5], 6);
  ASSERT_FALSE(result.meshes[1].intra);
  ASSERT_FALSE(result.meshes[2].intra);
  int64_t first = 0;
  const int64_t coded = p_headers(result.stream)[1].at("mv_range_shared_delta");
  EXPECT_EQ(with_second_delta(result.stream, coded, &first), result.stream) << "the edit keeps an unchanged header";
  ASSERT_GT(first, 0);
  auto expect_refused = [&](int64_t delta, const std::string& message) {
    try {
      test::decode(with_second_delta(result.stream, delta, &first));
      ADD_FAILURE() << "a difference of " << delta << " decodes";
    } catch (const dec::DecodeError& e) {
      EXPECT_EQ(e.error_class(), dec::ErrorClass::out_of_range) << e.what();
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  expect_refused(-first - 1, "mv_range_shared_delta gives mv_range -1, outside [0, 4095]");
  expect_refused(4096 - first, "mv_range_shared_delta gives mv_range 4096, outside [0, 4095]");
  // The limits themselves are allowed (the data no longer match: only the header is checked).
  for (int64_t delta : {-first, 4095 - first}) try {
      test::decode(with_second_delta(result.stream, delta, &first));
    } catch (const dec::DecodeError& e) {
      EXPECT_EQ(std::string(e.what()).find("mv_range_shared_delta"), std::string::npos) << e.what();
    }
}

}  // namespace
