// intra_order_mode 4, the vertex map (clause 8.3.3): the order-preserving I-mesh through
// edgebreaker for manifold and non-manifold meshes, the encoder's choice of the smallest I-mesh
// code, and the decoder's rejection of maps and permutations a stream must not have.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include "bit_writer.h"
#include "cabac_encoder.h"
#include "decode_frames.h"
#include "stream_test_util.h"
#include "decoder.h"
#include "encoder.h"
#include "intra_coder.h"
#include "test_sequences.h"
#include "vertex_map.h"

using namespace d3dmc;

namespace {

std::vector<meshio::Mesh> sample(const std::string& name, size_t frames) {
  return test::load_frames(std::string(D3DMC_SAMPLE_DIR) + "/" + name, frames);
}

using test::decode;

std::vector<Triangle> canonical_faces(std::vector<Triangle> faces) {
  for (Triangle& t : faces) std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  std::sort(faces.begin(), faces.end());
  return faces;
}

enc::EncoderConfig map_config() {
  enc::EncoderConfig config;
  config.tools = enc::CodingTools::paper();  // the vertex map alone: I-mesh positions stay exact
  config.tools.order_map = true;
  config.measure_quality = false;
  config.threads = 1;
  return config;
}

enc::EncodeResult encode_forced(const std::vector<meshio::Mesh>& frames, enc::EncoderConfig config, IntraOrderMode mode) {
  enc::StreamOverrides overrides;
  overrides.permutation_mode = mode;
  config.overrides = &overrides;
  return enc::encode_sequence(frames, config);
}

// The decoder outputs the input's vertices in the input's order and the input's faces, and the
// encoder's reconstruction.
void expect_input_order(const std::vector<meshio::Mesh>& frames, const enc::EncodeResult& result) {
  const std::vector<dec::DecodedFrame> decoded = decode(result.stream);
  ASSERT_EQ(decoded.size(), frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    const LatticeFrame& d = decoded[i].frame;
    ASSERT_EQ(d.positions, result.reconstruction[i].positions) << "frame " << i;
    ASSERT_EQ(d.positions.size(), frames[i].positions.size());
    // The I-mesh is lossless on the lattice; the P-meshes are not.
    for (size_t v = 0; i == 0 && v < d.positions.size(); ++v)
      for (int c = 0; c < 3; ++c) {
        const double x = result.lattice_origin[c] + result.lattice_step * d.positions[v][c];
        ASSERT_NEAR(x, frames[i].positions[v][c], 0.5 * result.lattice_step) << "frame " << i << " vertex " << v;
      }
    EXPECT_EQ(canonical_faces(*d.faces), canonical_faces(frames[i].faces)) << "frame " << i;
  }
}

TEST(VertexMap, NonManifoldFaerieKeepsItsOrderThroughEdgebreaker) {
  const std::vector<meshio::Mesh> frames = sample("faerie-md2", 3);
  ASSERT_EQ(frames[0].positions.size(), 366u);
  // Draco's edgebreaker splits some of its vertices: without the vertex map, order costs sequential.
  std::vector<LatticePoint> labels(366);
  for (size_t v = 0; v < labels.size(); ++v) labels[v] = {int32_t(v), 0, 0};
  const enc::IntraCoded intra = enc::encode_intra(labels, frames[0].faces, true, 0, IntraOrderMode::sequential, true);
  ASSERT_EQ(intra.mode, IntraOrderMode::edgebreaker_mapped);
  EXPECT_GT(intra.draco_points.size(), 366u);

  const enc::EncodeResult paper = enc::encode_sequence(frames, [] {
    enc::EncoderConfig c = map_config();
    c.tools = enc::CodingTools::paper();
    return c;
  }());
  const enc::EncodeResult mapped = enc::encode_sequence(frames, map_config());
  EXPECT_EQ(paper.meshes[0].order_mode, IntraOrderMode::sequential);
  EXPECT_EQ(mapped.meshes[0].order_mode, IntraOrderMode::edgebreaker_mapped);
  EXPECT_EQ(mapped.stream[5], 1) << "version_minor of a stream with the vertex map";
  expect_input_order(frames, mapped);
  // The vertex map costs a fraction of what Draco sequential costs over edgebreaker.
  EXPECT_LT(mapped.meshes[0].bytes * 2, paper.meshes[0].bytes);
}

TEST(VertexMap, FoxKeepsItsOrderAndTheEncoderTakesTheSmallestCode) {
  const std::vector<meshio::Mesh> frames = sample("fox-walk", 3);
  const enc::EncodeResult chosen = enc::encode_sequence(frames, map_config());
  expect_input_order(frames, chosen);
  uint64_t smallest = UINT64_MAX;
  for (IntraOrderMode mode : {IntraOrderMode::edgebreaker_permuted, IntraOrderMode::edgebreaker_delta_permuted,
                              IntraOrderMode::edgebreaker_mapped}) {
    const enc::EncodeResult forced = encode_forced(frames, map_config(), mode);
    EXPECT_EQ(forced.meshes[0].order_mode, mode);
    expect_input_order(frames, forced);
    smallest = std::min(smallest, forced.meshes[0].bytes);
  }
  EXPECT_EQ(chosen.meshes[0].bytes, smallest);
  EXPECT_EQ(chosen.meshes[0].order_mode, IntraOrderMode::edgebreaker_mapped);
  // Within 1.3 times the I-mesh in Draco's own order.
  enc::EncoderConfig native = map_config();
  native.preserve_order = false;
  const enc::EncodeResult draco_order = enc::encode_sequence(frames, native);
  EXPECT_LE(double(chosen.meshes[0].bytes), 1.3 * double(draco_order.meshes[0].bytes));
}

TEST(VertexMap, TheSmallerOfDracosSpeedsIsTakenAndDecodes) {
  // The fox's I-mesh is smaller at Draco's speed 2 than at 0: kDracoSpeedSmallest takes it, the
  // decoder reads it like any other, and the order is kept.
  const std::vector<meshio::Mesh> frames = sample("fox-walk", 3);
  std::vector<LatticePoint> labels(frames[0].positions.size());
  for (size_t v = 0; v < labels.size(); ++v) labels[v] = {int32_t(v), int32_t(v % 7), 0};
  auto bytes = [](const enc::IntraCoded& c) { return c.draco.size() + (c.order_bits + 7) / 8; };
  const enc::IntraCoded at_0 = enc::encode_intra(labels, frames[0].faces, true, 0, IntraOrderMode::sequential, true);
  const enc::IntraCoded at_2 = enc::encode_intra(labels, frames[0].faces, true, 2, IntraOrderMode::sequential, true);
  const enc::IntraCoded best =
      enc::encode_intra(labels, frames[0].faces, true, enc::kDracoSpeedSmallest, IntraOrderMode::sequential, true);
  EXPECT_EQ(bytes(best), std::min(bytes(at_0), bytes(at_2)));
  EXPECT_GT(at_0.order_bits, 0u);

  enc::EncoderConfig speed_0 = map_config(), smallest = map_config();
  smallest.draco_speed = enc::kDracoSpeedSmallest;
  const enc::EncodeResult a = enc::encode_sequence(frames, speed_0);
  const enc::EncodeResult b = enc::encode_sequence(frames, smallest);
  EXPECT_LT(b.meshes[0].bytes, a.meshes[0].bytes) << "speed 2 codes the fox's I-mesh smaller";
  expect_input_order(frames, b);
  EXPECT_EQ(a.stream.size() - a.meshes[0].bytes, b.stream.size() - b.meshes[0].bytes) << "the P-meshes are the same";
  enc::EncoderConfig wrong = map_config();
  wrong.draco_speed = -2;
  EXPECT_THROW(enc::encode_sequence(frames, wrong), enc::EncodeError);
}

TEST(VertexMap, SequentialIsTakenWhereItIsSmaller) {
  // Two bow ties: a tiny non-manifold mesh whose sequential payload beats edgebreaker and its map.
  meshio::Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {-1, 0, 0}, {-1, -1, 0}, {0, -1, 0}};
  m.faces = {{0, 1, 2}, {0, 2, 3}, {0, 4, 5}, {0, 5, 6}};
  const std::vector<meshio::Mesh> frames(2, m);
  const enc::EncodeResult chosen = enc::encode_sequence(frames, map_config());
  const enc::EncodeResult forced = encode_forced(frames, map_config(), IntraOrderMode::edgebreaker_mapped);
  EXPECT_EQ(forced.meshes[0].order_mode, IntraOrderMode::edgebreaker_mapped);
  expect_input_order(frames, forced);
  EXPECT_EQ(chosen.meshes[0].order_mode, IntraOrderMode::sequential);
  EXPECT_LE(chosen.meshes[0].bytes, forced.meshes[0].bytes);
}

TEST(VertexMap, EncoderAndDecoderTracesAgree) {
  meshio::Mesh bow_tie;
  bow_tie.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {-1, 0, 0}, {-1, -1, 0}, {0, -1, 0}};
  bow_tie.faces = {{0, 1, 2}, {0, 2, 3}, {0, 4, 5}, {0, 5, 6}};
  for (const std::vector<meshio::Mesh>& frames : {sample("faerie-md2", 2), std::vector<meshio::Mesh>(2, bow_tie)}) {
    std::ostringstream encoder_trace, decoder_trace;
    enc::EncoderConfig config = map_config();
    config.trace = &encoder_trace;
    const enc::EncodeResult result = encode_forced(frames, config, IntraOrderMode::edgebreaker_mapped);
    dec::DecoderOptions options;
    options.trace = &decoder_trace;
    dec::decode_stream(result.stream.data(), result.stream.size(), options, [](const dec::DecodedFrame&) {});
    EXPECT_NE(decoder_trace.str().find("vertex_map_reuse_flag"), std::string::npos);
    EXPECT_EQ(encoder_trace.str(), decoder_trace.str());
  }
}

TEST(VertexMap, TheToolIsNamedOrderMap) {
  enc::CodingTools tools;
  std::string error;
  ASSERT_TRUE(enc::parse_tools("paper,order-map", &tools, &error)) << error;
  EXPECT_TRUE(tools.order_map);
  EXPECT_TRUE(tools.any());
  EXPECT_EQ(enc::tools_text(tools), "order-map");
  ASSERT_TRUE(enc::parse_tools("all,-order-map", &tools, &error)) << error;
  EXPECT_FALSE(tools.order_map);
  EXPECT_FALSE(tools == enc::CodingTools::all());
}

TEST(VertexMap, AnUnreferencedVertexKeepsDracoSequential) {
  // Edgebreaker drops vertex 7, which no face uses: no map can bring it back.
  meshio::Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {-1, 0, 0}, {-1, -1, 0}, {0, -1, 0}, {5, 5, 5}};
  m.faces = {{0, 1, 2}, {0, 2, 3}, {0, 4, 5}, {0, 5, 6}};
  const std::vector<meshio::Mesh> frames(2, m);
  const enc::EncodeResult forced = encode_forced(frames, map_config(), IntraOrderMode::edgebreaker_mapped);
  EXPECT_EQ(forced.meshes[0].order_mode, IntraOrderMode::sequential);
  expect_input_order(frames, forced);
}

TEST(VertexMap, TheMapNeedsTheTool) {
  enc::EncoderConfig config;
  config.tools = enc::CodingTools::paper();
  enc::StreamOverrides overrides;
  overrides.permutation_mode = IntraOrderMode::edgebreaker_mapped;
  config.overrides = &overrides;
  EXPECT_THROW(enc::encode_sequence(sample("fox-walk", 1), config), enc::EncodeError);
}

// ---- streams a decoder must reject ------------------------------------------------------------

// The stream with its I-mesh payload replaced: vertex_count, intra_order_mode, and the bytes after
// draco_data.
std::vector<uint8_t> with_i_mesh(const std::vector<uint8_t>& s, uint32_t vertex_count, IntraOrderMode mode,
                                 const std::vector<uint8_t>& order_bytes) {
  std::vector<test::Unit> units = test::split_units(s);
  auto u = std::find_if(units.begin(), units.end(), [](const test::Unit& x) { return x.type == int(UnitType::i_mesh); });
  if (u == units.end()) {
    ADD_FAILURE() << "no i_mesh unit";
    return s;
  }
  const uint8_t* payload = u->payload.data();
  const size_t o = s[5] >= 1 ? 1 : 0;  // version 1.1: intra_lattice_shift precedes intra_order_mode
  const size_t draco_size = size_t(payload[17 + o]) << 24 | size_t(payload[18 + o]) << 16 |
                            size_t(payload[19 + o]) << 8 | payload[20 + o];
  std::vector<uint8_t> p(payload, payload + 21 + o + draco_size);
  for (int b = 0; b < 4; ++b) p[8 + size_t(b)] = uint8_t(vertex_count >> (24 - 8 * b));
  p[16 + o] = uint8_t(mode);
  p.insert(p.end(), order_bytes.begin(), order_bytes.end());
  u->payload = std::move(p);
  return test::join_units(s, units);
}

// One I-mesh coded with the vertex map, and its parts.
struct MappedIMesh {
  std::vector<uint8_t> stream;  // one frame, no frame hash
  enc::IntraCoded intra;
  uint32_t vertex_count;
};

MappedIMesh mapped_i_mesh(const std::string& name) {
  const std::vector<meshio::Mesh> frames = sample(name, 1);
  enc::EncoderConfig config = map_config();
  config.frame_hash = false;
  MappedIMesh out;
  const enc::EncodeResult result = encode_forced(frames, config, IntraOrderMode::edgebreaker_mapped);
  out.stream = result.stream;
  out.intra = enc::encode_intra(result.reconstruction[0].positions, frames[0].faces, true, 0,
                                IntraOrderMode::edgebreaker_mapped, true);
  out.vertex_count = uint32_t(frames[0].positions.size());
  return out;
}

void write_class(enc::CabacEncoder& cabac, MapContextTable& ctx, int offset, uint64_t value) {
  const uint64_t x = value + 1;
  int n = 0;
  while ((x >> (n + 1)) != 0) ++n;
  for (int i = 0; i < n; ++i) cabac.encode_decision(ctx[size_t(offset + i)], 1);
  if (n < kMapMaxClass) cabac.encode_decision(ctx[size_t(offset + n)], 0);
  for (int b = n - 1; b >= 0; --b) cabac.encode_bypass(int(x >> b) & 1);
}

// A difference to code in place of the encoder's at one point.
struct ForcedDelta {
  uint32_t point = UINT32_MAX;
  int64_t delta = 0;
};

// vertex_map_data( ) of a map as clause 8.3.3 parses it (the nearest candidate, differences
// counted among the unused vertices), up to and including point `last`, with `forced` coded in
// place of the difference at its point (the decoder is to reject the map there).
std::vector<uint8_t> map_bytes(const MappedIMesh& m, uint32_t vertex_count, const std::vector<uint32_t>& map,
                               size_t last, ForcedDelta forced = {}) {
  enc::BitWriter writer;
  enc::CabacEncoder cabac(&writer);
  MapContextTable ctx = initial_map_contexts();
  VertexMapModel model(m.intra.draco_points, m.intra.draco_faces, vertex_count);
  for (uint32_t j = 0; j <= last && j < map.size(); ++j) {
    const uint32_t v = map[j];
    uint32_t reuse_count = 0;
    const uint32_t* reuse = model.reuse_list(j, &reuse_count);
    const uint32_t* found = std::find(reuse, reuse + reuse_count, v);
    const bool reused = found != reuse + reuse_count && j != forced.point;
    if (reuse_count > 0) cabac.encode_decision(ctx[kMapCtxReuse], reused);
    if (reused) {
      const uint32_t idx = uint32_t(found - reuse);
      for (int b = permutation_bits(reuse_count) - 1; b >= 0; --b) cabac.encode_bypass(int(idx >> b) & 1);
    } else {
      const std::vector<uint32_t> cands = model.candidates(j);
      auto delta = [&](uint32_t pred) { return j == forced.point ? forced.delta : model.unused_delta(pred, v); };
      if (cands.empty()) {
        const int64_t d = delta(model.previous(j));
        write_class(cabac, ctx, kMapCtxFarClass, uint64_t(std::llabs(d)));
        if (d != 0) cabac.encode_bypass(d < 0);
      } else {
        size_t idx = 0;
        for (size_t i = 1; i < cands.size(); ++i)
          if (std::llabs(delta(cands[i])) < std::llabs(delta(cands[idx]))) idx = i;
        for (size_t i = 0; i < idx; ++i) cabac.encode_decision(ctx[kMapCtxCandidate + std::min<size_t>(i, 3)], 1);
        if (idx + 1 < cands.size()) cabac.encode_decision(ctx[kMapCtxCandidate + std::min<size_t>(idx, 3)], 0);
        const int64_t d = delta(cands[idx]);
        EXPECT_NE(d, 0) << "a near difference of 0 at point " << j;
        write_class(cabac, ctx, kMapCtxNearClass, uint64_t(std::llabs(d)) - 1);
        cabac.encode_bypass(d < 0);
      }
    }
    if (j == forced.point) break;
    model.assign(j, v);
  }
  cabac.encode_terminate(1);
  while (!writer.byte_aligned()) writer.write_bit(0);
  return writer.bytes();
}

void expect_rejected(const std::vector<uint8_t>& stream, dec::ErrorClass error_class, const std::string& words) {
  try {
    decode(stream);
    ADD_FAILURE() << "the stream decodes; expected " << dec::error_class_name(error_class) << " (" << words << ")";
  } catch (const dec::DecodeError& e) {
    EXPECT_EQ(e.error_class(), error_class) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(VertexMapRejection, TheUnchangedMapDecodes) {
  // The test's own map writer reproduces the encoder's: the rejections below differ only where meant to.
  const MappedIMesh m = mapped_i_mesh("faerie-md2");
  const std::vector<uint8_t> same =
      with_i_mesh(m.stream, m.vertex_count, IntraOrderMode::edgebreaker_mapped,
                  map_bytes(m, m.vertex_count, m.intra.map, m.intra.map.size()));
  EXPECT_EQ(same, m.stream);
  EXPECT_EQ(decode(same).size(), 1u);
}

TEST(VertexMapRejection, FarDifferenceBeyondTheUnusedVertices) {
  const MappedIMesh m = mapped_i_mesh("fox-walk");
  // Point 0 has no candidates: its difference counts from vertex 0, and all vertices are unused.
  expect_rejected(with_i_mesh(m.stream, m.vertex_count, IntraOrderMode::edgebreaker_mapped,
                              map_bytes(m, m.vertex_count, m.intra.map, 0, {0, int64_t(m.vertex_count)})),
                  dec::ErrorClass::out_of_range, "Map[0]: vertex_map_delta = " + std::to_string(m.vertex_count));
}

TEST(VertexMapRejection, NearDifferenceBeyondTheUnusedVertices) {
  const MappedIMesh m = mapped_i_mesh("fox-walk");
  // The first point with candidates, sent below vertex 0: one step past the unused vertices below
  // its nearest candidate (at most vertex_count of them).
  VertexMapModel model(m.intra.draco_points, m.intra.draco_faces, m.vertex_count);
  for (uint32_t j = 0; j < m.intra.map.size(); ++j) {
    if (!model.candidates(j).empty()) {
      const int64_t beyond = -int64_t(m.vertex_count) - 1;
      expect_rejected(with_i_mesh(m.stream, m.vertex_count, IntraOrderMode::edgebreaker_mapped,
                                  map_bytes(m, m.vertex_count, m.intra.map, j, {j, beyond})),
                      dec::ErrorClass::out_of_range, "Map[" + std::to_string(j) + "]: vertex_map_delta = " + std::to_string(beyond));
      return;
    }
    model.assign(j, m.intra.map[j]);
  }
  FAIL() << "no point with candidates";
}

TEST(VertexMapRejection, FarDifferenceOfZeroAfterPointZero) {
  // A far difference of 0 names the previous point's vertex, which is taken.
  const MappedIMesh m = mapped_i_mesh("faerie-md2");
  VertexMapModel model(m.intra.draco_points, m.intra.draco_faces, m.vertex_count);
  for (uint32_t j = 0; j < m.intra.map.size(); ++j) {
    uint32_t reuse_count = 0;
    model.reuse_list(j, &reuse_count);
    if (j > 0 && reuse_count == 0 && model.candidates(j).empty()) {
      expect_rejected(with_i_mesh(m.stream, m.vertex_count, IntraOrderMode::edgebreaker_mapped,
                                  map_bytes(m, m.vertex_count, m.intra.map, j, {j, 0})),
                      dec::ErrorClass::out_of_range, "Map[" + std::to_string(j) + "]: vertex_map_delta = 0");
      return;
    }
    model.assign(j, m.intra.map[j]);
  }
  FAIL() << "no later point without candidates";
}

TEST(VertexMapRejection, VertexWithoutAPoint) {
  // faerie has more Draco points than vertices: one more vertex passes the point-count check,
  // and the map leaves it without a point.
  const MappedIMesh m = mapped_i_mesh("faerie-md2");
  ASSERT_GT(m.intra.draco_points.size(), size_t(m.vertex_count));
  expect_rejected(with_i_mesh(m.stream, m.vertex_count + 1, IntraOrderMode::edgebreaker_mapped,
                              map_bytes(m, m.vertex_count + 1, m.intra.map, m.intra.map.size())),
                  dec::ErrorClass::out_of_range, "no Draco point to vertex " + std::to_string(m.vertex_count));
}

TEST(VertexMapRejection, PointCountOutsideTheHeadersBounds) {
  const MappedIMesh m = mapped_i_mesh("fox-walk");
  const std::vector<uint8_t> map = map_bytes(m, m.vertex_count, m.intra.map, m.intra.map.size());
  // More vertices than Draco points.
  expect_rejected(with_i_mesh(m.stream, uint32_t(m.intra.draco_points.size()) + 1, IntraOrderMode::edgebreaker_mapped, map),
                  dec::ErrorClass::intra_payload, "outside [vertex_count, 3 x face_count]");
}

TEST(VertexMapRejection, TruncatedOrPaddedMapData) {
  const MappedIMesh m = mapped_i_mesh("fox-walk");
  std::vector<uint8_t> map = map_bytes(m, m.vertex_count, m.intra.map, m.intra.map.size());
  std::vector<uint8_t> padded = map;
  padded.push_back(0);
  expect_rejected(with_i_mesh(m.stream, m.vertex_count, IntraOrderMode::edgebreaker_mapped, padded),
                  dec::ErrorClass::trailing_data, "after the I-mesh syntax");
  map.resize(map.size() / 2);
  try {
    decode(with_i_mesh(m.stream, m.vertex_count, IntraOrderMode::edgebreaker_mapped, map));
    ADD_FAILURE() << "half a vertex map decodes";
  } catch (const dec::DecodeError& e) {
    EXPECT_TRUE(e.error_class() == dec::ErrorClass::truncated || e.error_class() == dec::ErrorClass::out_of_range) << e.what();
  }
}

TEST(VertexMapRejection, MapInAVersion10Stream) {
  enc::EncoderConfig paper;
  paper.tools = enc::CodingTools::paper();
  std::vector<uint8_t> s = enc::encode_sequence(sample("fox-walk", 1), paper).stream;
  ASSERT_EQ(s[5], 0);
  expect_rejected(with_i_mesh(s, 290, IntraOrderMode::edgebreaker_mapped, {}), dec::ErrorClass::out_of_range,
                  "intra_order_mode = 4 is outside [0, 3] in a version 1.0 stream");
}

TEST(PermutationRejection, RepeatedOrNegativePermutationValues) {
  const std::vector<uint8_t> s = enc::encode_sequence(sample("fox-walk", 1), enc::EncoderConfig{}).stream;
  const int bits = permutation_bits(290);
  enc::BitWriter fixed;
  fixed.write_bits(7, bits);
  fixed.write_bits(7, bits);  // Permutation[ 1 ] repeats Permutation[ 0 ]
  while (!fixed.byte_aligned()) fixed.write_bit(0);
  expect_rejected(with_i_mesh(s, 290, IntraOrderMode::edgebreaker_permuted, fixed.bytes()), dec::ErrorClass::out_of_range,
                  "Permutation[1] = 7");
  enc::BitWriter deltas;
  deltas.write_se(5);
  deltas.write_se(-6);  // Permutation[ 1 ] = -1
  while (!deltas.byte_aligned()) deltas.write_bit(0);
  expect_rejected(with_i_mesh(s, 290, IntraOrderMode::edgebreaker_delta_permuted, deltas.bytes()),
                  dec::ErrorClass::out_of_range, "Permutation[1] = -1");
  enc::BitWriter beyond;
  beyond.write_se(290);  // Permutation[ 0 ] = vertex_count
  while (!beyond.byte_aligned()) beyond.write_bit(0);
  expect_rejected(with_i_mesh(s, 290, IntraOrderMode::edgebreaker_delta_permuted, beyond.bytes()),
                  dec::ErrorClass::out_of_range, "Permutation[0] = 290");
}

}  // namespace
