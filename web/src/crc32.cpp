// CRC-32 (reflected polynomial 0xEDB88320, initial and final XOR 0xFFFFFFFF), as zlib's crc32.
#include "zlib.h"

#include <array>
#include <cstdint>

namespace {

std::array<uint32_t, 256> make_table() {
  std::array<uint32_t, 256> table{};
  for (uint32_t n = 0; n < 256; ++n) {
    uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}

const std::array<uint32_t, 256> kTable = make_table();

}  // namespace

extern "C" uLong crc32(uLong crc, const Bytef* buf, uInt len) {
  if (buf == nullptr) return 0;
  uint32_t c = uint32_t(crc) ^ 0xFFFFFFFFu;
  for (uInt i = 0; i < len; ++i) c = kTable[(c ^ buf[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}
