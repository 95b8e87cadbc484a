// Helpers for tests that take conformance streams apart and put them back together.
#pragma once

#include <zlib.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace d3dmc::test {

inline std::vector<uint8_t> read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline std::vector<uint8_t> conformance_stream(const std::string& name) {
  return read_bytes(std::filesystem::path(D3DMC_SOURCE_DIR) / "conformance" / "streams" / name / "stream.d3dmc");
}

struct Unit {
  int type;
  std::vector<uint8_t> payload;
};

inline uint32_t be32(const uint8_t* p) { return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3]; }
inline void put_be32(std::vector<uint8_t>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (24 - 8 * i)));
}

// unit_size at p (clause 7.3.2): u(32) before version 1.6, then 1 to 5 bytes of 7 bits each, most
// significant first, bit 7 set in all but the last. Sets *bytes to the bytes it takes.
inline uint64_t unit_size_at(const uint8_t* p, int version_minor, size_t* bytes) {
  if (version_minor < 6) {
    *bytes = 4;
    return be32(p);
  }
  uint64_t size = 0;
  size_t n = 0;
  do size = size << 7 | (p[n] & 0x7F);
  while ((p[n++] & 0x80) != 0);
  *bytes = n;
  return size;
}
inline void put_unit_size(std::vector<uint8_t>& out, int version_minor, uint64_t size) {
  if (version_minor < 6) return put_be32(out, uint32_t(size));
  int n = 1;
  while (n < 5 && (size >> (7 * n)) != 0) ++n;
  for (int i = n - 1; i >= 0; --i) out.push_back(uint8_t(((size >> (7 * i)) & 0x7F) | (i > 0 ? 0x80 : 0)));
}

// The units of a well-formed stream, after its 6-byte header.
inline std::vector<Unit> split_units(const std::vector<uint8_t>& s) {
  std::vector<Unit> units;
  for (size_t at = 6; at + 6 <= s.size();) {
    size_t bytes = 0;
    const uint64_t size = unit_size_at(&s[at + 1], s[5], &bytes);
    const size_t payload = at + 1 + bytes;
    units.push_back({s[at], std::vector<uint8_t>(s.begin() + long(payload), s.begin() + long(payload + size))});
    at = payload + size + 4;
  }
  return units;
}

// Appends a unit to `out`, a stream whose 6-byte header is already there.
inline void append_unit(std::vector<uint8_t>& out, int type, const std::vector<uint8_t>& payload) {
  const size_t start = out.size();
  out.push_back(uint8_t(type));
  put_unit_size(out, out[5], payload.size());
  out.insert(out.end(), payload.begin(), payload.end());
  put_be32(out, uint32_t(crc32(crc32(0L, Z_NULL, 0), out.data() + start, uInt(out.size() - start))));
}

inline std::vector<uint8_t> join_units(const std::vector<uint8_t>& original, const std::vector<Unit>& units) {
  std::vector<uint8_t> out(original.begin(), original.begin() + 6);
  for (const Unit& u : units) append_unit(out, u.type, u.payload);
  return out;
}

// I-mesh payload layout (7.3.4): offset of intra_order_mode and of draco_size.
inline size_t order_mode_offset(int version_minor) { return version_minor >= 1 ? 17 : 16; }
inline size_t draco_size_offset(int version_minor) { return order_mode_offset(version_minor) + 1; }

// The Draco bytes of an I-mesh payload, and the payload with them replaced.
inline std::vector<uint8_t> draco_bytes(const std::vector<uint8_t>& payload, int version_minor) {
  const size_t at = draco_size_offset(version_minor);
  const uint32_t size = be32(&payload[at]);
  return std::vector<uint8_t>(payload.begin() + long(at + 4), payload.begin() + long(at + 4 + size));
}
inline std::vector<uint8_t> with_draco(const std::vector<uint8_t>& payload, int version_minor,
                                       const std::vector<uint8_t>& draco) {
  const size_t at = draco_size_offset(version_minor);
  const uint32_t size = be32(&payload[at]);
  std::vector<uint8_t> out(payload.begin(), payload.begin() + long(at));
  put_be32(out, uint32_t(draco.size()));
  out.insert(out.end(), draco.begin(), draco.end());
  out.insert(out.end(), payload.begin() + long(at + 4 + size), payload.end());
  return out;
}

// Draco's varint, as its headers carry counts.
inline std::vector<uint8_t> varint(uint32_t v) {
  std::vector<uint8_t> out;
  do {
    out.push_back(uint8_t((v & 0x7F) | (v >= 0x80 ? 0x80 : 0)));
    v >>= 7;
  } while (v);
  return out;
}

}  // namespace d3dmc::test
