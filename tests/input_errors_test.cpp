// Encoder input that is wrong in ways the readers alone do not see, or used to see badly: a
// coordinate far outside the rest, a frame missing from a sequence, CR-only line endings,
// control bytes in a file, and frame files too large to read. Each is an error that names the
// problem (or, where asked for, a warning), never a silent change of the sequence.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "meshio_test_util.h"
#include "encoder.h"
#include "mesh_io.h"
#include "outliers.h"
#include "run_command.h"

namespace fs = std::filesystem;
using namespace d3dmc;

using d3dmc::test::contains;

namespace {

bool has_control_bytes(const std::string& text) {
  return std::any_of(text.begin(), text.end(), [](char c) {
    const auto byte = static_cast<unsigned char>(c);
    return (byte < 0x20 && c != '\n') || byte == 0x7f;
  });
}

class InputErrorsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::random_device random;
    folder_ = fs::temp_directory_path() / ("d3dmc_input_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::create_directories(folder_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(folder_, ignored);
  }

  std::string path(const std::string& name) const { return (folder_ / name).string(); }

  std::string write_text(const std::string& name, const std::string& text) const {
    const std::string file = path(name);
    fs::create_directories(fs::path(file).parent_path());
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }

  static std::string error_of(const std::function<void()>& action) {
    try {
      action();
    } catch (const std::exception& error) {
      return error.what();
    }
    ADD_FAILURE() << "expected an error";
    return {};
  }

  fs::path folder_;
};

const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

// A 10 x 10 grid of vertices in the unit square, moving a little from frame to frame.
std::vector<meshio::Mesh> grid_sequence(size_t frames) {
  std::vector<meshio::Mesh> out(frames);
  for (size_t f = 0; f < frames; ++f) {
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i)
        out[f].positions.push_back({i / 9.0, j / 9.0, 0.05 * std::sin(0.3 * double(f) + i)});
    for (uint32_t j = 0; j < 9; ++j)
      for (uint32_t i = 0; i < 9; ++i) {
        const uint32_t v = 10 * j + i;
        out[f].faces.push_back({v, v + 1, v + 10});
        out[f].faces.push_back({v + 1, v + 11, v + 10});
      }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Outliers

TEST(Outliers, RealSequencesHaveNone) {
  std::vector<std::string> folders = {std::string(D3DMC_SAMPLE_DIR) + "/fox-walk"};
  for (const char* name : {"horse-gallop", "faerie-md2", "fox-walk", "morphsphere-globe"}) {
    const std::string folder = std::string(D3DMC_SHARED_DATA) + "/" + name;
    if (fs::is_directory(folder)) folders.push_back(folder);
  }
  for (const std::string& folder : folders) {
    std::vector<meshio::Mesh> frames;
    for (const std::string& file : meshio::list_sequence(folder)) frames.push_back(meshio::read_mesh(file));
    const enc::OutlierReport report = enc::find_outliers(frames);
    EXPECT_FALSE(report.any()) << folder << ": " << enc::describe_outliers(report);
    EXPECT_GT(report.spread, 0) << folder;
  }
}

TEST(Outliers, OneFarVertexIsFoundAndNamed) {
  std::vector<meshio::Mesh> frames = grid_sequence(3);
  frames[1].positions[17][1] = 1e30;
  const enc::OutlierReport report = enc::find_outliers(frames);
  ASSERT_TRUE(report.any());
  EXPECT_EQ(1u, report.count);
  EXPECT_EQ(1u, report.vertices);
  ASSERT_EQ(1u, report.first.size());
  EXPECT_EQ(1u, report.first[0].frame);
  EXPECT_EQ(17u, report.first[0].vertex);
  EXPECT_EQ(1, report.first[0].axis);
  const std::string text = enc::describe_outliers(report);
  EXPECT_TRUE(contains(text, "frame 1 vertex 17: y = 1e+30")) << text;
  // The rest of the sequence is inside the bounds, the outlier is not.
  EXPECT_TRUE(report.inside(frames[1].positions[16]));
  EXPECT_FALSE(report.inside(frames[1].positions[17]));
}

TEST(Outliers, AWideButEvenSpreadIsNoOutlier) {
  // Two vertices a thousand units out on a unit grid are far, but not a thousand spreads away.
  std::vector<meshio::Mesh> frames = grid_sequence(2);
  frames[0].positions[0][0] = -400;
  frames[1].positions[99][2] = 400;
  EXPECT_FALSE(enc::find_outliers(frames).any());
}

TEST(Outliers, RefusedByDefaultFittedOrKeptOnRequest) {
  std::vector<meshio::Mesh> frames = grid_sequence(3);
  frames[2].positions[42][0] = -1e30;
  enc::EncoderConfig config;
  config.mode = enc::Mode::direct;
  config.measure_quality = false;
  const std::string message = [&] {
    try {
      enc::encode_sequence(frames, config);
    } catch (const enc::EncodeError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  }();
  EXPECT_TRUE(contains(message, "frame 2 vertex 42: x = -1e+30")) << message;

  // Fitted to the rest: every other vertex is reconstructed within a lattice step or two of the
  // unit grid, and the outlier is clamped onto the lattice.
  config.outliers = enc::OutlierPolicy::fit;
  const enc::EncodeResult fitted = enc::encode_sequence(frames, config);
  EXPECT_LT(fitted.lattice_step, 1e-3);
  for (size_t f = 0; f < frames.size(); ++f)
    for (size_t v = 0; v < frames[f].positions.size(); ++v) {
      if (f == 2 && v == 42) continue;
      for (int c = 0; c < 3; ++c) {
        const double decoded = fitted.lattice_origin[c] + fitted.lattice_step * fitted.reconstruction[f].positions[v][c];
        EXPECT_NEAR(frames[f].positions[v][c], decoded, 0.02) << "frame " << f << " vertex " << v << " axis " << c;
      }
    }

  // Kept: the lattice spans the outlier, so its step is far larger than the grid.
  config.outliers = enc::OutlierPolicy::keep;
  const enc::EncodeResult kept = enc::encode_sequence(frames, config);
  EXPECT_GT(kept.lattice_step, 1e20);
}

TEST(Outliers, ARangeWiderThanADoubleIsNamed) {
  std::vector<meshio::Mesh> frames = grid_sequence(2);
  frames[0].positions[3][2] = -1.7e308;
  frames[1].positions[5][2] = 1.7e308;
  enc::EncoderConfig config;
  config.mode = enc::Mode::direct;
  config.measure_quality = false;
  config.outliers = enc::OutlierPolicy::keep;
  const std::string message = [&] {
    try {
      enc::encode_sequence(frames, config);
    } catch (const enc::EncodeError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  }();
  EXPECT_TRUE(contains(message, "the z coordinates run from -1.7e+308 to 1.7e+308")) << message;
  // Refused or fitted, they are outliers.
  config.outliers = enc::OutlierPolicy::fit;
  EXPECT_NO_THROW(enc::encode_sequence(frames, config));
}

TEST_F(InputErrorsTest, EncoderNamesTheOutliersFile) {
  const std::string grid = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";
  write_text("in/frame_0000.obj", grid);
  write_text("in/frame_0001.obj", "v 0 0 0\nv 1 0 0\nv 0 1e30 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n");
  for (int f = 2; f < 6; ++f) write_text("in/frame_000" + std::to_string(f) + ".obj", grid);
  const std::string base = test::kEncoder + " " + path("in") + " -o " + path("out.d3dmc") + " -q -y --mode direct";
  const test::CommandResult refused = test::run(base);
  EXPECT_EQ(1, refused.status) << refused.output;
  EXPECT_TRUE(contains(refused.output, path("in/frame_0001.obj") + ": frame 1 vertex 2: y = 1e+30")) << refused.output;
  EXPECT_TRUE(contains(refused.output, "--outliers fit")) << refused.output;
  EXPECT_FALSE(fs::exists(path("out.d3dmc")));

  const test::CommandResult fitted = test::run(base + " --outliers fit");
  EXPECT_EQ(0, fitted.status) << fitted.output;
  EXPECT_TRUE(contains(fitted.output, "warning: " + path("in/frame_0001.obj") + ": frame 1 vertex 2")) << fitted.output;
  EXPECT_TRUE(fs::exists(path("out.d3dmc")));
}

// ---------------------------------------------------------------------------------------------
// Gaps in a sequence

TEST_F(InputErrorsTest, FolderGapIsAnErrorUnlessAllowed) {
  for (const char* name : {"frame_0000.obj", "frame_0001.obj", "frame_0003.obj"}) write_text("seq/" + std::string(name), kTriangle);
  const std::string message = error_of([&] { meshio::list_sequence(path("seq")); });
  EXPECT_TRUE(contains(message, "frame 2 is missing (frame_0001.obj is followed by frame_0003.obj)")) << message;
  EXPECT_TRUE(contains(message, "--allow-gaps")) << message;
  meshio::SequenceOptions options;
  options.allow_gaps = true;
  const std::vector<std::string> expected = {path("seq/frame_0000.obj"), path("seq/frame_0001.obj"),
                                             path("seq/frame_0003.obj")};
  EXPECT_EQ(expected, meshio::list_sequence(path("seq"), options));

  write_text("seq/frame_0007.obj", kTriangle);
  EXPECT_TRUE(contains(error_of([&] { meshio::list_sequence(path("seq")); }), "frame 2 is missing"));
  write_text("seq/frame_0002.obj", kTriangle);
  EXPECT_TRUE(contains(error_of([&] { meshio::list_sequence(path("seq")); }), "frames 4 to 6 are missing"));
}

TEST_F(InputErrorsTest, FolderFramesAreInNumberOrderAndNumberedOnce) {
  for (const char* name : {"f_8.obj", "f_9.ply", "f_10.obj", "f_11.obj"}) write_text("seq/" + std::string(name), kTriangle);
  const std::vector<std::string> expected = {path("seq/f_8.obj"), path("seq/f_9.ply"), path("seq/f_10.obj"),
                                             path("seq/f_11.obj")};
  EXPECT_EQ(expected, meshio::list_sequence(path("seq")));
  write_text("seq/f_09.obj", kTriangle);
  const std::string message = error_of([&] { meshio::list_sequence(path("seq")); });
  EXPECT_TRUE(contains(message, "f_09.obj and f_9.ply are both frame 9")) << message;
}

TEST_F(InputErrorsTest, FolderOfUnnumberedNamesIsInNameOrder) {
  for (const char* name : {"walk.obj", "rest.obj", "jump.obj"}) write_text("seq/" + std::string(name), kTriangle);
  const std::vector<std::string> expected = {path("seq/jump.obj"), path("seq/rest.obj"), path("seq/walk.obj")};
  EXPECT_EQ(expected, meshio::list_sequence(path("seq")));
}

TEST_F(InputErrorsTest, PatternGapIsAnErrorUnlessAllowed) {
  for (int index : {1, 2, 3, 5, 9}) write_text(meshio::format_pattern("f_%03d.obj", index), kTriangle);
  const std::string pattern = path("f_%03d.obj");
  const std::string message = error_of([&] { meshio::list_sequence(pattern); });
  EXPECT_TRUE(contains(message, "frame 4 is missing (no " + path("f_004.obj") + ") but " + path("f_005.obj") +
                                    " and 1 more exist"))
      << message;
  meshio::SequenceOptions options;
  options.allow_gaps = true;
  const std::vector<std::string> expected = {path("f_001.obj"), path("f_002.obj"), path("f_003.obj"),
                                             path("f_005.obj"), path("f_009.obj")};
  EXPECT_EQ(expected, meshio::list_sequence(pattern, options));
}

TEST_F(InputErrorsTest, EncoderRefusesAGapUnlessAllowed) {
  for (const char* name : {"frame_0000.obj", "frame_0001.obj", "frame_0003.obj"}) write_text("in/" + std::string(name), kTriangle);
  const std::string base = test::kEncoder + " " + path("in") + " -o " + path("out.d3dmc") + " -q -y --mode direct";
  const test::CommandResult refused = test::run(base);
  EXPECT_EQ(1, refused.status) << refused.output;
  EXPECT_TRUE(contains(refused.output, "frame 2 is missing")) << refused.output;
  EXPECT_FALSE(fs::exists(path("out.d3dmc")));
  const test::CommandResult pattern = test::run(test::kEncoder + " '" + path("in/frame_%04d.obj") + "' -o " +
                                                path("out.d3dmc") + " -q -y --mode direct");
  EXPECT_EQ(1, pattern.status) << pattern.output;
  EXPECT_TRUE(contains(pattern.output, "frame 2 is missing")) << pattern.output;
  const test::CommandResult allowed = test::run(base + " --allow-gaps");
  EXPECT_EQ(0, allowed.status) << allowed.output;
  EXPECT_TRUE(fs::exists(path("out.d3dmc")));
}

// ---------------------------------------------------------------------------------------------
// Line endings, control bytes, size

TEST_F(InputErrorsTest, ObjWithCrOnlyLineEndingsIsRead) {
  std::string cr = "# made on a classic Mac\n" + kTriangle + "v 1 1 0\nf 2 4 3\n";
  std::replace(cr.begin(), cr.end(), '\n', '\r');
  const meshio::Mesh mesh = meshio::read_mesh(write_text("cr.obj", cr));
  ASSERT_EQ(4u, mesh.positions.size());
  ASSERT_EQ(2u, mesh.faces.size());
  EXPECT_EQ((std::array<double, 3>{1, 1, 0}), mesh.positions[3]);
  EXPECT_EQ((std::array<uint32_t, 3>{1, 3, 2}), mesh.faces[1]);
  // Errors count CR-only lines as lines.
  std::string bad = kTriangle + "v 1 x 0\n";
  std::replace(bad.begin(), bad.end(), '\n', '\r');
  const std::string message = error_of([&] { meshio::read_mesh(write_text("bad_cr.obj", bad)); });
  EXPECT_TRUE(contains(message, "bad_cr.obj:5: unparsable number 'x'")) << message;
}

TEST_F(InputErrorsTest, PlyWithCrOnlyLineEndingsIsRefusedByName) {
  const std::string message = error_of([&] {
    meshio::read_mesh(write_text("cr.ply", "ply\rformat ascii 1.0\relement vertex 1\rproperty float x\r"
                                           "property float y\rproperty float z\rend_header\r0 0 0\r"));
  });
  EXPECT_TRUE(contains(message, "cr.ply:1: PLY header lines end in CR alone")) << message;
}

TEST_F(InputErrorsTest, ControlBytesInMessagesAreEscaped) {
  std::string text = kTriangle + "w";
  text += '\x01';
  text += '\x1b';
  text += "[2J\n";
  const std::string message = error_of([&] { meshio::read_mesh(write_text("ctl.obj", text)); });
  EXPECT_TRUE(contains(message, "ctl.obj:5: unknown keyword 'w\\x01\\x1b[2J'")) << message;
  EXPECT_FALSE(has_control_bytes(message)) << message;
  EXPECT_EQ("a\\x00b\\x7f\\x0d", meshio::printable(std::string("a\0b\x7f\r", 5)));
}

TEST_F(InputErrorsTest, SparseObjFailsAtItsFirstNulByte) {
  // 1 GiB, almost all of it a hole: the reader stops at the first chunk.
  const std::string file = write_text("sparse.obj", "v 0 0 0\n");
  ASSERT_EQ(0, ::truncate(file.c_str(), off_t{1} << 30));
  meshio::ReadOptions options;
  options.max_file_bytes = uint64_t{2} << 30;
  const std::string message = error_of([&] { meshio::read_mesh(file, options); });
  EXPECT_TRUE(contains(message, "sparse.obj:2: NUL byte at byte offset 8: not an OBJ text file")) << message;
  EXPECT_FALSE(has_control_bytes(message)) << message;
}

TEST_F(InputErrorsTest, FilesAboveTheSizeLimitAreRefusedUnread) {
  const std::string ply = write_text("huge.ply", "ply\n");
  ASSERT_EQ(0, ::truncate(ply.c_str(), off_t{600} << 20));
  const std::string message = error_of([&] { meshio::read_mesh(ply); });
  EXPECT_TRUE(contains(message, "huge.ply: 629145600 bytes (600.0 MiB), above the limit of 536870912 bytes (512.0 MiB)"))
      << message;
  EXPECT_TRUE(contains(message, "--max-frame-size")) << message;
  // A smaller limit, and a file within it.
  meshio::ReadOptions options;
  options.max_file_bytes = 20;
  const std::string small = write_text("small.obj", kTriangle);
  EXPECT_TRUE(contains(error_of([&] { meshio::read_mesh(small, options); }), "above the limit of 20 bytes"));
  options.max_file_bytes = kTriangle.size();
  EXPECT_EQ(3u, meshio::read_mesh(small, options).positions.size());
}

TEST_F(InputErrorsTest, EncoderSizeLimitOption) {
  for (int f = 0; f < 2; ++f) write_text("in/frame_000" + std::to_string(f) + ".obj", kTriangle);
  const std::string base = test::kEncoder + " " + path("in") + " -o " + path("out.d3dmc") + " -q -y --mode direct";
  const test::CommandResult refused = test::run(base + " --max-frame-size 0.00001");
  EXPECT_EQ(1, refused.status) << refused.output;
  EXPECT_TRUE(contains(refused.output, "frame_0000.obj: " + std::to_string(kTriangle.size()) + " bytes")) << refused.output;
  EXPECT_TRUE(contains(refused.output, "above the limit of 10 bytes")) << refused.output;
  EXPECT_EQ(0, test::run(base + " --max-frame-size 1").status);
}

}  // namespace
