// The committed conformance suite: every stream decodes to its expected hashes, every reject
// stream fails with its error class, and over the whole suite (streams and reject streams) the
// decoder's coverage build reaches every required point (syntax elements, binarization branches,
// cell modes by depth, value classes, every error class and the decisions of the order of
// detection of clause 10.3).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "coverage.h"
#include "decoder.h"
#include "levels.h"

namespace fs = std::filesystem;
using namespace d3dmc;

namespace {

const fs::path kSuite = fs::path(D3DMC_SOURCE_DIR) / "conformance";

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::vector<fs::path> folders(const char* kind) {
  std::vector<fs::path> out;
  if (fs::is_directory(kSuite / kind))
    for (const auto& e : fs::directory_iterator(kSuite / kind)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

dec::DecoderOptions options_of(const fs::path& folder) {
  dec::DecoderOptions options;
  std::istringstream args(read_all(folder / "decode_args"));
  std::string word;
  while (args >> word) {
    if (word == "--start") args >> options.start_mesh_index;
    if (word == "--verify") options.verify = true;
    if (word == "--level") {
      int level = 0;
      args >> level;
      const DecoderLimits* limits = level_limits(level);
      if (!limits) ADD_FAILURE() << folder << ": decode_args names no level of clause 10.4";
      else options.limits = *limits;
    }
  }
  return options;
}

void decode_stream_folder(const fs::path& folder) {
  const std::string stream = read_all(folder / "stream.d3dmc");
  std::ostringstream got;
  Md5 whole;
  dec::decode_stream(reinterpret_cast<const uint8_t*>(stream.data()), stream.size(), options_of(folder),
                     [&](const dec::DecodedFrame& f) {
                       got << "frame " << f.frame.mesh_index << " " << to_hex(f.md5) << "\n";
                       hash_record(f.frame, &whole);
                     });
  got << "stream " << to_hex(whole.finish()) << "\n";
  EXPECT_EQ(got.str(), read_all(folder / "expected.md5"));
}

void decode_reject_folder(const fs::path& folder) {
  const std::string stream = read_all(folder / "stream.d3dmc");
  std::string expected = read_all(folder / "expected_error");
  expected.erase(expected.find_last_not_of("\n") + 1);
  try {
    dec::decode_stream(reinterpret_cast<const uint8_t*>(stream.data()), stream.size(), options_of(folder),
                       [](const dec::DecodedFrame&) {});
    ADD_FAILURE() << "decoded without error";
  } catch (const dec::DecodeError& error) {
    EXPECT_EQ(dec::error_class_name(error.error_class()), expected) << error.what();
  }
}

TEST(ConformanceSuite, StreamsDecodeToTheirExpectedHashes) {
  const std::vector<fs::path> streams = folders("streams");
  ASSERT_GE(streams.size(), 10u) << "no conformance streams in " << kSuite;
  for (const fs::path& folder : streams) {
    SCOPED_TRACE(folder.filename().string());
    decode_stream_folder(folder);
  }
}

TEST(ConformanceSuite, RejectStreamsFailWithTheirErrorClass) {
  const std::vector<fs::path> rejects = folders("reject");
  ASSERT_GE(rejects.size(), 8u);
  for (const fs::path& folder : rejects) {
    SCOPED_TRACE(folder.filename().string());
    decode_reject_folder(folder);
  }
}

// Built with the coverage decoder: the whole suite, streams and reject streams, reaches every
// required point, each error class and each order-of-detection decision included.
TEST(ConformanceSuite, SuiteReachesEveryCoveragePoint) {
  ASSERT_TRUE(dec::coverage::kEnabled) << "the test must be built with the coverage decoder";
  for (const char* kind : {"streams", "reject"})
    for (const fs::path& folder : folders(kind)) {
      SCOPED_TRACE(folder.filename().string());
      if (std::string(kind) == "streams") decode_stream_folder(folder);
      else decode_reject_folder(folder);
    }
  const std::vector<std::string> reached = dec::coverage::reached();
  const std::set<std::string> reached_set(reached.begin(), reached.end());
  std::string missing;
  for (const std::string& point : dec::coverage::required_points())
    if (!reached_set.count(point)) missing += " " + point;
  EXPECT_TRUE(missing.empty()) << "coverage points no conformance stream reaches:" << missing;
}

}  // namespace
