// Outputs of the command lines are never half-written and never misplaced: temporaries beside
// the target, renamed together; special files written directly; links written through; inputs
// and existing files protected; temporaries removed on errors and signals.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "run_command.h"

namespace fs = std::filesystem;
using d3dmc::test::kDecoder;
using d3dmc::test::kEncoder;
using d3dmc::test::kSample;
using d3dmc::test::run;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

class CliOutput : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("d3dmc_out_" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    stream_ = (dir_ / "s.d3dmc").string();
    ASSERT_EQ(run(kEncoder + " " + kSample + " -o " + stream_ + " -q --mode direct").status, 0);
    ASSERT_EQ(run(kDecoder + " " + stream_ + " -q --canonical " + path("reference.bin")).status, 0);
    reference_ = slurp(path("reference.bin"));
    ASSERT_FALSE(reference_.empty());
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // Files whose names mark them as temporaries, anywhere below the test folder.
  int temporaries() const {
    int n = 0;
    for (const auto& entry : fs::recursive_directory_iterator(dir_))
      n += entry.path().filename().string().find(".partial") != std::string::npos;
    return n;
  }
  fs::path dir_;
  std::string stream_, reference_;
};

TEST_F(CliOutput, ExistingOutputsNeedYes) {
  std::ofstream(path("c.bin")) << "keep";
  auto r = run(kDecoder + " " + stream_ + " -q --canonical " + path("c.bin"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("exists"), std::string::npos) << r.output;
  EXPECT_EQ(run(kDecoder + " " + stream_ + " -q -n --canonical " + path("c.bin")).status, 2);
  EXPECT_EQ(slurp(path("c.bin")), "keep");
  EXPECT_EQ(run(kDecoder + " " + stream_ + " -q -y --canonical " + path("c.bin")).status, 0);
  EXPECT_EQ(slurp(path("c.bin")), reference_);
  EXPECT_EQ(temporaries(), 0);
}

TEST_F(CliOutput, SymlinkIsWrittenThrough) {
  fs::create_directories(dir_ / "real");
  std::ofstream(path("real/c.bin")) << "old";
  fs::create_symlink("real/c.bin", dir_ / "link.bin");
  ASSERT_EQ(run(kDecoder + " " + stream_ + " -q -y --canonical " + path("link.bin")).status, 0);
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.bin"));
  EXPECT_EQ(slurp(path("real/c.bin")), reference_);
  EXPECT_EQ(temporaries(), 0);
}

TEST_F(CliOutput, FifoAndStdoutAreWrittenDirectly) {
  ASSERT_EQ(mkfifo(path("fifo").c_str(), 0600), 0);
  std::string from_fifo;
  std::thread reader([&] { from_fifo = slurp(path("fifo")); });
  const auto r = run(kDecoder + " " + stream_ + " -q --canonical " + path("fifo"));
  reader.join();
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(from_fifo, reference_);
  struct stat info;
  ASSERT_EQ(lstat(path("fifo").c_str(), &info), 0);
  EXPECT_TRUE(S_ISFIFO(info.st_mode));
  // Standard output: the frame lines go to stderr, stdout holds the canonical bytes alone.
  ASSERT_EQ(std::system((kDecoder + " " + stream_ + " --canonical - > " + path("stdout.bin") + " 2>/dev/null").c_str()), 0);
  EXPECT_EQ(slurp(path("stdout.bin")), reference_);
}

TEST_F(CliOutput, FullDeviceIsAnErrorAndNotReplaced) {
  if (access("/dev/full", W_OK) != 0) GTEST_SKIP() << "no /dev/full";
  for (const std::string option : {"--canonical", "--trace"}) {
    const auto r = run(kDecoder + " " + stream_ + " -q " + option + " /dev/full");
    EXPECT_EQ(r.status, 2) << option << r.output;
    EXPECT_NE(r.output.find("cannot write"), std::string::npos) << r.output;
  }
  struct stat info;
  ASSERT_EQ(stat("/dev/full", &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode));
}

TEST_F(CliOutput, FrameSetIsCommittedWholeOrNotAtAll) {
  fs::create_directories(dir_ / "out" / "f_0005.obj");  // frame 5's target is a folder
  for (const std::string policy : {"", " -y"}) {
    const auto r = run(kDecoder + " " + stream_ + " -q -o " + path("out/f_%04d.obj") + policy);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("f_0005.obj is a directory"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "out" / "f_0000.obj"));
    EXPECT_EQ(temporaries(), 0);
  }
}

TEST_F(CliOutput, StaleFramesAreRefusedOrRemovedWithYes) {
  fs::create_directories(dir_ / "out");
  std::ofstream(path("out/f_0099.obj")) << "v 0 0 0\n";
  auto r = run(kDecoder + " " + stream_ + " -q -o " + path("out/f_%04d.obj"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("f_0099.obj"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "f_0000.obj"));
  r = run(kDecoder + " " + stream_ + " -q -y -o " + path("out/f_%04d.obj"));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("removed"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "f_0099.obj"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "f_0000.obj"));
}

TEST_F(CliOutput, NoCommandWritesOverItsInput) {
  // The stream is one of the frames of the output pattern.
  fs::create_directories(dir_ / "out");
  fs::copy_file(stream_, dir_ / "out" / "f_0003.obj");
  const std::string before = slurp(path("out/f_0003.obj"));
  auto r = run(kDecoder + " " + path("out/f_0003.obj") + " -q -y -o " + path("out/f_%04d.obj"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("is the input"), std::string::npos) << r.output;
  EXPECT_EQ(slurp(path("out/f_0003.obj")), before);
  // The encoder's stream onto one of its frames.
  fs::create_directories(dir_ / "frames");
  for (const auto& entry : fs::directory_iterator(kSample))
    if (entry.path().extension() == ".obj") fs::copy_file(entry.path(), dir_ / "frames" / entry.path().filename());
  const fs::path first = *fs::directory_iterator(dir_ / "frames");
  const std::string frame = slurp(first);
  r = run(kEncoder + " " + path("frames") + " -q -y --mode direct -o " + first.string());
  EXPECT_EQ(r.status, 2) << "an output refused exits as the decoder's does: " << r.output;
  EXPECT_EQ(slurp(first), frame);
  // Every other output of the encoder too, the last one registered included.
  for (const std::string option : {"--recon", "--stats", "--trace"}) {
    r = run(kEncoder + " " + path("frames") + " -q -y --mode direct -o " + path("s.d3dmc") + " " + option + " " +
            first.string());
    EXPECT_EQ(r.status, 2) << option << ": " << r.output;
    EXPECT_NE(r.output.find("is the input"), std::string::npos) << option << ": " << r.output;
    EXPECT_EQ(slurp(first), frame) << option;
  }
}

TEST_F(CliOutput, RejectedOrMismatchingStreamsWriteNothing) {
  // A corrupt stream with --trace: no trace.
  std::string bytes = slurp(stream_);
  bytes[bytes.size() / 2] ^= 0x10;
  std::ofstream(path("bad.d3dmc"), std::ios::binary) << bytes;
  auto r = run(kDecoder + " " + path("bad.d3dmc") + " -q --trace " + path("t.txt") + " --canonical " + path("c.bin"));
  EXPECT_EQ(r.status, 1);
  EXPECT_FALSE(fs::exists(path("t.txt")));
  EXPECT_FALSE(fs::exists(path("c.bin")));
  // frame_md5 mismatches without --verify: exit 1 and nothing written.
  const std::string badhash = std::string(D3DMC_SOURCE_DIR) + "/conformance/reject/BADHASH_A_1/stream.d3dmc";
  r = run(kDecoder + " " + badhash + " -q --canonical " + path("c.bin") + " -o " + path("o/f_%d.obj"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("no output written"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("c.bin")));
  EXPECT_FALSE(fs::exists(path("o/f_0.obj")));
  EXPECT_EQ(temporaries(), 0);
}

TEST_F(CliOutput, EncoderOutputsAreCommittedTogether) {
  fs::create_directories(dir_ / "adir");
  auto r = run(kEncoder + " " + kSample + " -q --mode direct -o " + path("adir"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("is a directory"), std::string::npos) << r.output;
  if (access("/dev/full", W_OK) == 0) {
    r = run(kEncoder + " " + kSample + " -q --mode direct -o " + path("e.d3dmc") + " --stats /dev/full");
    EXPECT_NE(r.status, 0);
    EXPECT_FALSE(fs::exists(path("e.d3dmc")));  // the stream is not committed without its stats
  }
  EXPECT_EQ(temporaries(), 0);
}

TEST_F(CliOutput, SigtermRemovesTemporaries) {
  // The stream arrives through a pipe: the decoder has written some frames and waits for more.
  ASSERT_EQ(mkfifo(path("in.fifo").c_str(), 0600), 0);
  const std::string command = kDecoder + " " + path("in.fifo") + " -q -o " + path("out/f_%04d.ply") + " & echo $!";
  FILE* launch = popen(command.c_str(), "r");
  int pid = 0;
  ASSERT_EQ(fscanf(launch, "%d", &pid), 1);
  pclose(launch);
  {
    std::ofstream fifo(path("in.fifo"), std::ios::binary);
    const std::string bytes = slurp(stream_);
    fifo.write(bytes.data(), std::streamsize(bytes.size() * 2 / 3));
    fifo.flush();
    for (int wait = 0; wait < 600 && temporaries() < 2; ++wait) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_GE(temporaries(), 2);
    kill(pid, SIGTERM);
    for (int wait = 0; wait < 600 && kill(pid, 0) == 0; ++wait) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(temporaries(), 0);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "f_0000.ply"));
}

}  // namespace
