#include "md5.h"

#include <algorithm>
#include <cstring>

namespace d3dmc {

namespace {

constexpr uint32_t kSine[64] = {
    0xd76aa478, 0xe8c7b756, 0x242070db, 0xc1bdceee, 0xf57c0faf, 0x4787c62a, 0xa8304613, 0xfd469501,
    0x698098d8, 0x8b44f7af, 0xffff5bb1, 0x895cd7be, 0x6b901122, 0xfd987193, 0xa679438e, 0x49b40821,
    0xf61e2562, 0xc040b340, 0x265e5a51, 0xe9b6c7aa, 0xd62f105d, 0x02441453, 0xd8a1e681, 0xe7d3fbc8,
    0x21e1cde6, 0xc33707d6, 0xf4d50d87, 0x455a14ed, 0xa9e3e905, 0xfcefa3f8, 0x676f02d9, 0x8d2a4c8a,
    0xfffa3942, 0x8771f681, 0x6d9d6122, 0xfde5380c, 0xa4beea44, 0x4bdecfa9, 0xf6bb4b60, 0xbebfbc70,
    0x289b7ec6, 0xeaa127fa, 0xd4ef3085, 0x04881d05, 0xd9d4d039, 0xe6db99e5, 0x1fa27cf8, 0xc4ac5665,
    0xf4292244, 0x432aff97, 0xab9423a7, 0xfc93a039, 0x655b59c3, 0x8f0ccc92, 0xffeff47d, 0x85845dd1,
    0x6fa87e4f, 0xfe2ce6e0, 0xa3014314, 0x4e0811a1, 0xf7537e82, 0xbd3af235, 0x2ad7d2bb, 0xeb86d391};

uint32_t rotl(uint32_t x, int c) { return (x << c) | (x >> (32 - c)); }

inline uint32_t load_le32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

// The four auxiliary functions of RFC 1321, 3.4.
inline uint32_t fun_f(uint32_t x, uint32_t y, uint32_t z) { return z ^ (x & (y ^ z)); }
inline uint32_t fun_g(uint32_t x, uint32_t y, uint32_t z) { return y ^ (z & (x ^ y)); }
inline uint32_t fun_h(uint32_t x, uint32_t y, uint32_t z) { return x ^ y ^ z; }
inline uint32_t fun_i(uint32_t x, uint32_t y, uint32_t z) { return y ^ (x | ~z); }

}  // namespace

Md5::Md5() : state_{0x67452301, 0xefcdab89, 0x98badcfe, 0x10325476} {}

// One 64-byte block, the four rounds of RFC 1321 written out so that the word index, the
// shift and the function of every step are constants.
void Md5::block(const uint8_t* p) {
  uint32_t m[16];
  for (int i = 0; i < 16; ++i) m[i] = load_le32(p + 4 * i);
  uint32_t a = state_[0], b = state_[1], c = state_[2], d = state_[3];
#define D3DMC_MD5_STEP(fun, w, x, y, z, i, g, s) w = x + rotl(w + fun(x, y, z) + kSine[i] + m[g], s)
#define D3DMC_MD5_FOUR(fun, i, g0, g1, g2, g3, s0, s1, s2, s3) \
  D3DMC_MD5_STEP(fun, a, b, c, d, i, g0, s0);                  \
  D3DMC_MD5_STEP(fun, d, a, b, c, i + 1, g1, s1);              \
  D3DMC_MD5_STEP(fun, c, d, a, b, i + 2, g2, s2);              \
  D3DMC_MD5_STEP(fun, b, c, d, a, i + 3, g3, s3)
  // Round 1: word i.
  D3DMC_MD5_FOUR(fun_f, 0, 0, 1, 2, 3, 7, 12, 17, 22);
  D3DMC_MD5_FOUR(fun_f, 4, 4, 5, 6, 7, 7, 12, 17, 22);
  D3DMC_MD5_FOUR(fun_f, 8, 8, 9, 10, 11, 7, 12, 17, 22);
  D3DMC_MD5_FOUR(fun_f, 12, 12, 13, 14, 15, 7, 12, 17, 22);
  // Round 2: word (5 i + 1) mod 16.
  D3DMC_MD5_FOUR(fun_g, 16, 1, 6, 11, 0, 5, 9, 14, 20);
  D3DMC_MD5_FOUR(fun_g, 20, 5, 10, 15, 4, 5, 9, 14, 20);
  D3DMC_MD5_FOUR(fun_g, 24, 9, 14, 3, 8, 5, 9, 14, 20);
  D3DMC_MD5_FOUR(fun_g, 28, 13, 2, 7, 12, 5, 9, 14, 20);
  // Round 3: word (3 i + 5) mod 16.
  D3DMC_MD5_FOUR(fun_h, 32, 5, 8, 11, 14, 4, 11, 16, 23);
  D3DMC_MD5_FOUR(fun_h, 36, 1, 4, 7, 10, 4, 11, 16, 23);
  D3DMC_MD5_FOUR(fun_h, 40, 13, 0, 3, 6, 4, 11, 16, 23);
  D3DMC_MD5_FOUR(fun_h, 44, 9, 12, 15, 2, 4, 11, 16, 23);
  // Round 4: word 7 i mod 16.
  D3DMC_MD5_FOUR(fun_i, 48, 0, 7, 14, 5, 6, 10, 15, 21);
  D3DMC_MD5_FOUR(fun_i, 52, 12, 3, 10, 1, 6, 10, 15, 21);
  D3DMC_MD5_FOUR(fun_i, 56, 8, 15, 6, 13, 6, 10, 15, 21);
  D3DMC_MD5_FOUR(fun_i, 60, 4, 11, 2, 9, 6, 10, 15, 21);
#undef D3DMC_MD5_FOUR
#undef D3DMC_MD5_STEP
  state_[0] += a;
  state_[1] += b;
  state_[2] += c;
  state_[3] += d;
}

void Md5::update(const void* data, size_t size) {
  const uint8_t* p = static_cast<const uint8_t*>(data);
  length_bytes_ += size;
  if (buffered_ > 0) {
    const size_t take = std::min(size, 64 - buffered_);
    std::memcpy(buffer_ + buffered_, p, take);
    buffered_ += take;
    p += take;
    size -= take;
    if (buffered_ < 64) return;
    block(buffer_);
    buffered_ = 0;
  }
  for (; size >= 64; p += 64, size -= 64) block(p);
  std::memcpy(buffer_, p, size);
  buffered_ = size;
}

Md5Digest Md5::finish() {
  const uint64_t bit_length = length_bytes_ * 8;
  const uint8_t pad = 0x80;
  update(&pad, 1);
  const uint8_t zero = 0;
  while (buffered_ != 56) update(&zero, 1);
  uint8_t length[8];
  for (int i = 0; i < 8; ++i) length[i] = uint8_t(bit_length >> (8 * i));
  update(length, 8);
  Md5Digest out;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) out[4 * i + j] = uint8_t(state_[i] >> (8 * j));
  return out;
}

Md5Digest md5(const void* data, size_t size) {
  Md5 h;
  h.update(data, size);
  return h.finish();
}

std::string to_hex(const Md5Digest& digest) {
  static const char* kHex = "0123456789abcdef";
  std::string s;
  for (uint8_t b : digest) {
    s += kHex[b >> 4];
    s += kHex[b & 15];
  }
  return s;
}

}  // namespace d3dmc
