// The command lines as a user runs them: exit codes, messages that name what and where, and no
// partial output on error.
#include <gtest/gtest.h>

#include "run_command.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;
using d3dmc::test::CommandResult;
using d3dmc::test::kDecoder;
using d3dmc::test::kEncoder;
using d3dmc::test::kSample;
using d3dmc::test::run;

namespace {


class Cli : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("d3dmc_cli_" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
                                        std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(Cli, EncodeDecodeVerifyAndWriteObjFrames) {
  const CommandResult encode = run(kEncoder + " " + kSample + " -o " + path("s.d3dmc") + " --recon " + path("recon.bin"));
  ASSERT_EQ(encode.status, 0) << encode.output;
  EXPECT_NE(encode.output.find("bpvf"), std::string::npos);
  const CommandResult decode = run(kDecoder + " " + path("s.d3dmc") + " --verify --canonical " + path("dec.bin") + " -o " +
                         path("out/frame_%04d.obj"));
  ASSERT_EQ(decode.status, 0) << decode.output;
  EXPECT_NE(decode.output.find("frame     21"), std::string::npos) << decode.output;
  EXPECT_NE(decode.output.find("hash ok"), std::string::npos);
  EXPECT_TRUE(fs::exists(path("out/frame_0000.obj")));
  EXPECT_TRUE(fs::exists(path("out/frame_0021.obj")));
  EXPECT_FALSE(fs::exists(path("out/frame_0022.obj")));
  std::ifstream a(path("recon.bin"), std::ios::binary), b(path("dec.bin"), std::ios::binary);
  const std::string recon((std::istreambuf_iterator<char>(a)), {}), decoded((std::istreambuf_iterator<char>(b)), {});
  EXPECT_FALSE(recon.empty());
  EXPECT_EQ(recon, decoded) << "the encoder's reconstruction differs from the decoder's output";
}

TEST_F(Cli, CorruptStreamNamesTheUnitExitsNonZeroAndWritesNothing) {
  ASSERT_EQ(run(kEncoder + " " + kSample + " -o " + path("s.d3dmc") + " -q").status, 0);
  std::fstream f(path("s.d3dmc"), std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(700);
  f.put('\x55');
  f.close();
  const CommandResult decode = run(kDecoder + " " + path("s.d3dmc") + " --canonical " + path("dec.bin") + " -o " + path("out/f_%d.ply"));
  EXPECT_EQ(decode.status, 1);
  EXPECT_NE(decode.output.find("unit "), std::string::npos) << decode.output;
  EXPECT_NE(decode.output.find("crc_mismatch"), std::string::npos) << decode.output;
  EXPECT_FALSE(fs::exists(path("dec.bin")));
  EXPECT_FALSE(fs::exists(path("out")) && !fs::is_empty(path("out")));
}

TEST_F(Cli, TruncatedStreamGetsAClearError) {
  ASSERT_EQ(run(kEncoder + " " + kSample + " -o " + path("s.d3dmc") + " -q").status, 0);
  fs::resize_file(path("s.d3dmc"), fs::file_size(path("s.d3dmc")) - 100);
  const CommandResult decode = run(kDecoder + " " + path("s.d3dmc"));
  EXPECT_EQ(decode.status, 1);
  EXPECT_NE(decode.output.find("truncated"), std::string::npos) << decode.output;
}

TEST_F(Cli, MissingFilesAreNamed) {
  const CommandResult decode = run(kDecoder + " " + path("nothing.d3dmc"));
  EXPECT_EQ(decode.status, 2);
  EXPECT_NE(decode.output.find(path("nothing.d3dmc")), std::string::npos) << decode.output;
  const CommandResult encode = run(kEncoder + " " + path("nothing/frame_%04d.obj") + " -o " + path("s.d3dmc"));
  EXPECT_NE(encode.status, 0);
  EXPECT_NE(encode.output.find("nothing"), std::string::npos) << encode.output;
  EXPECT_FALSE(fs::exists(path("s.d3dmc")));
}

TEST_F(Cli, MalformedInputMeshIsNamedAndNoStreamIsWritten) {
  fs::create_directories(path("seq"));
  fs::copy_file(kSample + "/frame_0000.obj", path("seq/frame_0000.obj"));
  std::ofstream(path("seq/frame_0001.obj")) << "v 1 2 3\nv 1 abc 0\nf 1 2 1\n";
  const CommandResult encode = run(kEncoder + " " + path("seq") + " -o " + path("s.d3dmc"));
  EXPECT_NE(encode.status, 0);
  EXPECT_NE(encode.output.find("frame_0001.obj"), std::string::npos) << encode.output;
  EXPECT_FALSE(fs::exists(path("s.d3dmc")));
}

// The decoder hashes what it prints, verifies or writes: quiet and writing nothing, a wrong
// frame_md5 goes unchecked; printing or --verify finds it and rejects the stream (8.6.3).
TEST_F(Cli, DecoderHashesOnlyWhatItPrintsOrVerifies) {
  const std::string bad = std::string(D3DMC_SOURCE_DIR) + "/conformance/reject/BADHASH_A_1/stream.d3dmc";
  const CommandResult quiet = run(kDecoder + " " + bad + " -q");
  EXPECT_EQ(quiet.status, 0) << quiet.output;
  EXPECT_EQ(quiet.output.find("md5"), std::string::npos) << quiet.output;
  const CommandResult printing = run(kDecoder + " " + bad);
  EXPECT_EQ(printing.status, 1) << printing.output;
  EXPECT_NE(printing.output.find("hash_mismatch"), std::string::npos) << printing.output;
  EXPECT_NE(printing.output.find("no output written"), std::string::npos) << printing.output;
  const CommandResult verify = run(kDecoder + " " + bad + " -q --verify");
  EXPECT_EQ(verify.status, 1) << verify.output;
  EXPECT_NE(verify.output.find("hash_mismatch"), std::string::npos) << verify.output;
}

// Rate control on the command line: conflicting options are usage errors, a target not met
// exits 1 writing nothing, and the statistics record the target, the lambda and whether met.
TEST_F(Cli, TargetsAreMetOrFailAndStatisticsSaySo) {
  const std::string base = kEncoder + " " + kSample + " -o " + path("s.d3dmc") + " -q";
  EXPECT_EQ(run(base + " --target-bpvf 4 --target-dm 0.1").status, 2);
  EXPECT_EQ(run(base + " --target-bpvf 4 --lambda 1e-4").status, 2);
  EXPECT_EQ(run(base + " --best-effort").status, 2);
  EXPECT_EQ(run(base + " --mode direct --target-bpvf 4").status, 2);
  EXPECT_FALSE(fs::exists(path("s.d3dmc")));
  const CommandResult unreachable = run(base + " --target-bpvf 0.01");
  EXPECT_EQ(unreachable.status, 1) << unreachable.output;
  EXPECT_NE(unreachable.output.find("reached"), std::string::npos) << unreachable.output;
  EXPECT_FALSE(fs::exists(path("s.d3dmc")));
  const CommandResult closest = run(base + " --target-bpvf 0.01 --best-effort --stats " + path("closest.json"));
  EXPECT_EQ(closest.status, 0) << closest.output;
  EXPECT_TRUE(fs::exists(path("s.d3dmc")));
  std::ifstream closest_stats(path("closest.json"));
  const std::string closest_json((std::istreambuf_iterator<char>(closest_stats)), {});
  EXPECT_NE(closest_json.find("\"met\": false"), std::string::npos) << closest_json;
  const CommandResult met = run(base + " -y --target-bpvf 8 --stats " + path("s.json"));
  ASSERT_EQ(met.status, 0) << met.output;
  std::ifstream stats(path("s.json"));
  const std::string json((std::istreambuf_iterator<char>(stats)), {});
  EXPECT_NE(json.find("\"target\": {\"kind\": \"bpvf\", \"value\": 8"), std::string::npos) << json;
  EXPECT_NE(json.find("\"met\": true"), std::string::npos) << json;
  // Steered by default, each mesh's lambda recorded; one lambda with --constant-lambda, which a
  // distortion target does not take.
  EXPECT_NE(json.find("\"steered\": true"), std::string::npos) << json;
  EXPECT_NE(json.find("\"type\": \"P\", \"lambda\": "), std::string::npos) << "each mesh's lambda: " << json;
  EXPECT_EQ(run(base + " -y --target-dm 0.1 --constant-lambda").status, 2);
  const CommandResult constant = run(base + " -y --target-bpvf 8 --constant-lambda --stats " + path("c.json"));
  ASSERT_EQ(constant.status, 0) << constant.output;
  std::ifstream constant_stats(path("c.json"));
  const std::string constant_json((std::istreambuf_iterator<char>(constant_stats)), {});
  EXPECT_NE(constant_json.find("\"steered\": false"), std::string::npos) << constant_json;
  EXPECT_NE(constant_json.find("\"met\": true"), std::string::npos) << constant_json;
}

TEST_F(Cli, ATargetBoundsTheMemoryItHolds) {
  // The sample's 22 frames of 290 vertices and their encodes take about 0.6 MiB.
  const std::string base = kEncoder + " " + kSample + " -o " + path("m.d3dmc") + " -q --target-bpvf 8";
  EXPECT_EQ(run(base + " --target-memory 0").status, 2);
  const CommandResult refused = run(base + " --target-memory 0.1");
  EXPECT_EQ(refused.status, 1) << refused.output;
  EXPECT_NE(refused.output.find("22 frames of 290 vertices take about"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("fixed --lambda"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(path("m.d3dmc")));
  const CommandResult allowed = run(base + " --target-memory 1");
  EXPECT_EQ(allowed.status, 0) << allowed.output;
  EXPECT_TRUE(fs::exists(path("m.d3dmc")));
  const CommandResult untargeted = run(kEncoder + " " + kSample + " -o " + path("u.d3dmc") + " --target-memory 1");
  EXPECT_EQ(untargeted.status, 0) << untargeted.output;
  EXPECT_NE(untargeted.output.find("--target-memory has no effect without a target"), std::string::npos) << untargeted.output;
}

// An n x n grid waving from frame to frame, as ascii PLY with each vertex's texture coordinate in
// s t; uv receives them.
std::string grid_ply(int n, int frame, std::vector<std::array<double, 2>>& uv) {
  std::string out = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(n * n) +
                    "\nproperty double x\nproperty double y\nproperty double z\nproperty float s\nproperty float t\n"
                    "element face " + std::to_string(2 * (n - 1) * (n - 1)) +
                    "\nproperty list uchar int vertex_indices\nend_header\n";
  uv.clear();
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const float s = float(0.1 + 0.8 * i / (n - 1)), t = float(0.2 + 0.6 * j / (n - 1) + 0.01 * i * i / (n * n));
      uv.push_back({s, t});
      char line[160];
      std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.9g %.9g\n", i / double(n - 1), j / double(n - 1),
                    0.1 * std::sin(0.5 * frame + i + 0.7 * j), s, t);
      out += line;
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      out += "3 " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(d) + "\n";
      out += "3 " + std::to_string(a) + " " + std::to_string(d) + " " + std::to_string(c) + "\n";
    }
  return out;
}

// PLY frames with vertex s t are encoded with their texture coordinates: the decoded OBJ has
// every corner's vt within half a step of the 16-bit lattice over the input's UV extent.
TEST_F(Cli, PlyTexcoordsAreEncodedAndDecodedToObjVt) {
  constexpr int n = 9, frames = 4;
  fs::create_directories(path("seq"));
  std::vector<std::array<double, 2>> uv;
  for (int f = 0; f < frames; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "seq/frame_%02d.ply", f);
    std::ofstream(path(name), std::ios::binary) << grid_ply(n, f, uv);
  }
  const CommandResult encode = run(kEncoder + " " + path("seq") + " -q -o " + path("s.d3dmc"));
  ASSERT_EQ(encode.status, 0) << encode.output;
  const CommandResult decode = run(kDecoder + " " + path("s.d3dmc") + " -q -o " + path("out/f_%02d.obj"));
  ASSERT_EQ(decode.status, 0) << decode.output;
  double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
  for (const auto& p : uv)
    for (int c = 0; c < 2; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
  const double tolerance = std::max(hi[0] - lo[0], hi[1] - lo[1]) / 131070 * (1 + 1e-9);
  for (int f = 0; f < frames; ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    char name[32];
    std::snprintf(name, sizeof name, "out/f_%02d.obj", f);
    std::ifstream in(path(name));
    ASSERT_TRUE(in) << name;
    std::vector<std::array<double, 3>> positions;
    std::vector<std::array<double, 2>> vts;
    size_t corners = 0;
    for (std::string line; std::getline(in, line);) {
      std::istringstream words(line);
      std::string keyword;
      words >> keyword;
      if (keyword == "v") {
        std::array<double, 3> p{};
        words >> p[0] >> p[1] >> p[2];
        positions.push_back(p);
      } else if (keyword == "vt") {
        std::array<double, 2> t{};
        words >> t[0] >> t[1];
        vts.push_back(t);
      } else if (keyword == "f") {
        for (std::string corner; words >> corner;) {
          ++corners;
          const size_t slash = corner.find('/');
          ASSERT_NE(slash, std::string::npos) << "a corner without vt: " << line;
          const size_t v = std::stoul(corner.substr(0, slash)) - 1, t = std::stoul(corner.substr(slash + 1)) - 1;
          ASSERT_LT(v, uv.size());
          ASSERT_LT(t, vts.size());
          for (int c = 0; c < 2; ++c) EXPECT_NEAR(uv[v][c], vts[t][c], tolerance) << "vertex " << v << ": " << line;
        }
      }
    }
    ASSERT_EQ(size_t(n * n), positions.size());
    // The vertices keep the input's order (what the comparison by index above relies on).
    for (int v = 0; v < n * n; ++v) EXPECT_NEAR((v % n) / double(n - 1), positions[v][0], 1e-2) << "vertex " << v;
    EXPECT_EQ(size_t(6 * (n - 1) * (n - 1)), corners);
  }
}

TEST_F(Cli, BadOptionsAreRejected) {
  // A value out of range is a usage error, as a value that does not parse.
  EXPECT_EQ(run(kEncoder + " " + kSample + " -o " + path("s.d3dmc") + " --qbits 4").status, 2);
  EXPECT_EQ(run(kEncoder + " " + kSample + " -o " + path("s.d3dmc") + " --mode bogus").status, 2);
  EXPECT_EQ(run(kDecoder + " --bogus").status, 2);
}

}  // namespace
