// The command-line conventions of codec tools: --version, exit status 2 for every usage error
// (found before any work), 1 for what cannot be coded or decoded, '-' for standard input and
// output, -q silent but for errors, a warning for an option without effect; and the metrics
// tool's refusal of vertex orders it cannot compare, and the encoder's CSV statistics.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>
#include <unistd.h>

#include "run_command.h"

namespace fs = std::filesystem;
using d3dmc::test::CommandResult;
using d3dmc::test::kDecoder;
using d3dmc::test::kEncoder;
using d3dmc::test::kSample;
using d3dmc::test::run;

namespace {

const std::string kMetrics = std::string(D3DMC_BINARY_DIR) + "/metrics/d3dmc-metrics";
const std::string kBench = std::string(D3DMC_BINARY_DIR) + "/bench/d3dmc-bench";
const std::string kInfo = std::string(D3DMC_BINARY_DIR) + "/decoder/d3dmc-info";

class CliConventions : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("d3dmc_conv_" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // A small direct-mode stream of the sample.
  std::string stream() {
    const std::string s = path("s.d3dmc");
    if (!fs::exists(s)) {
      const CommandResult r = run(kEncoder + " " + kSample + " -o " + s + " -q --mode direct");
      EXPECT_EQ(r.status, 0) << r.output;
    }
    return s;
  }
  fs::path dir_;
};

TEST_F(CliConventions, EveryToolPrintsItsVersion) {
  const std::string bin = D3DMC_BINARY_DIR;
  for (const std::string& tool : {kEncoder, kDecoder, kMetrics, kBench, kInfo, bin + "/conformance/d3dmc-conformance",
                                  bin + "/eval/d3dmc-sweep", bin + "/eval/d3dmc-report", bin + "/eval/d3dmc-proposal"}) {
    const CommandResult r = run(tool + " --version");
    EXPECT_EQ(r.status, 0) << tool << ": " << r.output;
    const std::string name = fs::path(tool).filename().string();
    EXPECT_EQ(r.output.rfind(name + " ", 0), 0u) << r.output;
  }
  EXPECT_NE(run(kEncoder + " --version").output.find("streams: writes d3dmc 1.0, 1.1, 1.2"), std::string::npos);
  EXPECT_NE(run(kDecoder + " --version").output.find("streams: reads d3dmc 1.0, 1.1, 1.2"), std::string::npos);
}

TEST_F(CliConventions, RangeErrorsAreUsageErrorsFoundBeforeTheInputIsRead) {
  // The input does not exist: a range error must be reported first, with status 2.
  const std::string missing = path("no-such-folder");
  for (const char* option : {"--qbits 40", "--position-bits 30", "--draco-speed 11", "--threads -1", "--gom -2",
                                    "--tools paper --qbits 13", "--lambda -1"}) {
    const CommandResult r = run(kEncoder + " " + missing + " -o " + path("x.d3dmc") + " " + option);
    EXPECT_EQ(r.status, 2) << option << ": " << r.output;
    EXPECT_EQ(r.output.find("no-such-folder"), std::string::npos) << option << ": " << r.output;
  }
  EXPECT_EQ(run(kEncoder + " - -o " + path("x.d3dmc")).status, 2);
  EXPECT_FALSE(fs::exists(path("x.d3dmc")));
  EXPECT_EQ(run(kDecoder + " " + stream() + " --level 9").status, 2);
  EXPECT_EQ(run(kDecoder + " " + stream() + " --start x").status, 2);
}

TEST_F(CliConventions, ABadFramePatternIsRefusedBeforeTheStreamIsOpened) {
  // A stream that does not exist: the pattern's error comes first, so nothing was read.
  for (const std::string& pattern : {path("out/frame.obj"), path("out/frame_%04d.stl"), std::string("-")}) {
    const CommandResult r = run(kDecoder + " " + path("missing.d3dmc") + " -o " + pattern);
    EXPECT_EQ(r.status, 2) << pattern << ": " << r.output;
    EXPECT_NE(r.output.find("-o: "), std::string::npos) << pattern << ": " << r.output;
    EXPECT_EQ(r.output.find("missing.d3dmc"), std::string::npos) << pattern << ": " << r.output;
  }
  EXPECT_FALSE(fs::exists(path("out")));
}

TEST_F(CliConventions, QuietIsSilentButForErrors) {
  const CommandResult encode = run(kEncoder + " " + kSample + " -o " + path("q.d3dmc") + " -q --mode direct");
  EXPECT_EQ(encode.status, 0);
  EXPECT_EQ(encode.output, "");
  const CommandResult decode = run(kDecoder + " " + path("q.d3dmc") + " -q");
  EXPECT_EQ(decode.status, 0);
  EXPECT_EQ(decode.output, "");
  const CommandResult bad = run(kDecoder + " " + path("absent.d3dmc") + " -q");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("absent.d3dmc"), std::string::npos);
}

TEST_F(CliConventions, OptionsWithoutEffectAreWarnedAbout) {
  const std::string base = kEncoder + " " + kSample + " -y -o " + path("w.d3dmc") + " --qbits 6 --gom 4 ";
  CommandResult r = run(base + "--mode direct --threshold 0.5 --lambda 1e-4");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("warning: --threshold has no effect with --mode direct"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("warning: --lambda has no effect with --mode direct"), std::string::npos) << r.output;
  r = run(base + "--mode fixed --threshold 0.5");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
}

TEST_F(CliConventions, DashIsStandardOutputForTheEncoderAndStandardInputForTheDecoder) {
  const CommandResult encode = run("(" + kEncoder + " " + kSample + " --mode direct -o - > " + path("piped.d3dmc") + ")");
  ASSERT_EQ(encode.status, 0) << encode.output;
  const CommandResult decode = run("cat " + path("piped.d3dmc") + " | " + kDecoder + " - --verify");
  EXPECT_EQ(decode.status, 0) << decode.output;
  EXPECT_NE(decode.output.find("22 frames, stream md5"), std::string::npos) << decode.output;
}

TEST_F(CliConventions, EncoderHelpNamesEveryCodingTool) {
  // The tool table speaks through the refusal of an unknown tool: "(paper, all, a, b, ...)".
  const CommandResult refused = run(kEncoder + " " + kSample + " -o " + path("x.d3dmc") + " --tools frobnicate");
  ASSERT_EQ(refused.status, 2) << refused.output;
  const size_t open = refused.output.find("(paper, all, "), close = refused.output.find(')', open);
  ASSERT_NE(open, std::string::npos) << refused.output;
  std::stringstream names(refused.output.substr(open + 13, close - open - 13));
  const CommandResult help = run(kEncoder + " --help");
  ASSERT_EQ(help.status, 0);
  int count = 0;
  for (std::string name; std::getline(names >> std::ws, name, ',');) {
    ++count;
    EXPECT_NE(help.output.find(name), std::string::npos) << name;
  }
  EXPECT_GE(count, 9);
}

TEST_F(CliConventions, BenchHandlesHelpAndRefusesBadArguments) {
  CommandResult r = run(kBench + " --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.output.rfind("usage: d3dmc-bench", 0), 0u) << r.output;
  r = run(kBench + " " + kSample + " zero");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("REPEATS"), std::string::npos);
  EXPECT_EQ(run(kBench + " --frobnicate").status, 2);
  // Without the shared sequences, the bundled sample, and a word about it.
  r = run("D3DMC_SHARED_DATA=" + path("none") + " " + kBench + " --dry-run");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("is absent; benchmarking the bundled sample instead"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("would benchmark " + kSample + ", median of 3 runs"), std::string::npos) << r.output;
}

TEST_F(CliConventions, MetricsRefusesAnOutputInAnotherVertexOrder) {
  // The paper's tools without the order kept: the decoder writes Draco's vertex order.
  ASSERT_EQ(run(kEncoder + " " + kSample + " -q --tools paper --no-preserve-order --mode direct -o " + path("n.d3dmc")).status, 0);
  ASSERT_EQ(run(kDecoder + " " + path("n.d3dmc") + " -q -o " + path("n/f_%04d.obj")).status, 0);
  CommandResult r = run(kMetrics + " " + kSample + " " + path("n/f_%04d.obj"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("--no-preserve-order"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("d_m:"), std::string::npos) << r.output;
  // The order kept: measured.
  ASSERT_EQ(run(kEncoder + " " + kSample + " -q --tools paper --mode direct -o " + path("k.d3dmc")).status, 0);
  ASSERT_EQ(run(kDecoder + " " + path("k.d3dmc") + " -q -o " + path("k/f_%04d.obj")).status, 0);
  r = run(kMetrics + " " + kSample + " " + path("k/f_%04d.obj"));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("d_m:"), std::string::npos) << r.output;
}

TEST_F(CliConventions, InfoDescribesTheStreamFromItsHeaders) {
  const std::string s = path("gom.d3dmc");
  ASSERT_EQ(run(kEncoder + " " + kSample + " -q --mode direct --gom 8 -o " + s).status, 0);
  const CommandResult r = run(kInfo + " " + s + " --units");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("frames:          22\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("size:            " + std::to_string(fs::file_size(s)) + " bytes"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("GOMs:            3\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("GOM 2: meshes 16-21 (6), 290 vertices"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("I-meshes: 3,"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("P-meshes: 19,"), std::string::npos) << r.output;
  // A corrupt byte in a unit: named by unit and offset, status 1.
  std::string bytes;
  {
    std::ifstream in(s, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  bytes[bytes.size() / 2] ^= 0x10;
  std::ofstream(path("bad.d3dmc"), std::ios::binary) << bytes;
  const CommandResult bad = run(kInfo + " " + path("bad.d3dmc"));
  EXPECT_EQ(bad.status, 1) << bad.output;
  EXPECT_NE(bad.output.find("corrupt"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("unit "), std::string::npos) << bad.output;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

TEST_F(CliConventions, CsvStatisticsHaveEveryMeasureAndASequenceRow) {
  ASSERT_EQ(run(kEncoder + " " + kSample + " -q --mode direct -o " + path("c.d3dmc") + " --stats " + path("c.csv")).status, 0);
  std::ifstream in(path("c.csv"));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 1u + 22u + 1u);  // header, the meshes, the sequence
  const std::vector<std::string> header = split(lines[0]);
  for (const char* column : {"d_m", "hausdorff", "rmse", "D_A", "karni_gotsman", "bits_intra", "bits_vectors"})
    EXPECT_NE(std::find(header.begin(), header.end(), column), header.end()) << column;
  const std::vector<std::string> sequence = split(lines.back());
  ASSERT_EQ(sequence.size(), header.size()) << lines.back();
  EXPECT_EQ(sequence[0], "sequence");
  auto column = [&](const std::vector<std::string>& row, const std::string& name) {
    return row[size_t(std::find(header.begin(), header.end(), name) - header.begin())];
  };
  uint64_t bytes = 0;
  for (size_t i = 1; i + 1 < lines.size(); ++i) {
    const std::vector<std::string> row = split(lines[i]);
    ASSERT_EQ(row.size(), header.size()) << lines[i];
    bytes += std::stoull(column(row, "bytes"));
    EXPECT_FALSE(column(row, "hausdorff").empty()) << lines[i];
  }
  EXPECT_EQ(std::stoull(column(sequence, "bytes")), bytes);
  EXPECT_LE(bytes, fs::file_size(path("c.d3dmc")));
  EXPECT_GT(std::stod(column(sequence, "karni_gotsman")), 0);
  EXPECT_GT(std::stod(column(sequence, "D_A")), 0);
}

}  // namespace
