// Tests of the Assimp reader: a skinned Collada file written here whose frames are computed by
// hand, the Fox glTF baked through Assimp against the project's own glTF bake, the same
// animation exported to Collada and FBX by Assimp and read back, morph targets, the encoder on
// a Collada file, and the errors. assimp_models_test.cpp reads Assimp's own test models.
#include "meshio_test_util.h"
#include "animation_io.h"
#include "mesh_io.h"
#include "run_command.h"

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

namespace fs = std::filesystem;
using namespace d3dmc::meshio;

using d3dmc::test::contains;
using d3dmc::test::error_of;

namespace {

const std::string kFox = std::string(D3DMC_SOURCE_DIR) + "/tests/data/Fox.glb";

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(D3DMC_BINARY_DIR) / "assimp_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

double worst_difference(const std::vector<Mesh>& a, const std::vector<Mesh>& b) {
  if (a.size() != b.size()) return INFINITY;
  double worst = 0;
  for (size_t f = 0; f < a.size(); ++f) {
    if (a[f].positions.size() != b[f].positions.size()) return INFINITY;
    for (size_t v = 0; v < a[f].positions.size(); ++v)
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(a[f].positions[v][c] - b[f].positions[v][c]));
  }
  return worst;
}

// Two bones: B0 at the origin, B1 at (1, 0, 0) turning about z from 0 to 90 degrees in 1 s.
// Two triangles over four vertices: (0,0,0) and (1,-1,0) on B0, (2,0,0) on B1, (1,1,0) half
// on each. Collada's loader gives every corner a vertex of its own: 6, welded back to 4.
std::string skinned_collada(bool animated) {
  const std::string source = [] {
    auto accessor = [](const std::string& array, int count, int stride, const std::string& param) {
      return "<technique_common><accessor source=\"#" + array + "\" count=\"" + std::to_string(count) + "\" stride=\"" +
             std::to_string(stride) + "\">" + param + "</accessor></technique_common>";
    };
    std::string s;
    s += "<library_geometries><geometry id=\"geom\" name=\"geom\"><mesh>"
         "<source id=\"pos\"><float_array id=\"pos-array\" count=\"12\">0 0 0  2 0 0  1 1 0  1 -1 0</float_array>" +
         accessor("pos-array", 4, 3, "<param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/>") +
         "</source><vertices id=\"verts\"><input semantic=\"POSITION\" source=\"#pos\"/></vertices>"
         "<triangles count=\"2\"><input semantic=\"VERTEX\" source=\"#verts\" offset=\"0\"/><p>0 1 2 0 3 1</p></triangles>"
         "</mesh></geometry></library_geometries>";
    s += "<library_controllers><controller id=\"skin\"><skin source=\"#geom\">"
         "<bind_shape_matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</bind_shape_matrix>"
         "<source id=\"joints\"><Name_array id=\"joints-array\" count=\"2\">B0 B1</Name_array>" +
         accessor("joints-array", 2, 1, "<param name=\"JOINT\" type=\"name\"/>") +
         "</source><source id=\"binds\"><float_array id=\"binds-array\" count=\"32\">"
         "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1  1 0 0 -1 0 1 0 0 0 0 1 0 0 0 0 1</float_array>" +
         accessor("binds-array", 2, 16, "<param name=\"TRANSFORM\" type=\"float4x4\"/>") +
         "</source><source id=\"weights\"><float_array id=\"weights-array\" count=\"3\">1 0.5 0.5</float_array>" +
         accessor("weights-array", 3, 1, "<param name=\"WEIGHT\" type=\"float\"/>") +
         "</source><joints><input semantic=\"JOINT\" source=\"#joints\"/><input semantic=\"INV_BIND_MATRIX\" source=\"#binds\"/></joints>"
         "<vertex_weights count=\"4\"><input semantic=\"JOINT\" source=\"#joints\" offset=\"0\"/>"
         "<input semantic=\"WEIGHT\" source=\"#weights\" offset=\"1\"/><vcount>1 1 2 1</vcount>"
         "<v>0 0  1 0  0 1 1 2  0 0</v></vertex_weights></skin></controller></library_controllers>";
    return s;
  }();
  std::string animation;
  if (animated)
    animation =
        "<library_animations><animation id=\"bend\" name=\"bend\">"
        "<source id=\"t\"><float_array id=\"t-array\" count=\"2\">0 1</float_array><technique_common>"
        "<accessor source=\"#t-array\" count=\"2\" stride=\"1\"><param name=\"TIME\" type=\"float\"/></accessor></technique_common></source>"
        "<source id=\"a\"><float_array id=\"a-array\" count=\"2\">0 90</float_array><technique_common>"
        "<accessor source=\"#a-array\" count=\"2\" stride=\"1\"><param name=\"ANGLE\" type=\"float\"/></accessor></technique_common></source>"
        "<source id=\"i\"><Name_array id=\"i-array\" count=\"2\">LINEAR LINEAR</Name_array><technique_common>"
        "<accessor source=\"#i-array\" count=\"2\" stride=\"1\"><param name=\"INTERPOLATION\" type=\"name\"/></accessor></technique_common></source>"
        "<sampler id=\"s\"><input semantic=\"INPUT\" source=\"#t\"/><input semantic=\"OUTPUT\" source=\"#a\"/>"
        "<input semantic=\"INTERPOLATION\" source=\"#i\"/></sampler><channel source=\"#s\" target=\"B1/rotZ.ANGLE\"/>"
        "</animation></library_animations>";
  return "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
         "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
         "<asset><unit name=\"meter\" meter=\"1\"/><up_axis>Y_UP</up_axis></asset>\n" +
         source + "\n" + animation +
         "\n<library_visual_scenes><visual_scene id=\"scene\" name=\"scene\">"
         "<node id=\"B0\" sid=\"B0\" name=\"B0\" type=\"JOINT\">"
         "<node id=\"B1\" sid=\"B1\" name=\"B1\" type=\"JOINT\"><translate sid=\"location\">1 0 0</translate>"
         "<rotate sid=\"rotZ\">0 0 1 0</rotate></node></node>"
         "<node id=\"Body\" name=\"Body\"><instance_controller url=\"#skin\"><skeleton>#B0</skeleton></instance_controller></node>"
         "</visual_scene></library_visual_scenes>\n"
         "<scene><instance_visual_scene url=\"#scene\"/></scene>\n</COLLADA>\n";
}

// Where vertex `corner` of the hand-made skin is with B1 turned by `angle` radians.
std::array<double, 3> expected_skin(int corner, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  switch (corner) {
    case 0: return {0, 0, 0};
    case 1: return {1 + c, s, 0};                                  // (1,0,0) from B1's pivot, turned
    case 2: return {0.5 * 1 + 0.5 * (1 - s), 0.5 * 1 + 0.5 * c, 0};  // (0,1,0) from the pivot, half
    default: return {1, -1, 0};
  }
}

// Fox's Walk written by Assimp's exporter in `format`.
void export_fox_walk(const std::string& format, const fs::path& file) {
  Assimp::Importer importer;
  ASSERT_NE(nullptr, importer.ReadFile(kFox, 0)) << importer.GetErrorString();
  // Assimp's Collada exporter writes one clip soundly (with several, their sources collide):
  // the scene keeps Walk alone.
  aiScene* scene = importer.GetOrphanedScene();
  ASSERT_EQ(3u, scene->mNumAnimations);
  for (unsigned a = 0; a < scene->mNumAnimations; ++a)
    if (std::string(scene->mAnimations[a]->mName.C_Str()) == "Walk") std::swap(scene->mAnimations[0], scene->mAnimations[a]);
  ASSERT_STREQ("Walk", scene->mAnimations[0]->mName.C_Str());
  for (unsigned a = 1; a < scene->mNumAnimations; ++a) delete scene->mAnimations[a];
  scene->mNumAnimations = 1;
  // It also writes a channel's keys only when its positions, rotations and scales are keyed
  // alike: a constant (one key) is repeated at the times of the others. And it writes key times
  // as they are, in ticks, where Collada has seconds: they are turned to seconds first.
  aiAnimation& walk = *scene->mAnimations[0];
  const double tick = 1 / walk.mTicksPerSecond;
  walk.mTicksPerSecond = 1;
  walk.mDuration *= tick;
  for (unsigned c = 0; c < walk.mNumChannels; ++c) {
    aiNodeAnim& channel = *walk.mChannels[c];
    const unsigned keys = std::max({channel.mNumPositionKeys, channel.mNumRotationKeys, channel.mNumScalingKeys});
    ASSERT_EQ(keys, channel.mNumRotationKeys) << channel.mNodeName.C_Str();
    for (unsigned k = 0; k < channel.mNumPositionKeys; ++k) channel.mPositionKeys[k].mTime *= tick;
    for (unsigned k = 0; k < channel.mNumRotationKeys; ++k) channel.mRotationKeys[k].mTime *= tick;
    for (unsigned k = 0; k < channel.mNumScalingKeys; ++k) channel.mScalingKeys[k].mTime *= tick;
    auto widen = [&](aiVectorKey*& array, unsigned& count) {
      if (count == keys) return;
      ASSERT_EQ(1u, count) << channel.mNodeName.C_Str();
      aiVectorKey* wide = new aiVectorKey[keys];
      for (unsigned k = 0; k < keys; ++k) wide[k] = aiVectorKey(channel.mRotationKeys[k].mTime, array[0].mValue);
      delete[] array;
      array = wide;
      count = keys;
    };
    widen(channel.mPositionKeys, channel.mNumPositionKeys);
    widen(channel.mScalingKeys, channel.mNumScalingKeys);
    for (unsigned k = 0; k < keys; ++k) {
      ASSERT_EQ(channel.mRotationKeys[k].mTime, channel.mPositionKeys[k].mTime) << channel.mNodeName.C_Str();
      ASSERT_EQ(channel.mRotationKeys[k].mTime, channel.mScalingKeys[k].mTime) << channel.mNodeName.C_Str();
    }
  }
  Assimp::Exporter exporter;
  const aiReturn exported = exporter.Export(scene, format, file.string());
  delete scene;
  ASSERT_EQ(AI_SUCCESS, exported) << exporter.GetErrorString();
}

}  // namespace

TEST(Assimp, HandWrittenColladaSkinBakesToTheComputedFrames) {
  const fs::path dir = scratch("skin");
  write_text(dir / "bend.dae", skinned_collada(true));
  AnimationOptions options;
  options.fps = 4;
  const Animation animation = read_animation((dir / "bend.dae").string(), options);
  ASSERT_EQ(5u, animation.frames.size());
  ASSERT_EQ(5u, animation.times.size());
  EXPECT_DOUBLE_EQ(1.0, animation.times.back());
  ASSERT_EQ(4u, animation.frames[0].positions.size());  // 6 corners welded to 4 vertices
  EXPECT_EQ(2u, animation.frames[0].faces.size());
  EXPECT_FALSE(animation.weld.empty());
  // Which welded vertex is which corner: by the rest pose.
  for (size_t f = 0; f < 5; ++f) {
    const double angle = M_PI / 2 * double(f) / 4;
    for (size_t v = 0; v < 4; ++v) {
      int corner = -1;
      for (int k = 0; k < 4; ++k)
        if (std::fabs(animation.frames[0].positions[v][0] - expected_skin(k, 0)[0]) < 1e-6 &&
            std::fabs(animation.frames[0].positions[v][1] - expected_skin(k, 0)[1]) < 1e-6)
          corner = k;
      ASSERT_GE(corner, 0) << "vertex " << v;
      const auto expected = expected_skin(corner, angle);
      for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(expected[size_t(a)], animation.frames[f].positions[v][size_t(a)], 1e-5) << "frame " << f << " vertex " << v;
    }
  }
  AnimationOptions raw = options;
  raw.weld = false;
  const Animation unwelded = read_assimp((dir / "bend.dae").string(), raw);
  EXPECT_EQ(6u, unwelded.frames[0].positions.size());
  EXPECT_TRUE(unwelded.weld.empty());
  for (size_t v = 0; v < 6; ++v)
    EXPECT_EQ(unweld(animation.frames[3], animation.weld).positions[v], unwelded.frames[3].positions[v]);
}

TEST(Assimp, TheEncoderTakesColladaWithTheBakingOptions) {
  using d3dmc::test::kDecoder;
  using d3dmc::test::kEncoder;
  using d3dmc::test::run;
  const fs::path dir = scratch("cli");
  write_text(dir / "bend.dae", skinned_collada(true));
  auto r = run(kEncoder + " " + (dir / "bend.dae").string() + " --fps 4 --clip 0 -v --weld-map " + (dir / "bend.weld").string() +
               " -o " + (dir / "bend.d3dmc").string());
  ASSERT_EQ(0, r.status) << r.output;
  EXPECT_TRUE(contains(r.output, "clip 0 '")) << r.output;
  EXPECT_TRUE(contains(r.output, "5 frames at 4 fps")) << r.output;
  EXPECT_TRUE(contains(r.output, "6 vertices welded by position to 4")) << r.output;
  r = run(kDecoder + " " + (dir / "bend.d3dmc").string() + " --verify -q -o " + (dir / "f_%02d.ply").string());
  ASSERT_EQ(0, r.status) << r.output;
  AnimationOptions options;
  options.fps = 4;
  const Animation animation = read_animation((dir / "bend.dae").string(), options);
  std::vector<Mesh> decoded;
  for (int f = 0; f < 5; ++f) decoded.push_back(read_mesh(format_pattern((dir / "f_%02d.ply").string(), f)));
  EXPECT_LT(worst_difference(animation.frames, decoded), 0.01);  // quantized; the model is 2 units across
  r = run(kEncoder + " " + (dir / "bend.dae").string() + " --clip Swim -o " + (dir / "swim.d3dmc").string());
  EXPECT_NE(0, r.status);
  EXPECT_TRUE(contains(r.output, "bend.dae: no animation 'Swim'")) << r.output;
}

TEST(Assimp, FoxThroughAssimpMatchesTheProjectsGltfBake) {
  // Assimp's glTF importer and the reader's skinning against the project's own glTF reader.
  for (const std::string clip : {"Walk", "Run"}) {
    AnimationOptions options;
    options.clip = clip;
    const Animation ours = read_gltf(kFox, options);
    const Animation theirs = read_assimp(kFox, options);
    ASSERT_EQ(ours.frames.size(), theirs.frames.size()) << clip;
    EXPECT_EQ(290u, theirs.frames[0].positions.size()) << clip;
    EXPECT_EQ(ours.frames[0].faces, theirs.frames[0].faces) << clip;
    EXPECT_LT(worst_difference(ours.frames, theirs.frames), 1e-3) << clip;  // about 150 units across
    for (size_t f = 0; f < ours.times.size(); ++f) EXPECT_NEAR(ours.times[f], theirs.times[f], 1e-9);
  }
}

TEST(Assimp, FoxExportedToColladaAndFbxReadsBackAsTheGltfBake) {
  // Walk's keys are 1/24 s apart. Collada keeps them and is compared between them too (30 fps).
  // The FBX round trip (rotations as Euler curves) adds keys to one leg between two of them,
  // where its rotation turns by about 180 degrees: FBX is compared at the keys (24 fps).
  const fs::path dir = scratch("fox");
  for (const auto& [format, name, fps] : {std::tuple<std::string, std::string, double>{"collada", "Fox.dae", 30}, {"fbxa", "Fox.fbx", 24}}) {
    AnimationOptions options;
    options.clip = "Walk";
    options.fps = fps;
    const Animation gltf = read_gltf(kFox, options);
    export_fox_walk(format, dir / name);
    if (HasFatalFailure()) return;
    options.clip.clear();  // its one clip
    const Animation back = read_animation((dir / name).string(), options);
    ASSERT_EQ(gltf.frames.size(), back.frames.size()) << name;
    EXPECT_EQ(290u, back.frames[0].positions.size()) << name;
    EXPECT_LT(worst_difference(gltf.frames, back.frames), 1e-3) << name;
  }
}

TEST(Assimp, MorphTargetsFollowTheClipsWeights) {
  // The glTF writer's morph animation (every later frame a target, its weight 1 at its time),
  // read by Assimp as aiAnimMesh targets and a morph channel: the frames come back.
  std::vector<Mesh> frames(6);
  std::vector<double> times;
  for (size_t f = 0; f < frames.size(); ++f) {
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x)
        frames[f].positions.push_back({x + 0.1 * std::sin(double(f + 1) * x), y + 0.05 * double(f * f), 0.2 * std::cos(double(f) + y)});
    for (uint32_t y = 0; y < 2; ++y)
      for (uint32_t x = 0; x < 2; ++x) {
        frames[f].faces.push_back({3 * y + x, 3 * y + x + 1, 3 * y + x + 4});
        frames[f].faces.push_back({3 * y + x, 3 * y + x + 4, 3 * y + x + 3});
      }
    times.push_back(double(f) / 30);
  }
  const fs::path dir = scratch("morph");
  write_animation((dir / "morph.glb").string(), frames, times);
  const Animation animation = read_assimp((dir / "morph.glb").string(), AnimationOptions{});
  ASSERT_EQ(frames.size(), animation.frames.size());
  EXPECT_EQ(frames[0].faces, animation.frames[0].faces);
  EXPECT_LT(worst_difference(frames, animation.frames), 1e-6);  // the writer's floats
}

TEST(Assimp, ClipsAreChosenByNameOrIndexAndAnUnknownOneIsNamed) {
  AnimationOptions by_index, by_name, unknown;
  by_index.clip = "2";
  by_name.clip = "Run";
  unknown.clip = "Swim";
  EXPECT_EQ(0.0, worst_difference(read_assimp(kFox, by_index).frames, read_assimp(kFox, by_name).frames));
  EXPECT_NE(read_assimp(kFox, AnimationOptions{}).frames.size(), read_assimp(kFox, by_name).frames.size());
  const std::string message = error_of([&] { read_assimp(kFox, unknown); });
  EXPECT_TRUE(contains(message, "Fox.glb")) << message;
  EXPECT_TRUE(contains(message, "'Swim'")) << message;
  EXPECT_TRUE(contains(message, "'Walk'")) << message;
}

TEST(Assimp, BadFilesAreNamedWithAssimpsReason) {
  const fs::path dir = scratch("errors");
  const std::string whole = skinned_collada(true);
  write_text(dir / "cut.dae", whole.substr(0, whole.size() / 2));
  std::string message = error_of([&] { read_animation((dir / "cut.dae").string()); });
  EXPECT_TRUE(contains(message, (dir / "cut.dae").string() + ": Assimp cannot read it: ")) << message;
  EXPECT_GT(message.size(), (dir / "cut.dae").string().size() + 30) << message;  // Assimp's own text follows

  write_text(dir / "still.dae", skinned_collada(false));
  message = error_of([&] { read_animation((dir / "still.dae").string()); });
  EXPECT_TRUE(contains(message, "still.dae: has no animation")) << message;
  EXPECT_TRUE(contains(message, "OBJ or PLY")) << message;

  // Bones and their animation, but no mesh.
  std::string bones = whole;
  bones.erase(bones.find("<library_geometries>"), bones.find("</library_controllers>") + 22 - bones.find("<library_geometries>"));
  bones.erase(bones.find("<node id=\"Body\""), bones.find("</node>", bones.find("<node id=\"Body\"")) + 7 - bones.find("<node id=\"Body\""));
  write_text(dir / "bones.dae", bones);
  message = error_of([&] { read_animation((dir / "bones.dae").string()); });
  EXPECT_TRUE(contains(message, "bones.dae: the scene has no triangle mesh")) << message;

  message = error_of([&] { read_animation((dir / "missing.fbx").string()); });
  EXPECT_TRUE(contains(message, "missing.fbx: cannot open")) << message;

  write_text(dir / "garbage.fbx", "this is no FBX file\n");
  message = error_of([&] { read_animation((dir / "garbage.fbx").string()); });
  EXPECT_TRUE(contains(message, "garbage.fbx: Assimp cannot read it")) << message;
}

TEST(Assimp, TheFormatsReadHereAreNotTakenByAssimp) {
  for (const char* name : {"a.dae", "a.FBX", "a.md5mesh", "a.x", "a.ms3d", "a.b3d", "a.smd"}) {
    EXPECT_TRUE(is_assimp_file(name)) << name;
    EXPECT_TRUE(is_animation_file(name)) << name;
  }
  for (const char* name : {"a.obj", "a.ply", "a.gltf", "a.glb", "a.md2", "a.pc2", "a.mdd", "a.wrl", "a.md5anim"})
    EXPECT_FALSE(is_assimp_file(name)) << name;
}
