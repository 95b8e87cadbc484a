#include "cabac_decoder.h"

#include "cabac_tables.h"
#include "coverage.h"
#include "syntax.h"

namespace d3dmc::dec {

const NextStateTable kNextState = [] {
  NextStateTable table{};
  for (int state = 0; state < kCabacStateCount; ++state)
    for (int mps = 0; mps < 2; ++mps) {
      table[0][size_t(2 * state + mps)] = ContextState{kTransIdxMps[state], uint8_t(mps)};
      table[1][size_t(2 * state + mps)] = ContextState{kTransIdxLps[state], uint8_t(state == 0 ? 1 - mps : mps)};
    }
  return table;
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
  const uint64_t scaled_range = uint64_t(range_) << bits_;
  if (value_ >= scaled_range) return 1;  // no renormalization: the stop bit was the last bit read
  if (range_ < 256) {
    const int shift = __builtin_clz(range_) - 23;
    range_ <<= shift;
    bits_ -= shift;
    if (bits_ < 16) refill();
  }
  return 0;
}

int decode_cell_mode_bins(CabacDecoder& cabac, ContextState* ctx, ContextState* bin2_ctx) {
  if (cabac.decode_decision(ctx[0]) == 0) return 0;
  if (cabac.decode_decision(ctx[1]) == 0) return 1;
  if (bin2_ctx == nullptr) return 2;
  return cabac.decode_decision(*bin2_ctx) == 0 ? 2 : 3;
}

}  // namespace d3dmc::dec
