// The integer divisions of clause 8.4.7 and 8.4.7.1, shared by the octree decoding and affine
// prediction.
#pragma once

#include <array>
#include <cstdint>

namespace d3dmc::dec {

// The integer quotients of 8.4.7 (a >= 0, d >= 1) without a division where they can: with
// M = Ceil( 2^40 / d ), ( a * M ) >> 40 = Floor( a / d ) whenever a < 2^24 and d <= 2^16, as
// a * M / 2^40 exceeds a / d by less than 2^-16 <= 1 / d, too little to reach the next integer.
inline constexpr int kReciprocals = 1024;
inline const std::array<uint64_t, kReciprocals> kReciprocal = [] {
  std::array<uint64_t, kReciprocals> m{};
  for (uint64_t d = 1; d < uint64_t(kReciprocals); ++d) m[d] = ((uint64_t{1} << 40) + d - 1) / d;
  return m;
}();

inline int64_t quotient(int64_t a, int64_t d) {
  if (a < (int64_t{1} << 24) && d < kReciprocals) return int64_t((uint64_t(a) * kReciprocal[size_t(d)]) >> 40);
  return a / d;
}

// 8.4.7 Round( a / d ) for either sign of a: Sign( a ) * ( ( Abs( a ) + bias ) / d ).
inline int64_t signed_quotient(int64_t a, int64_t bias, int64_t d) {
  const int64_t magnitude = quotient((a < 0 ? -a : a) + bias, d);
  return a < 0 ? -magnitude : magnitude;
}

}  // namespace d3dmc::dec
