// The mesh lattice tool (version 1.2, clause 8.4.8): the grid detection, the snap of the spec's
// worked example, exact reproduction of per-frame quantized frames, and no change where no frame
// lies on a grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "decode_frames.h"
#include "encoder.h"
#include "lattice.h"
#include "mesh_lattice.h"
#include "test_sequences.h"

namespace d3dmc {
namespace {

std::vector<meshio::Mesh> sample(const char* name, size_t n) {
  return test::load_frames(std::string(D3DMC_SAMPLE_DIR) + "/" + name, n);
}

TEST(MeshLattice, SnapFollowsTheWorkedExampleOfTheSpec) {
  enc::MeshLattice lattice;
  lattice.lattice_max = (1 << 14) - 1;
  for (int c = 0; c < 3; ++c) {
    lattice.origin[c] = 1000;
    lattice.period[c] = 50790;  // 198.40 lattice units
  }
  EXPECT_EQ(lattice.snap(1500, 0), 1595);
  EXPECT_EQ(lattice.snap(1099, 1), 1000);
  EXPECT_EQ(lattice.snap(1100, 2), 1198);
  EXPECT_EQ(lattice.snap(0, 0), 1000) << "below the origin: k = 0";
  lattice.origin[0] = lattice.lattice_max - 3;
  lattice.period[0] = 6 * 256;
  EXPECT_EQ(lattice.snap(lattice.lattice_max, 0), lattice.lattice_max) << "a point above LatticeMax is clipped";
}

TEST(MeshLattice, DetectsThePerFrameGridOfAQuantizedFormatOnly) {
  const std::vector<meshio::Mesh> faerie = sample("faerie-md2", 4);
  const enc::Lattice lattice = enc::Lattice::fit(faerie, 16);
  for (const meshio::Mesh& frame : faerie) {
    std::vector<LatticePoint> targets;
    const std::optional<enc::MeshLattice> grid = enc::detect_mesh_lattice(frame, lattice, &targets);
    ASSERT_TRUE(grid.has_value());
    ASSERT_EQ(targets.size(), frame.positions.size());
    for (int c = 0; c < 3; ++c) EXPECT_GT(grid->period[c], 4 * 256);
    for (size_t v = 0; v < targets.size(); ++v)
      for (int c = 0; c < 3; ++c) {
        const double x = lattice.origin[c] + lattice.step * targets[v][c];
        EXPECT_NEAR(x, frame.positions[v][c], 2.5 * lattice.step) << "vertex " << v;
      }
  }
  const std::vector<meshio::Mesh> fox = sample("fox-walk", 2);
  std::vector<LatticePoint> targets;
  EXPECT_FALSE(enc::detect_mesh_lattice(fox[1], enc::Lattice::fit(fox, 16), &targets).has_value());
  // One coordinate moved off the grid by about a tenth of a step: the frame has no grid.
  meshio::Mesh moved = faerie[0];
  std::vector<LatticePoint> unused;
  moved.positions[7][1] += 0.1 * 0.1;
  EXPECT_FALSE(enc::detect_mesh_lattice(moved, lattice, &unused).has_value());
}

enc::EncodeResult encode(const std::vector<meshio::Mesh>& frames, const char* tools, double lambda) {
  enc::EncoderConfig config;
  std::string error;
  EXPECT_TRUE(enc::parse_tools(tools, &config.tools, &error)) << error;
  config.lambda = lambda;
  config.frame_hash = true;
  return enc::encode_sequence(frames, config);
}

TEST(MeshLattice, ReproducesPerFrameQuantizedFramesExactlyAndForFewerBits) {
  const std::vector<meshio::Mesh> faerie = sample("faerie-md2", 8);
  const enc::EncodeResult with =
      encode(faerie, "all,-residual-contexts,-residual-prediction,-affine-prediction,-lean-header,-compact-header", 1e-5);
  const enc::EncodeResult without =
      encode(faerie, "all,-lattice,-residual-contexts,-residual-prediction,-affine-prediction,-lean-header,-compact-header", 1e-5);
  EXPECT_EQ(with.stream[5], 2) << "version_minor of a stream with the mesh lattice";
  EXPECT_EQ(without.stream[5], 1);
  // The decoder agrees with the encoder, every frame hash checked.
  const std::vector<dec::DecodedFrame> decoded = test::decode(with.stream, test::verifying());
  ASSERT_EQ(decoded.size(), faerie.size());
  size_t snapped = 0;
  for (size_t i = 1; i < faerie.size(); ++i) {
    EXPECT_EQ(decoded[i].frame.positions, with.reconstruction[i].positions) << "mesh " << i;
    if (!with.meshes[i].mesh_lattice) continue;
    ++snapped;
    double worst = 0;
    for (size_t v = 0; v < faerie[i].positions.size(); ++v)
      for (int c = 0; c < 3; ++c) {
        const double x = with.lattice_origin[c] + with.lattice_step * decoded[i].frame.positions[v][c];
        worst = std::max(worst, std::abs(x - faerie[i].positions[v][c]));
      }
    // Exact up to the sequence lattice: a grid step of faerie is more than 100 lattice units.
    EXPECT_LE(worst, 2.5 * with.lattice_step) << "mesh " << i;
  }
  EXPECT_GE(snapped, faerie.size() - 2) << "P-meshes coded on their grid";
  EXPECT_LT(with.stream.size(), 0.75 * double(without.stream.size()));
  EXPECT_LT(with.quality.rmse, without.quality.rmse);
}

TEST(MeshLattice, ChangesNothingWhereNoFrameLiesOnAGrid) {
  const std::vector<meshio::Mesh> fox = sample("fox-walk", 5);
  const enc::EncodeResult with = encode(fox, "all", 2e-5);
  const enc::EncodeResult without = encode(fox, "all,-lattice", 2e-5);
  EXPECT_EQ(with.stream, without.stream);
  EXPECT_EQ(with.stream[5], 7) << "all tools: the affine key geometry of version 1.7";
  // With no other tool, an unused mesh lattice leaves the paper's version 1.0 stream.
  EXPECT_EQ(encode(fox, "paper,lattice", 2e-5).stream, encode(fox, "paper", 2e-5).stream);
}

}  // namespace
}  // namespace d3dmc
