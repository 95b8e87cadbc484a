// Tests of sequence listing (frame patterns, folders) on small hand-written files, and of reading
// the shared real sequences.

#include "meshio_test_util.h"
#include "mesh_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using d3dmc::meshio::format_pattern;
using d3dmc::meshio::list_sequence;
using d3dmc::meshio::Mesh;
using d3dmc::meshio::MeshIoError;
using d3dmc::meshio::read_mesh;
using d3dmc::test::contains;
using d3dmc::test::error_of;
using Position = std::array<double, 3>;

namespace {

const std::string shared_data = D3DMC_SHARED_DATA;

class SequenceListing : public d3dmc::test::ScratchFolderTest {};

// ---------------------------------------------------------------------------------------------
// Sequences

TEST_F(SequenceListing, PatternListsConsecutiveFramesFromOne) {
  for (int index : {1, 2, 3}) write_text(format_pattern("f_%03d.obj", index), "v 0 0 0\n");
  const std::vector<std::string> frames = list_sequence(path("f_%03d.obj"));
  const std::vector<std::string> expected = {path("f_001.obj"), path("f_002.obj"), path("f_003.obj")};
  EXPECT_EQ(expected, frames);
}

TEST_F(SequenceListing, PatternPrefersFrameZero) {
  for (int index : {0, 1}) write_text("frame" + std::to_string(index) + ".ply", "");
  EXPECT_EQ((std::vector<std::string>{path("frame0.ply"), path("frame1.ply")}), list_sequence(path("frame%d.ply")));
}

TEST_F(SequenceListing, PatternWithoutFirstFrameNamesThePattern) {
  write_text("f_002.obj", "");
  const std::string pattern = path("f_%03d.obj");
  const std::string message = error_of([&] { list_sequence(pattern); });
  EXPECT_TRUE(contains(message, pattern)) << message;
  EXPECT_TRUE(contains(message, "f_000.obj") && contains(message, "f_001.obj")) << message;
}

TEST_F(SequenceListing, BadPatternsAreRejected) {
  const std::string message = error_of([&] { list_sequence(path("f_%s.obj")); });
  EXPECT_TRUE(contains(message, "frame pattern '" + path("f_%s.obj") + "': unsupported conversion '%s'")) << message;
  EXPECT_TRUE(contains(error_of([&] { list_sequence(path("f_%d_%d.obj")); }), "more than one conversion"));
  for (const std::string bad : {"f_%s.obj", "f_%i.obj", "f_%-3d.obj", "f_%+d.obj", "f_%ld.obj", "f_%.3d.obj", "f_%",
                                "f_%00d.obj", "f_%99d.obj"}) {
    EXPECT_THROW(format_pattern(bad, 1), MeshIoError) << bad;
  }
  EXPECT_THROW(format_pattern("plain.obj", 1), MeshIoError);
}

TEST(FormatPattern, ExpandsLikePrintf) {
  EXPECT_EQ("walk/frame_0007.obj", format_pattern("walk/frame_%04d.obj", 7));
  EXPECT_EQ("f12.ply", format_pattern("f%d.ply", 12));
  EXPECT_EQ("f   12.ply", format_pattern("f%5d.ply", 12));
  EXPECT_EQ("f12345.ply", format_pattern("f%03d.ply", 12345));
  EXPECT_EQ("100%_0003.obj", format_pattern("100%%_%04d.obj", 3));
  EXPECT_EQ("a%b_5%", format_pattern("a%%b_%d%%", 5));
}

TEST_F(SequenceListing, LiteralPercentFileIsASingleFrame) {
  const std::string file = write_text("100%%.obj", "v 0 0 0\n");
  EXPECT_EQ((std::vector<std::string>{file}), list_sequence(file));
}

TEST_F(SequenceListing, SingleFileIsAOneFrameSequence) {
  const std::string file = write_text("only.obj", "v 0 0 0\n");
  EXPECT_EQ((std::vector<std::string>{file}), list_sequence(file));
}

TEST_F(SequenceListing, MissingInputNamesIt) {
  const std::string input = path("nothing_here.obj");
  EXPECT_TRUE(contains(error_of([&] { list_sequence(input); }), input));
}

TEST_F(SequenceListing, FolderListsMeshFilesByName) {
  for (const std::string name : {"b.PLY", "a.obj", "c.Obj", "notes.txt", "d.obj.bak"}) write_text(name, "");
  fs::create_directories(path("z.obj"));
  const std::vector<std::string> expected = {path("a.obj"), path("b.PLY"), path("c.Obj")};
  EXPECT_EQ(expected, list_sequence(folder_.string()));
}

TEST_F(SequenceListing, FolderWithoutMeshesIsAnError) {
  write_text("notes.txt", "");
  EXPECT_TRUE(contains(error_of([&] { list_sequence(folder_.string()); }), "no .obj or .ply files"));
}

// ---------------------------------------------------------------------------------------------
// Real data

TEST(RealData, FoxFrameHasExpectedCounts) {
  const std::string file = shared_data + "/fox-walk/frame_0000.obj";
  if (!fs::exists(file)) GTEST_SKIP() << "shared data not available";
  const Mesh mesh = read_mesh(file);
  EXPECT_EQ(290u, mesh.positions.size());
  EXPECT_EQ(576u, mesh.faces.size());
  EXPECT_EQ((Position{2.291307, 31.782898, -23.114311}), mesh.positions[0]);
}

TEST(RealData, FoxFolderListsFramesInOrder) {
  const std::string folder = shared_data + "/fox-walk";
  if (!fs::is_directory(folder)) GTEST_SKIP() << "shared data not available";
  const std::vector<std::string> frames = list_sequence(folder);
  ASSERT_EQ(22u, frames.size());
  for (size_t index = 0; index < frames.size(); ++index) {
    EXPECT_EQ(format_pattern("frame_%04d.obj", static_cast<int>(index)), fs::path(frames[index]).filename().string());
  }
  EXPECT_EQ(frames, list_sequence(folder + "/frame_%04d.obj"));
}

TEST(RealData, EverySequenceReadsWithConstantConnectivity) {
  if (!fs::is_directory(shared_data)) GTEST_SKIP() << "shared data not available";
  for (const std::string name : {"fox-walk", "faerie-md2", "horse-gallop", "morphsphere-globe"}) {
    const std::string folder = shared_data + "/" + name;
    if (!fs::is_directory(folder)) continue;
    const std::vector<std::string> frames = list_sequence(folder);
    const Mesh first = read_mesh(frames.front());
    EXPECT_FALSE(first.faces.empty()) << name;
    for (const std::string& frame : frames) {
      const Mesh mesh = read_mesh(frame);
      EXPECT_EQ(first.positions.size(), mesh.positions.size()) << frame;
      EXPECT_EQ(first.faces, mesh.faces) << frame;
    }
  }
}

}  // namespace
