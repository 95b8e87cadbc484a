#include "cabac_decoder.h"

#include "cabac_tables.h"
#include "coverage.h"
#include "syntax.h"

namespace d3dmc::dec {

const CabacDecodeTables kCabacDecodeTables = [] {
  CabacDecodeTables t{};
  for (int state = 0; state < kCabacStateCount; ++state)
    for (int mps = 0; mps < 2; ++mps) {
      const int s = 2 * state + mps;
      for (int q = 0; q < 4; ++q) {
        const int lps = kRangeTabLps[state][q];
        int shift = 0;
        while ((lps << shift) < 256) ++shift;
        t.lps[s] |= uint64_t(lps) << (8 * q) | uint64_t(shift) << (8 * (4 + q));
      }
      t.next[s] = ContextState{kTransIdxMps[state], uint8_t(mps)};
      t.next[255 - s] = ContextState{kTransIdxLps[state], uint8_t(state == 0 ? 1 - mps : mps)};
    }
  for (int range = 1; range < 512; ++range) {
    int shift = 0;
    while ((range << shift) < 256) ++shift;
    t.renorm_shift[range] = uint8_t(shift);
  }
  return t;
}();

uint32_t CabacDecoder::read_tail(const uint8_t* data, uint64_t size_bits, uint64_t position) {
  uint32_t word = 0;
  for (int i = 0; i < 32; ++i, ++position)
    word = (word << 1) | (position < size_bits ? (data[position >> 3] >> (7 - (position & 7))) & 1 : 0);
  return word;
}

int CabacDecoder::decode_terminate() {
  ++bins_;
  range_ -= 2;
  const uint64_t scaled_range = uint64_t(range_) << kOffsetShift;
  if (value_ >= scaled_range) return 1;  // no renormalization: the stop bit was the last bit read
  const int shift = kCabacDecodeTables.renorm_shift[range_];
  range_ <<= shift;
  value_ <<= shift;
  bits_ -= shift;
  if (bits_ < kMinLookahead) refill();
  return 0;
}

int decode_cell_mode_bins(CabacDecoder& cabac, ContextState* ctx, ContextState* bin2_ctx) {
  if (cabac.decode_decision(ctx[0]) == 0) return 0;
  if (cabac.decode_decision(ctx[1]) == 0) return 1;
  if (bin2_ctx == nullptr) return 2;
  return cabac.decode_decision(*bin2_ctx) == 0 ? 2 : 3;
}

}  // namespace d3dmc::dec
