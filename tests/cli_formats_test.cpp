// The command lines on the formats beyond OBJ and PLY frames: glTF, MD2 and point-cache input,
// glTF, point-cache and PLY encodings as output, weld maps, and which files of a folder are frames.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <unistd.h>

#include "meshio_test_util.h"
#include "animation_io.h"
#include "mesh_io.h"
#include "run_command.h"

namespace fs = std::filesystem;
using d3dmc::test::kDecoder;
using d3dmc::test::kEncoder;
using d3dmc::test::kSample;
using d3dmc::test::run;
using namespace d3dmc::meshio;

using d3dmc::test::contains;

namespace {

const std::string kData = std::string(D3DMC_SOURCE_DIR) + "/tests/data";

class CliFormats : public testing::Test {
 protected:
  void SetUp() override {
    std::random_device random;
    dir_ = fs::temp_directory_path() /
           ("d3dmc_formats_cli_" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(CliFormats, GltfInBakedAndWeldedAndOutAsMorphTargets) {
  auto r = run(kEncoder + " " + kData + "/Fox.glb --clip Walk -o " + path("fox.d3dmc") + " --weld-map " + path("fox.weld") +
               " --mode direct");
  ASSERT_EQ(0, r.status) << r.output;
  EXPECT_TRUE(contains(r.output, "animation 1 'Walk': 0.7083 s from 0 s, 22 frames at 30 fps")) << r.output;
  EXPECT_TRUE(contains(r.output, "1728 vertices welded by position to 290")) << r.output;
  r = run(kDecoder + " " + path("fox.d3dmc") + " --verify -q -o " + path("out/f_%02d.obj"));
  ASSERT_EQ(0, r.status) << r.output;
  r = run(kDecoder + " " + path("fox.d3dmc") + " --verify -q -o " + path("fox.glb"));
  ASSERT_EQ(0, r.status) << r.output;
  AnimationOptions options;
  options.weld = false;
  const Animation back = read_gltf(path("fox.glb"), options);
  ASSERT_EQ(22u, back.frames.size());
  // The Fox's texture coordinates (version 1.8) split its 290 vertices at their seams in glTF:
  // every corner has the position and the texture coordinate of the OBJ frame's corner.
  for (size_t f = 0; f < 22; ++f) {
    const Mesh obj = read_mesh(format_pattern(path("out/f_%02d.obj"), int(f)));
    const Mesh& glb = back.frames[f];
    ASSERT_EQ(obj.positions.size(), 290u);
    ASSERT_EQ(obj.face_texcoords.size(), obj.faces.size()) << f;
    EXPECT_GT(glb.positions.size(), obj.positions.size()) << f;
    ASSERT_EQ(glb.faces.size(), obj.faces.size()) << f;
    ASSERT_EQ(glb.face_texcoords.size(), glb.faces.size()) << f;
    double worst = 0, worst_uv = 0;
    for (size_t t = 0; t < obj.faces.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        for (int a = 0; a < 3; ++a)
          worst = std::max(worst, std::fabs(obj.positions[obj.faces[t][k]][a] - glb.positions[glb.faces[t][k]][a]));
        for (int a = 0; a < 2; ++a)
          worst_uv = std::max(worst_uv, std::fabs(obj.texcoords[obj.face_texcoords[t][k]][a] -
                                                  glb.texcoords[glb.face_texcoords[t][k]][a]));
      }
    EXPECT_LT(worst, 2e-5) << f;
    EXPECT_LT(worst_uv, 1e-6) << f;  // float rounding
  }
  // Unwelded: the file's 1728 vertices and its own faces again.
  r = run(kDecoder + " " + path("fox.d3dmc") + " -q --unweld " + path("fox.weld") + " -o " + path("raw/f_%02d.ply"));
  ASSERT_EQ(0, r.status) << r.output;
  const Mesh raw = read_mesh(path("raw/f_05.ply"));
  EXPECT_EQ(1728u, raw.positions.size());
  EXPECT_EQ(read_weld_map(path("fox.weld")).faces, raw.faces);
  // And as OBJ with the texture coordinates: each of the file's vertices has one TEXCOORD_0, which
  // every corner of it has again, within half a step of the 16-bit lattice.
  r = run(kDecoder + " " + path("fox.d3dmc") + " -q --unweld " + path("fox.weld") + " -o " + path("raw/f_%02d.obj"));
  ASSERT_EQ(0, r.status) << r.output;
  const Mesh raw_obj = read_mesh(path("raw/f_03.obj"));
  ASSERT_EQ(raw_obj.faces, raw.faces);
  ASSERT_EQ(raw_obj.face_texcoords.size(), raw_obj.faces.size());
  AnimationOptions unwelded;
  unwelded.weld = false;
  const Mesh file = read_gltf(kData + "/Fox.glb", unwelded).frames.front();
  ASSERT_EQ(file.texcoords.size(), 1728u);
  double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
  for (const auto& uv : file.texcoords)
    for (int c = 0; c < 2; ++c) lo[c] = std::min(lo[c], uv[c]), hi[c] = std::max(hi[c], uv[c]);
  const double step = std::max(hi[0] - lo[0], hi[1] - lo[1]) / 65535.0;
  double worst = 0;
  for (size_t t = 0; t < raw_obj.faces.size(); ++t)
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 2; ++c)
        worst = std::max(worst, std::fabs(raw_obj.texcoords[raw_obj.face_texcoords[t][k]][c] -
                                          file.texcoords[raw_obj.faces[t][k]][c]));
  EXPECT_LE(worst, 0.5 * step * (1 + 1e-6));
}

TEST_F(CliFormats, GltfTexCoordsComeBackPerCornerWithinHalfAStep) {
  // The Fox's TEXCOORD_0 per vertex of the file, per corner once welded: decoded, every corner of
  // the file's faces has its texture coordinate within half a step of the 16-bit lattice.
  auto r = run(kEncoder + " " + kData + "/Fox.glb --clip Walk -o " + path("fox.d3dmc") + " --mode direct -q");
  ASSERT_EQ(0, r.status) << r.output;
  r = run(std::string(D3DMC_BINARY_DIR) + "/decoder/d3dmc-info " + path("fox.d3dmc"));
  EXPECT_TRUE(contains(r.output, "version 1.8")) << r.output;
  EXPECT_TRUE(contains(r.output, "texture coords:  per face corner with every I-mesh")) << r.output;
  r = run(kDecoder + " " + path("fox.d3dmc") + " --verify -q -o " + path("out/f_%02d.obj"));
  ASSERT_EQ(0, r.status) << r.output;
  AnimationOptions raw_options;
  raw_options.weld = false;
  const Animation raw = read_gltf(kData + "/Fox.glb", raw_options);
  const Mesh& file = raw.frames.front();
  ASSERT_EQ(file.texcoords.size(), 1728u);
  const Animation welded = read_gltf(kData + "/Fox.glb", AnimationOptions{});
  ASSERT_FALSE(welded.weld.empty());
  const Mesh obj = read_mesh(path("out/f_00.obj"));
  ASSERT_EQ(obj.face_texcoords.size(), obj.faces.size());
  double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
  for (const auto& uv : file.texcoords)
    for (int c = 0; c < 2; ++c) lo[c] = std::min(lo[c], uv[c]), hi[c] = std::max(hi[c], uv[c]);
  const double step = std::max(hi[0] - lo[0], hi[1] - lo[1]) / 65535.0;
  std::map<std::array<uint32_t, 3>, size_t> obj_face;
  for (size_t t = 0; t < obj.faces.size(); ++t) obj_face[obj.faces[t]] = t;
  double worst = 0;
  size_t matched = 0;
  for (const auto& face : welded.weld.faces) {
    const std::array<uint32_t, 3> w{welded.weld.welded[face[0]], welded.weld.welded[face[1]], welded.weld.welded[face[2]]};
    for (int r0 = 0; r0 < 3; ++r0) {
      const auto it = obj_face.find({w[r0], w[(r0 + 1) % 3], w[(r0 + 2) % 3]});
      if (it == obj_face.end()) continue;
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 2; ++c)
          worst = std::max(worst, std::fabs(file.texcoords[face[(r0 + k) % 3]][c] -
                                            obj.texcoords[obj.face_texcoords[it->second][k]][c]));
      ++matched;
      break;
    }
  }
  EXPECT_EQ(matched, obj.faces.size());
  EXPECT_LE(worst, 0.5 * step * (1 + 1e-6));
  EXPECT_GT(worst, 0.0);
}

TEST_F(CliFormats, Md2AndPointCacheInput) {
  auto r = run(kEncoder + " " + kData + "/faerie.md2 -o " + path("faerie.d3dmc") + " --mode direct -q");
  ASSERT_EQ(0, r.status) << r.output;
  r = run(kDecoder + " " + path("faerie.d3dmc") + " --verify");
  EXPECT_TRUE(contains(r.output, "198 frames")) << r.output;
  // The sample as a point cache over its first frame.
  r = run(kEncoder + " " + kSample + " -o " + path("fox.d3dmc") + " --mode direct -q");
  ASSERT_EQ(0, r.status) << r.output;
  ASSERT_EQ(0, run(kDecoder + " " + path("fox.d3dmc") + " -q -o " + path("fox.pc2")).status);
  r = run(kEncoder + " " + path("fox.pc2") + " -o " + path("cache.d3dmc") + " --mode direct -q");
  EXPECT_EQ(1, r.status);
  EXPECT_TRUE(contains(r.output, "--base")) << r.output;
  r = run(kEncoder + " " + path("fox.pc2") + " --base " + kSample + "/frame_0000.obj -o " + path("cache.d3dmc") +
          " --mode direct -q");
  ASSERT_EQ(0, r.status) << r.output;
  r = run(kDecoder + " " + path("cache.d3dmc") + " --verify");
  EXPECT_TRUE(contains(r.output, "22 frames")) << r.output;
}

TEST_F(CliFormats, FolderFramesAreNumberedAlikeAndTheRestIsNamed) {
  fs::create_directories(path("in"));
  for (int i = 0; i < 3; ++i)
    fs::copy_file(format_pattern(kSample + "/frame_%04d.obj", i), path("in/frame_000" + std::to_string(i) + ".obj"));
  fs::copy_file(kSample + "/frame_0010.obj", path("in/head-reference.obj"));
  auto r = run(kEncoder + " " + path("in") + " -o " + path("s.d3dmc") + " --mode direct -v");
  ASSERT_EQ(0, r.status) << r.output;
  EXPECT_TRUE(contains(r.output, "skipped " + path("in/head-reference.obj") + ": has no frame number")) << r.output;
  EXPECT_TRUE(contains(r.output, "read " + path("in/frame_0002.obj"))) << r.output;
  EXPECT_FALSE(contains(r.output, "read " + path("in/head-reference.obj"))) << r.output;
  r = run(kDecoder + " " + path("s.d3dmc"));
  EXPECT_TRUE(contains(r.output, "3 frames")) << r.output;
  // A frame of another mesh is named where it starts a new group of meshes.
  Mesh other = read_mesh(path("in/frame_0001.obj"));
  other.positions.push_back({0, 0, 0});
  write_mesh(path("in/frame_0001.obj"), other);
  r = run(kEncoder + " " + path("in") + " -o " + path("t.d3dmc") + " --mode direct");
  ASSERT_EQ(0, r.status) << r.output;
  EXPECT_TRUE(contains(r.output, path("in/frame_0001.obj") + ": 291 vertices where " + path("in/frame_0000.obj") + " has 290"))
      << r.output;
}

TEST_F(CliFormats, OutputEncodingsByExtensionAndOption) {
  ASSERT_EQ(0, run(kEncoder + " " + kSample + " -o " + path("s.d3dmc") + " --mode direct -q").status);
  auto r = run(kDecoder + " " + path("s.d3dmc") + " -q --ply ascii --normals -o " + path("a/f_%02d.ply"));
  ASSERT_EQ(0, r.status) << r.output;
  std::ifstream in(path("a/f_03.ply"));
  std::string first, second;
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_EQ("format ascii 1.0", second);
  ASSERT_EQ(0, run(kDecoder + " " + path("s.d3dmc") + " -q -o " + path("b/f_%02d.ply")).status);
  EXPECT_EQ(read_mesh(path("a/f_03.ply")).positions, read_mesh(path("b/f_03.ply")).positions);
  // Usage errors, before anything is read.
  r = run(kDecoder + " " + path("s.d3dmc") + " --ply ascii -o " + path("c/f_%02d.obj"));
  EXPECT_EQ(2, r.status);
  EXPECT_TRUE(contains(r.output, "--ply is for PLY frames")) << r.output;
  r = run(kDecoder + " " + path("s.d3dmc") + " --ply half -o " + path("c/f_%02d.ply"));
  EXPECT_EQ(2, r.status);
  r = run(kEncoder + " " + kSample + " --clip Walk -o " + path("x.d3dmc"));
  EXPECT_EQ(2, r.status);
  EXPECT_TRUE(contains(r.output, "--clip is for an input baked at --fps")) << r.output;
  EXPECT_FALSE(fs::exists(path("c")));
  // One file of all frames, in its own format.
  ASSERT_EQ(0, run(kDecoder + " " + path("s.d3dmc") + " -q -o " + path("s.mdd")).status);
  AnimationOptions options;
  options.base_mesh = kSample + "/frame_0000.obj";
  const Animation mdd = read_animation(path("s.mdd"), options);
  ASSERT_EQ(22u, mdd.times.size());
  EXPECT_NEAR(21.0 / 30.0, mdd.times.back(), 1e-6);
  // VRML out and in again: its key times become the mesh times.
  ASSERT_EQ(0, run(kDecoder + " " + path("s.d3dmc") + " -q -o " + path("s.wrl")).status);
  r = run(kEncoder + " " + path("s.wrl") + " --fps 60 -o " + path("w.d3dmc") + " --mode direct -q");
  ASSERT_EQ(0, r.status) << r.output;
  r = run(kDecoder + " " + path("w.d3dmc"));
  EXPECT_TRUE(contains(r.output, "frame     21  time         42")) << r.output;
}

}  // namespace
