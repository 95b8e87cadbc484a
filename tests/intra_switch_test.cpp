// The intra switch (Annex A.3): a mesh is coded intra wherever its I-mesh costs less, by
// J = D + lambda R, than its P-mesh; --gom is then a maximum GOM length.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "decode_frames.h"
#include "encoder.h"
#include "rd_curve.h"
#include "test_sequences.h"

using namespace d3dmc;

namespace {

std::vector<meshio::Mesh> fox() { return test::load_frames(std::string(D3DMC_SAMPLE_DIR) + "/fox-walk", 22); }

// The walk up to frame `at`, then the rest of it turned by `degrees` about the vertical axis
// through the first frame's centre: a splice of two clips of the same mesh.
std::vector<meshio::Mesh> spliced(size_t at, double degrees) {
  std::vector<meshio::Mesh> frames = fox();
  std::array<double, 3> centre = {0, 0, 0};
  for (const auto& x : frames[0].positions)
    for (int c = 0; c < 3; ++c) centre[c] += x[c] / double(frames[0].positions.size());
  const double a = degrees * M_PI / 180, cs = std::cos(a), sn = std::sin(a);
  for (size_t i = at; i < frames.size(); ++i)
    for (auto& x : frames[i].positions) {
      const double dx = x[0] - centre[0], dz = x[2] - centre[2];
      x[0] = centre[0] + cs * dx - sn * dz;
      x[2] = centre[2] + sn * dx + cs * dz;
    }
  return frames;
}

// The frames with texture coordinates, one per vertex (its first frame's x and z over their
// extent), as a textured input gives them: every I-mesh then carries its texcoord_data( ).
std::vector<meshio::Mesh> textured(std::vector<meshio::Mesh> frames) {
  std::array<double, 3> lo = frames[0].positions[0], hi = lo;
  for (const auto& x : frames[0].positions)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], x[c]);
      hi[c] = std::max(hi[c], x[c]);
    }
  std::vector<std::array<double, 2>> uv;
  for (const auto& x : frames[0].positions) uv.push_back({(x[0] - lo[0]) / (hi[0] - lo[0]), (x[2] - lo[2]) / (hi[2] - lo[2])});
  for (meshio::Mesh& m : frames) {
    m.texcoords = uv;
    m.face_texcoords = m.faces;
  }
  return frames;
}

// The paper's coder (every tool off), whose motion quantizer of at most 11 bits cannot follow a
// jump across the mesh's extent at high quality; the coding tools' P-meshes can.
enc::EncoderConfig paper(double lambda) {
  enc::EncoderConfig config;
  config.tools = enc::CodingTools::paper();
  config.lambda = lambda;
  return config;
}

enc::EncodeResult encode(const std::vector<meshio::Mesh>& frames, enc::EncoderConfig config, bool intra_switch,
                         int gom = 0, double screen = 0.5) {
  config.intra_switch = intra_switch;
  config.gom_length = gom;
  config.intra_screen = screen;
  config.measure_quality = false;
  config.threads = 2;
  return enc::encode_sequence(frames, config);
}

// D of a whole encode as its RD search measures it: the squared vertex errors in lattice units
// against the input.
double sequence_distortion(const std::vector<meshio::Mesh>& frames, const enc::EncodeResult& result) {
  double distortion = 0;
  for (size_t i = 0; i < frames.size(); ++i)
    for (size_t v = 0; v < frames[i].positions.size(); ++v)
      for (int c = 0; c < 3; ++c) {
        const double x = result.lattice_origin[c] + result.lattice_step * result.reconstruction[i].positions[v][c];
        const double e = (x - frames[i].positions[v][c]) / result.lattice_step;
        distortion += e * e;
      }
  return distortion;
}

// J = D + lambda R of a whole encode, R the stream's bits, lambda in the units of D (as A.5).
double sequence_cost(const std::vector<meshio::Mesh>& frames, const enc::EncodeResult& result,
                     const enc::EncoderConfig& config) {
  const double lattice_lambda = config.lambda * double((int64_t{1} << result.position_bits) - 1);
  return sequence_distortion(frames, result) + 9.5 * lattice_lambda * lattice_lambda * 8.0 * double(result.stream.size());
}

std::vector<uint32_t> intra_meshes(const enc::EncodeResult& result, enc::IntraReason reason) {
  std::vector<uint32_t> out;
  for (const enc::MeshStats& m : result.meshes)
    if (m.intra && m.intra_reason == reason) out.push_back(m.mesh_index);
  return out;
}

TEST(IntraSwitch, ASpliceGetsAnIMeshAndALowerCost) {
  const std::vector<meshio::Mesh> frames = spliced(11, 180);
  for (double lambda : {1e-6, 5e-6}) {
    const enc::EncoderConfig config = paper(lambda);
    const enc::EncodeResult on = encode(frames, config, true);
    const enc::EncodeResult off = encode(frames, config, false);
    const std::vector<uint32_t> chosen = intra_meshes(on, enc::IntraReason::cost);
    ASSERT_FALSE(chosen.empty()) << "lambda " << lambda;
    EXPECT_EQ(chosen[0], 11u) << "lambda " << lambda;
    EXPECT_EQ(intra_meshes(on, enc::IntraReason::first), std::vector<uint32_t>{0});
    EXPECT_EQ(intra_meshes(off, enc::IntraReason::cost), std::vector<uint32_t>{});
    EXPECT_TRUE(on.meshes[11].intra_weighed);
    EXPECT_LT(on.meshes[11].cost_intra, on.meshes[11].cost_inter);
    // The P-mesh gives the jump up for a large error; the I-mesh buys most of it back, for the
    // rate of an I-mesh less that of the P-mesh it replaces (the stream need not be smaller).
    EXPECT_LT(sequence_cost(frames, on, config), 0.9 * sequence_cost(frames, off, config)) << "lambda " << lambda;
    EXPECT_LT(sequence_distortion(frames, on), 0.5 * sequence_distortion(frames, off)) << "lambda " << lambda;
    EXPECT_LT(on.stream.size(), off.stream.size() + chosen.size() * on.meshes[0].bytes) << "lambda " << lambda;
  }
}

// At equal quality the splice's stream is smaller with the switch: over the lambdas where it
// chooses the I-mesh, the rate without the switch at the distortion reached with it (interpolated
// on the curve without it) is higher. The distortion is the RD search's (squared error).
TEST(IntraSwitch, ASpliceIsSmallerAtEqualQuality) {
  const std::vector<meshio::Mesh> frames = spliced(11, 180);
  std::vector<test::RdPoint> with, without;
  std::vector<double> chosen_at;
  for (double lambda : {5e-7, 1e-6, 2e-6, 5e-6, 1e-5, 2e-5}) {
    enc::EncoderConfig config = paper(lambda);
    // Each quantization chosen with D counted once: over these lambdas the errors of the two
    // curves overlap.
    config.quant_distortion_weight = 1;
    const enc::EncodeResult on = encode(frames, config, true);
    const enc::EncodeResult off = encode(frames, config, false);
    with.push_back({8.0 * double(on.stream.size()), sequence_distortion(frames, on)});
    without.push_back({8.0 * double(off.stream.size()), sequence_distortion(frames, off)});
    if (!intra_meshes(on, enc::IntraReason::cost).empty()) chosen_at.push_back(double(with.size() - 1));
  }
  ASSERT_GE(chosen_at.size(), 2u);
  int compared = 0;
  for (double i : chosen_at) {
    const test::RdPoint& p = with[size_t(i)];
    if (!test::within(without, p.error)) continue;
    ++compared;
    EXPECT_LT(p.bits, test::rate_at(without, p.error)) << "point " << i;
  }
  EXPECT_GE(compared, 1);
}

TEST(IntraSwitch, TheDecoderOutputsTheReconstruction) {
  const std::vector<meshio::Mesh> frames = spliced(7, 150);
  for (enc::EncoderConfig config : {paper(2e-6), enc::EncoderConfig{}}) {
    config.lambda = 2e-6;
    const enc::EncodeResult on = encode(frames, config, true, 16);
    if (!config.tools.any()) {
      ASSERT_FALSE(intra_meshes(on, enc::IntraReason::cost).empty());
    }
    const std::vector<dec::DecodedFrame> decoded = test::decode(on.stream, test::verifying());
    ASSERT_EQ(decoded.size(), frames.size());
    for (size_t i = 0; i < decoded.size(); ++i) {
      EXPECT_EQ(decoded[i].frame.positions, on.reconstruction[i].positions) << "frame " << i;
      EXPECT_EQ(*decoded[i].frame.faces, *on.reconstruction[i].faces) << "frame " << i;
    }
  }
}

// The coding tools' P-meshes follow the walk, and even the splice, for less than an I-mesh.
TEST(IntraSwitch, ASmoothSequenceIsUnchanged) {
  const std::vector<meshio::Mesh> frames = fox();
  for (double lambda : {2e-5, 1e-4}) {
    enc::EncoderConfig config;
    config.lambda = lambda;
    const enc::EncodeResult on = encode(frames, config, true);
    EXPECT_EQ(on.stream, encode(frames, config, false).stream) << "lambda " << lambda;
    EXPECT_EQ(intra_meshes(on, enc::IntraReason::cost), std::vector<uint32_t>{});
  }
  const enc::EncodeResult paper_on = encode(frames, paper(2e-5), true);
  EXPECT_EQ(paper_on.stream, encode(frames, paper(2e-5), false).stream);
}

// The screen weighs an I-mesh only where the P-mesh is dear; weighing every mesh finds no other.
TEST(IntraSwitch, TheScreenMissesNoIMesh) {
  for (const enc::EncoderConfig& config : {paper(5e-6), paper(2e-5), enc::EncoderConfig{}}) {
    const std::vector<meshio::Mesh> frames = spliced(11, 180);
    const enc::EncodeResult screened = encode(frames, config, true);
    const enc::EncodeResult every = encode(frames, config, true, 0, 0.0);
    EXPECT_EQ(screened.stream, every.stream) << "lambda " << config.lambda;
    size_t weighed = 0, weighed_every = 0;
    for (size_t i = 0; i < frames.size(); ++i) {
      weighed += screened.meshes[i].intra_weighed;
      weighed_every += every.meshes[i].intra_weighed;
    }
    EXPECT_EQ(weighed_every, frames.size() - 1) << "every mesh but the first";
    EXPECT_LT(weighed, weighed_every) << "lambda " << config.lambda;
  }
}

// The switch never makes a stream dearer at equal lambda than the decision's rounding: each
// choice lowers J of the mesh and the next one, as the search estimates them.
TEST(IntraSwitch, NeverDearerAtEqualLambda) {
  const std::vector<std::vector<meshio::Mesh>> sequences = {fox(), spliced(5, 20), spliced(15, 180),
                                                             textured(spliced(15, 180))};
  for (size_t s = 0; s < sequences.size(); ++s)
    for (double lambda : {1e-6, 2e-5})
      for (enc::EncoderConfig config : {paper(lambda), enc::EncoderConfig{}}) {
        config.lambda = lambda;
        const enc::EncodeResult on = encode(sequences[s], config, true);
        const enc::EncodeResult off = encode(sequences[s], config, false);
        const double j_on = sequence_cost(sequences[s], on, config), j_off = sequence_cost(sequences[s], off, config);
        EXPECT_LE(j_on, 1.01 * j_off) << "sequence " << s << " lambda " << lambda;
      }
}

// An I-mesh of a textured stream is charged its texcoord_data( ) too: with every mesh weighed,
// the first P-mesh's I-mesh costs, by J, lambda times the bits its texture coordinates take
// more on a finer texture lattice, and the P-mesh the same.
TEST(IntraSwitch, TexturedIMeshesAreChargedTheirTextureCoordinates) {
  const std::vector<meshio::Mesh> frames = textured(spliced(11, 180));
  for (double lambda : {1e-6, 5e-6}) {
    enc::EncoderConfig fine = paper(lambda), coarse = paper(lambda);
    fine.texcoord_bits = 16;
    coarse.texcoord_bits = 8;
    const enc::EncodeResult a = encode(frames, fine, true, 0, 0.0);  // every mesh weighed
    const enc::EncodeResult b = encode(frames, coarse, true, 0, 0.0);
    ASSERT_GT(a.meshes[0].texcoord_bytes, b.meshes[0].texcoord_bytes);
    ASSERT_TRUE(a.meshes[1].intra_weighed && b.meshes[1].intra_weighed) << "lambda " << lambda;
    const double lattice_lambda = lambda * double((int64_t{1} << a.position_bits) - 1);
    const double charge =
        9.5 * lattice_lambda * lattice_lambda * 8.0 * double(a.meshes[0].texcoord_bytes - b.meshes[0].texcoord_bytes);
    EXPECT_NEAR(a.meshes[1].cost_intra - b.meshes[1].cost_intra, charge, 1e-6 * a.meshes[1].cost_intra)
        << "lambda " << lambda;
    EXPECT_DOUBLE_EQ(a.meshes[1].cost_inter, b.meshes[1].cost_inter) << "lambda " << lambda;
  }
}

// --gom N is the longest GOM: an I-mesh chosen by J restarts the count.
TEST(IntraSwitch, GomIsAMaximumLength) {
  const std::vector<meshio::Mesh> frames = spliced(8, 180);
  const enc::EncodeResult on = encode(frames, paper(5e-6), true, 6);
  const std::vector<uint32_t> chosen = intra_meshes(on, enc::IntraReason::cost);
  ASSERT_FALSE(chosen.empty());
  EXPECT_EQ(chosen[0], 8u);
  uint32_t last = 0;
  for (const enc::MeshStats& m : on.meshes) {
    if (m.intra) last = m.mesh_index;
    EXPECT_LT(m.mesh_index - last, 6u) << "mesh " << m.mesh_index;
  }
  EXPECT_EQ(intra_meshes(on, enc::IntraReason::gom_length)[0], 6u);
  const enc::EncodeResult off = encode(frames, paper(5e-6), false, 6);
  EXPECT_EQ(intra_meshes(off, enc::IntraReason::gom_length), (std::vector<uint32_t>{6, 12, 18}));
}

}  // namespace
