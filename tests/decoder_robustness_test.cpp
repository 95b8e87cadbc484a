// Malformed streams get a clear error, never undefined behaviour: conformance streams mutated
// inside their payloads, with the CRC-32 recomputed so that the mutation reaches the parsers.
// Every decode must end normally or with a DecodeError. (Run under ASan/UBSan for the full check.)
#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "decoder.h"

namespace fs = std::filesystem;
using namespace d3dmc;

namespace {

std::vector<uint8_t> read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Recomputes the CRC of every unit whose header is still readable.
void fix_crcs(std::vector<uint8_t>& s) {
  for (size_t at = 6; at + 9 <= s.size();) {
    const size_t size = size_t(s[at + 1]) << 24 | size_t(s[at + 2]) << 16 | size_t(s[at + 3]) << 8 | s[at + 4];
    if (at + 9 + size > s.size()) return;
    const uint32_t crc = uint32_t(crc32(crc32(0L, Z_NULL, 0), s.data() + at, uInt(5 + size)));
    for (int i = 0; i < 4; ++i) s[at + 5 + size + size_t(i)] = uint8_t(crc >> (24 - 8 * i));
    at += 9 + size;
  }
}

TEST(DecoderRobustness, MutatedPayloadsEndInADecodeError) {
  const fs::path suite = fs::path(D3DMC_SOURCE_DIR) / "conformance" / "streams";
  std::mt19937 rng(2026);
  int decoded = 0, rejected = 0;
  for (const char* name : {"BASIC_A_1", "MODES_A_1", "BINAR_A_1", "ORDER_B_1", "SMALL_A_1", "TIME_A_1", "TOOLS_A_1",
                           "TOOLS_C_1", "TOOLS_D_1", "MAP_B_1", "MAP_C_1"}) {
    const std::vector<uint8_t> original = read_file(suite / name / "stream.d3dmc");
    ASSERT_FALSE(original.empty()) << name;
    for (int trial = 0; trial < 150; ++trial) {
      std::vector<uint8_t> s = original;
      const int flips = 1 + int(rng() % 4);
      for (int f = 0; f < flips; ++f) {
        const size_t at = 6 + rng() % (s.size() - 6);
        s[at] = trial % 3 == 0 ? uint8_t(rng()) : uint8_t(s[at] ^ (1u << (rng() % 8)));
      }
      fix_crcs(s);
      try {
        dec::decode_stream(s.data(), s.size(), {}, [](const dec::DecodedFrame&) {});
        ++decoded;
      } catch (const dec::DecodeError& error) {
        ++rejected;
        EXPECT_NE(std::string(error.what()).find(dec::error_class_name(error.error_class())), std::string::npos);
      }
    }
  }
  EXPECT_GT(rejected, 0);
  std::printf("%d mutated streams decoded, %d rejected\n", decoded, rejected);
}

}  // namespace
