// d3dmc-enc's frame files: kept as they are first read while they fit the cache's budget (read
// and parsed once), read again beyond it, and a frame file read again that has changed is an
// error naming it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "enc_input.h"

using namespace d3dmc;
namespace fs = std::filesystem;

namespace {

// A folder of `frames` one-triangle OBJ frames, the triangle moving along x.
fs::path write_frames(const std::string& name, int frames) {
  const fs::path dir = fs::temp_directory_path() / ("d3dmc-enc-input-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (int f = 0; f < frames; ++f) {
    char file[32];
    std::snprintf(file, sizeof file, "frame_%04d.obj", f);
    std::ofstream out(dir / file);
    out << "v " << f << " 0 0\nv " << f + 1 << " 0 0\nv " << f << " 1 0\nf 1 2 3\n";
  }
  return dir;
}

// Bytes a cached frame of write_frames takes: three positions and one face.
constexpr size_t kFrameBytes = 3 * sizeof(std::array<double, 3>) + sizeof(std::array<uint32_t, 3>);

struct Listed {
  enc_cli::InputOptions options;
  enc_cli::Input input;
};

Listed list(const fs::path& dir) {
  Listed out;
  out.input = enc_cli::read_input(dir.string(), out.options, true);
  return out;
}

TEST(EncInput, FramesWithinTheBudgetAreParsedOnce) {
  const fs::path dir = write_frames("within", 4);
  const Listed listed = list(dir);
  enc_cli::InputFrames frames(listed.input, listed.options, 4 * kFrameBytes);
  for (int pass = 0; pass < 3; ++pass)
    for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames.read(i).positions[0][0], double(i));
  EXPECT_EQ(frames.files_parsed(), 4u);
  fs::remove_all(dir);
}

TEST(EncInput, FramesBeyondTheBudgetAreReadAgain) {
  const fs::path dir = write_frames("beyond", 4);
  const Listed listed = list(dir);
  enc_cli::InputFrames frames(listed.input, listed.options, 2 * kFrameBytes);
  for (int pass = 0; pass < 3; ++pass)
    for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames.read(i).positions[1][0], double(i + 1));
  EXPECT_EQ(frames.files_parsed(), 4u + 2 * 2);  // frames 0 and 1 kept, 2 and 3 read three times
  fs::remove_all(dir);
}

TEST(EncInput, AKeptFrameIsTheOneFirstRead) {
  const fs::path dir = write_frames("kept", 2);
  const Listed listed = list(dir);
  enc_cli::InputFrames frames(listed.input, listed.options, 2 * kFrameBytes);
  for (size_t i = 0; i < frames.size(); ++i) frames.read(i);
  std::ofstream(dir / "frame_0001.obj") << "v 9 0 0\nv 10 0 0\nv 9 1 0\nf 1 2 3\n";
  EXPECT_EQ(frames.read(1).positions[0][0], 1.0);
  fs::remove_all(dir);
}

TEST(EncInput, AFrameReadAgainThatChangedIsAnError) {
  const fs::path dir = write_frames("changed", 2);
  const Listed listed = list(dir);
  enc_cli::InputFrames frames(listed.input, listed.options, 0);
  for (size_t i = 0; i < frames.size(); ++i) frames.read(i);
  EXPECT_NO_THROW(frames.read(1));
  std::ofstream(dir / "frame_0001.obj") << "v 9 0 0\nv 10 0 0\nv 9 1 0\nf 1 2 3\n";
  try {
    frames.read(1);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("frame_0001.obj changed while it was being encoded"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
