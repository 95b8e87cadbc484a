// Tests of the Assimp reader on real files: Assimp's own test models (Debian's
// assimp-testmodels, found at configure time, D3DMC_ASSIMP_MODELS). For each format the reader
// takes with an animated model in that package (Collada, FBX, DirectX), the frame count that the
// file's keys give at the chosen rate, the vertex and face counts, motion between frames of a
// plausible size, the clips by name and index and the error of an unknown one; for the formats
// whose models there do not animate (SMD, MD5, MilkShape, Blitz3D) or are broken, the errors,
// and the MD5 mesh with an .md5anim written here;
// the one morph-target animation (glTF, through Assimp's morph channels) against the project's
// own glTF bake; and the encoder and decoder on an FBX file.
#include "meshio_test_util.h"
#include "animation_io.h"
#include "mesh_io.h"
#include "run_command.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace d3dmc::meshio;

using d3dmc::test::contains;
using d3dmc::test::error_of;
using Vec3 = std::array<double, 3>;

namespace {

std::string model(const std::string& name) { return std::string(D3DMC_ASSIMP_MODELS) + "/" + name; }

AnimationOptions at_rate(double fps, const std::string& clip = "") {
  AnimationOptions options;
  options.fps = fps;
  options.clip = clip;
  return options;
}

double distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// How the frames move, against the first frame's bounding-box diagonal.
struct Motion {
  double diagonal = 0;
  double largest_step = 0;        // the most a vertex moves from one frame to the next
  double largest_from_first = 0;  // the most a vertex is away from where it is in the first frame
  size_t still_steps = 0;         // steps from one frame to the next in which no vertex moves
};

Motion motion_of(const Animation& animation) {
  Motion m;
  Vec3 low{INFINITY, INFINITY, INFINITY}, high{-INFINITY, -INFINITY, -INFINITY};
  for (const Vec3& p : animation.frames.at(0).positions)
    for (size_t a = 0; a < 3; ++a) {
      low[a] = std::min(low[a], p[a]);
      high[a] = std::max(high[a], p[a]);
    }
  m.diagonal = distance(low, high);
  for (size_t f = 1; f < animation.frames.size(); ++f) {
    double step = 0;
    for (size_t v = 0; v < animation.frames[f].positions.size(); ++v) {
      step = std::max(step, distance(animation.frames[f].positions[v], animation.frames[f - 1].positions[v]));
      m.largest_from_first = std::max(m.largest_from_first, distance(animation.frames[f].positions[v], animation.frames[0].positions[v]));
    }
    m.largest_step = std::max(m.largest_step, step);
    if (step == 0) ++m.still_steps;
  }
  return m;
}

double worst_difference(const std::vector<Mesh>& a, const std::vector<Mesh>& b) {
  if (a.size() != b.size()) return INFINITY;
  double worst = 0;
  for (size_t f = 0; f < a.size(); ++f) {
    if (a[f].positions.size() != b[f].positions.size()) return INFINITY;
    for (size_t v = 0; v < a[f].positions.size(); ++v) worst = std::max(worst, distance(a[f].positions[v], b[f].positions[v]));
  }
  return worst;
}

// The frame count, the frame times (`first` to `first` + (count - 1) / fps), the mesh's size and
// that every step moves the mesh, by at most `step` of its diagonal, and the clip by at least
// `travel` of it.
void expect_frames(const Animation& animation, size_t frames, double fps, double first, size_t vertices, size_t faces,
                   double step, double travel, const std::string& what) {
  ASSERT_EQ(frames, animation.frames.size()) << what;
  ASSERT_EQ(frames, animation.times.size()) << what;
  EXPECT_NEAR(first, animation.times.front(), 1e-6) << what;
  EXPECT_NEAR(first + double(frames - 1) / fps, animation.times.back(), 1e-6) << what;
  EXPECT_EQ(vertices, animation.frames[0].positions.size()) << what;
  EXPECT_EQ(faces, animation.frames[0].faces.size()) << what;
  for (const Mesh& frame : animation.frames) ASSERT_EQ(animation.frames[0].faces, frame.faces) << what;
  const Motion m = motion_of(animation);
  EXPECT_EQ(0u, m.still_steps) << what;
  EXPECT_GT(m.largest_step, 0.0) << what;
  EXPECT_LT(m.largest_step, step * m.diagonal) << what;
  EXPECT_GT(m.largest_from_first, travel * m.diagonal) << what;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(D3DMC_BINARY_DIR) / "assimp_models_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST(AssimpModels, ColladaSkinnedBoxHasTheFramesOfItsKeys) {
  // Blender's frames 1 to 40 at 24 fps: keys from 1/24 s to 40/24 s on the box's one bone.
  const std::string file = model("Collada/box_nested_animation.dae");
  expect_frames(read_animation(file, at_rate(24)), 40, 24, 1.0 / 24, 8, 12, 0.2, 0.3, "24 fps");
  // At 30 fps over the same 1.625 s: 49 frames.
  const Animation animation = read_animation(file, at_rate(30));
  expect_frames(animation, 49, 30, 1.0 / 24, 8, 12, 0.2, 0.3, "30 fps");
  EXPECT_EQ(0.0, worst_difference(animation.frames, read_animation(file, at_rate(30, "Armature")).frames));
  EXPECT_EQ(0.0, worst_difference(animation.frames, read_animation(file, at_rate(30, "0")).frames));
  const std::string message = error_of([&] { read_animation(file, at_rate(30, "Walk")); });
  EXPECT_TRUE(contains(message, file + ": no animation 'Walk' (it has 0 'Armature')")) << message;
}

TEST(AssimpModels, ColladaNestedFullTurnsBetweenKeysAreKept) {
  // 64 boxes, each the child of the one before and all turning about the origin's z axis (the
  // file's up axis, y once Assimp has turned the scene y up), each by 360 degrees from its parent
  // between two keys (1080 and 1440 degrees) at 0.0333 s and 11.9667 s. Box k then turns by k
  // times the angle of the first: the last, 64 turns.
  const std::string file = model("Collada/anims_with_full_rotations_between_keys.DAE");
  AnimationOptions options = at_rate(30);
  options.weld = false;
  const Animation animation = read_animation(file, options);
  ASSERT_EQ(359u, animation.frames.size());
  ASSERT_EQ(64u * 24, animation.frames[0].positions.size());
  EXPECT_EQ(64u * 12, animation.frames[0].faces.size());
  const double t0 = 1.0 / 30, t1 = 359.0 / 30;
  EXPECT_NEAR(t0, animation.times.front(), 1e-6);
  EXPECT_NEAR(t1, animation.times.back(), 1e-6);
  double worst = 0;
  for (size_t f = 0; f < animation.frames.size(); ++f) {
    const double turn = 2 * M_PI * (animation.times[f] - t0) / (t1 - t0);
    for (size_t v = 0; v < animation.frames[f].positions.size(); ++v) {
      const double angle = double(v / 24 + 1) * turn;
      const Vec3& p = animation.frames[0].positions[v];
      const Vec3 expected{std::cos(angle) * p[0] + std::sin(angle) * p[2], p[1], -std::sin(angle) * p[0] + std::cos(angle) * p[2]};
      worst = std::max(worst, distance(expected, animation.frames[f].positions[v]));
    }
  }
  // The scene is 240 units across; the keys are floats, and the last box 64 of them composed.
  EXPECT_LT(worst, 0.05);
  EXPECT_GT(motion_of(animation).largest_from_first, 200.0);
}

TEST(AssimpModels, FbxSkinsHaveTheFramesOfTheirKeys) {
  // Keys on frames 0 to 39 at the file's 25 fps.
  const std::string bones = model("FBX/huesitos.fbx");
  expect_frames(read_animation(bones, at_rate(25)), 40, 25, 0, 62, 120, 0.2, 0.3, "huesitos at 25 fps");
  expect_frames(read_animation(bones, at_rate(30)), 47, 30, 0, 62, 120, 0.2, 0.3, "huesitos at 30 fps");
  // Keys on frames 0 to 20 at 24 fps.
  const std::string skeleton = model("FBX/animation_with_skeleton.fbx");
  const Animation animation = read_animation(skeleton, at_rate(24));
  expect_frames(animation, 21, 24, 0, 1058, 2112, 0.02, 0.02, "animation_with_skeleton at 24 fps");
  EXPECT_EQ(0.0, worst_difference(animation.frames, read_animation(skeleton, at_rate(24, "Armature|ArmatureAction")).frames));
  const std::string message = error_of([&] { read_animation(skeleton, at_rate(24, "1")); });
  EXPECT_TRUE(contains(message, skeleton + ": no animation '1' (it has 0 'Armature|ArmatureAction')")) << message;
}

TEST(AssimpModels, DirectXSkinsAndTheirClips) {
  // Three clips at 4800 ticks per second: Wuson_Run 4640 ticks, Wuson_Walk 17280, Wuson_Bind one pose.
  const std::string wuson = model("X/Testwuson.X");
  const Animation run = read_animation(wuson, at_rate(30));
  expect_frames(run, 30, 30, 0, 2124, 3732, 0.1, 0.2, "Wuson_Run");
  EXPECT_EQ(0.0, worst_difference(run.frames, read_animation(wuson, at_rate(30, "Wuson_Run")).frames));
  const Animation walk = read_animation(wuson, at_rate(30, "Wuson_Walk"));
  expect_frames(walk, 109, 30, 0, 2124, 3732, 0.1, 0.2, "Wuson_Walk");
  EXPECT_EQ(0.0, worst_difference(walk.frames, read_animation(wuson, at_rate(30, "1")).frames));
  EXPECT_GT(worst_difference({run.frames[10]}, {walk.frames[10]}), 0.01);
  std::string message = error_of([&] { read_animation(wuson, at_rate(30, "Wuson_Swim")); });
  EXPECT_TRUE(contains(message, wuson + ": no animation 'Wuson_Swim' (it has 0 'Wuson_Run', 1 'Wuson_Walk', 2 'Wuson_Bind')"))
      << message;
  message = error_of([&] { read_animation(wuson, at_rate(30, "Wuson_Bind")); });
  EXPECT_TRUE(contains(message, wuson + ": clip 2 'Wuson_Bind' is a single pose (every key at 0 s): nothing moves; "
                                        "the clips that move: 0 'Wuson_Run', 1 'Wuson_Walk'"))
      << message;
  // 15840 ticks at 4800 per second: 3.3 s.
  expect_frames(read_animation(model("X/BCN_Epileptic.X"), at_rate(30)), 100, 30, 0, 2632, 5126, 0.1, 0.3, "BCN_Epileptic");
  // Its skin weighs vertices to joints (joint3, joint4) that its frame hierarchy does not have.
  const std::string broken = model("X/anim_test.x");
  message = error_of([&] { read_animation(broken); });
  EXPECT_TRUE(contains(message, broken + ": mesh 'pCylinder1' has bone 'joint3', which is no node of the scene")) << message;
}

TEST(AssimpModels, FilesThatDoNotMoveAreErrorsThatSaySo) {
  // A reference SMD: its skeleton's one pose.
  std::string message = error_of([&] { read_animation(model("SMD/WusonSMD.smd")); });
  EXPECT_TRUE(contains(message, model("SMD/WusonSMD.smd") + ": clip 0 'animation 0' is a single pose")) << message;
  EXPECT_TRUE(contains(message, "OBJ or PLY")) << message;
  for (const std::string name : {"MS3D/Wuson.ms3d", "B3D/WusonBlitz.b3d"}) {
    message = error_of([&] { read_animation(model(name)); });
    EXPECT_TRUE(contains(message, model(name) + ": has no animation")) << message;
    EXPECT_TRUE(contains(message, "OBJ or PLY")) << message;
  }
  // An MD5 mesh without its .md5anim: the file it would be read from is named.
  const std::string md5 = model("MD5/SimpleCube.md5mesh");
  message = error_of([&] { read_animation(md5); });
  EXPECT_TRUE(contains(message, md5 + ": has no animation: an MD5 mesh's animation is read from " + model("MD5/SimpleCube.md5anim") +
                                    " beside it, which does not exist"))
      << message;
  // With a broken .md5anim beside it, Assimp's error is said to be about the two.
  const fs::path dir = scratch("md5");
  fs::copy_file(md5, dir / "SimpleCube.md5mesh");
  std::ofstream(dir / "SimpleCube.md5anim") << "no MD5 animation\n";
  message = error_of([&] { read_animation((dir / "SimpleCube.md5mesh").string()); });
  EXPECT_TRUE(contains(message, (dir / "SimpleCube.md5mesh").string() + ": Assimp cannot read it (with " +
                                    (dir / "SimpleCube.md5anim").string() + " beside it): "))
      << message;
}

// An .md5anim for the package's SimpleCube.md5mesh (which comes without one): `frames` frames
// at 24 fps moving joint1 along its parent's x axis by 2.5 units a frame from the base frame.
std::string simple_cube_anim(int frames) {
  std::string s = "MD5Version 10\ncommandline \"\"\n\nnumFrames " + std::to_string(frames) +
                  "\nnumJoints 3\nframeRate 24\nnumAnimatedComponents 1\n\n"
                  "hierarchy {\n\t\"origin\" -1 0 0\n\t\"root\" 0 0 0\n\t\"joint1\" 1 1 0\n}\n\nbounds {\n";
  for (int f = 0; f < frames; ++f) s += "\t( -64 -64 -64 ) ( 64 64 64 )\n";
  s += "}\n\nbaseframe {\n\t( 0 0 0 ) ( 0 0 0 )\n\t( 0 0 0 ) ( -0.5001951456 0.4998047054 -0.4998047054 )\n"
       "\t( 0.0249728262 0.0000019062 31.9803333282 ) ( -0.7071067691 0.0000000527 0.0000000105 )\n}\n";
  for (int f = 0; f < frames; ++f) s += "\nframe " + std::to_string(f) + " {\n\t" + std::to_string(0.0249728262 + 2.5 * f) + "\n}\n";
  return s;
}

TEST(AssimpModels, Md5MeshWithItsAnimationBesideIt) {
  // The cube's 8 corners are weighed to joint1 by 0.5 or about 0.261 (the rest to root): moving
  // joint1 by a vector moves each corner by its weight times that vector.
  const fs::path dir = scratch("md5anim");
  fs::copy_file(model("MD5/SimpleCube.md5mesh"), dir / "SimpleCube.md5mesh");
  std::ofstream(dir / "SimpleCube.md5anim") << simple_cube_anim(5);
  const std::string file = (dir / "SimpleCube.md5mesh").string();
  for (const double fps : {24.0, 48.0}) {
    const Animation animation = read_animation(file, at_rate(fps));
    const size_t frames = fps == 24 ? 5 : 9;
    expect_frames(animation, frames, fps, 0, 8, 12, 0.02, 0.04, "SimpleCube at " + std::to_string(fps) + " fps");
    if (HasFailure()) return;
    const double per_frame = 2.5 * 24 / fps;  // joint1's travel from one frame to the next
    double least = INFINITY, most = 0;
    for (size_t v = 0; v < 8; ++v) {
      const Vec3& rest = animation.frames[0].positions[v];
      const Vec3& first = animation.frames[1].positions[v];
      const double weight = distance(first, rest) / per_frame;
      least = std::min(least, weight);
      most = std::max(most, weight);
      for (size_t f = 1; f < frames; ++f)
        for (size_t a = 0; a < 3; ++a)
          EXPECT_NEAR(rest[a] + double(f) * (first[a] - rest[a]), animation.frames[f].positions[v][a], 1e-4) << f << " " << v;
    }
    EXPECT_NEAR(0.5, most, 1e-4);
    EXPECT_NEAR(0.2612, least, 1e-3);
  }
}

TEST(AssimpModels, MorphTargetsOfARealFileFollowTheirChannel) {
  // The one morph animation among the models: two targets, their weights keyed over 4.2 s.
  // Assimp's aiAnimMesh targets and morph channel, baked here, against the glTF reader's bake.
  const std::string file = model("glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf");
  const Animation ours = read_gltf(file, at_rate(30));
  const Animation theirs = read_assimp(file, at_rate(30));
  expect_frames(theirs, 126, 30, 0, 8, 12, 0.1, 0.3, "AnimatedMorphCube");  // 4.2 s in floats: 125.99... frame steps
  EXPECT_LT(worst_difference(ours.frames, theirs.frames), 1e-5);  // floats, 2 units across
}

TEST(AssimpModels, TheEncoderAndDecoderTakeAnFbxFile) {
  using d3dmc::test::kDecoder;
  using d3dmc::test::kEncoder;
  using d3dmc::test::run;
  const fs::path dir = scratch("cli");
  const std::string file = model("FBX/huesitos.fbx");
  auto r = run(kEncoder + " '" + file + "' --fps 25 -v -o " + (dir / "bones.d3dmc").string());
  ASSERT_EQ(0, r.status) << r.output;
  EXPECT_TRUE(contains(r.output, "clip 0 'Armature|Action': 1.56 s from 0 s, 40 frames at 25 fps")) << r.output;
  EXPECT_TRUE(contains(r.output, "256 vertices welded by position to 62")) << r.output;
  r = run(kDecoder + " " + (dir / "bones.d3dmc").string() + " --verify -q -o " + (dir / "f_%02d.ply").string());
  ASSERT_EQ(0, r.status) << r.output;
  const Animation animation = read_animation(file, at_rate(25));
  std::vector<Mesh> decoded;
  for (int f = 0; f < 40; ++f) decoded.push_back(read_mesh(format_pattern((dir / "f_%02d.ply").string(), f)));
  EXPECT_EQ(animation.frames[0].faces.size(), decoded[0].faces.size());
  // Quantized: within a hundredth of the model's size.
  EXPECT_LT(worst_difference(animation.frames, decoded), 0.01 * motion_of(animation).diagonal);
}
