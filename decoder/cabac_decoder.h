// The arithmetic decoding engine (clause 9.3.3) and the binarizations of clause 9.2, decoder side.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>

#include "bit_reader.h"
#include "cabac_tables.h"
#include "contexts.h"
#include "coverage.h"
#include "syntax.h"

namespace d3dmc::dec {

// codIOffset is kept with lookahead bits below it, value_ = codIOffset * 2^bits_ + the next
// bits_ bits of the data, so that renormalization is a subtraction and the data is read 32 bits
// at a time straight from the payload's bytes; the arithmetic is that of 9.3.3 exactly.
// The state after a bin: [ 0 ] after the MPS, [ 1 ] after the LPS, by 2 pStateIdx + valMPS
// (Table 9-3, valMPS flipped after an LPS in state 0).
using NextStateTable = std::array<std::array<ContextState, 2 * kCabacStateCount>, 2>;
extern const NextStateTable kNextState;

// The engine is a small value type: the binarizations below copy it into a local for the bins
// of one syntax element and back, so that its state lives in registers while context variables
// (bytes, which may alias anything) are updated.
class CabacDecoder {
 public:
  // 9.3.3.1: codIRange = 510, codIOffset = read_bits( 9 ). Returns false when codIOffset is
  // 510 or 511, which a conforming stream never has. The engine reads the reader's data from
  // its position on; consumed_bits() tells where to continue afterwards.
  bool init(BitReader* reader) {
    data_ = reader->data();
    size_bits_ = reader->size_bits();
    next_bit_ = reader->position();
    range_ = kCabacInitialRange;
    value_ = 0;
    bits_ = -9;  // the 9 bits of codIOffset come with the first refill
    bins_ = 0;
    refill();
    return (value_ >> bits_) < 510;
  }

  // 9.3.3.2 DecodeDecision (inline: it is the decoder's innermost loop). Branch-light: the
  // MPS and LPS paths are selected by a mask, the state transition is one table look-up on
  // ( pStateIdx, valMPS ) and the renormalization shift is counted, not looped.
  int decode_decision(ContextState& ctx) {
    ++bins_;
    const unsigned state = ctx.p_state_idx;
    const unsigned mps = ctx.val_mps;
    const uint32_t lps = kRangeTabLps[state][(range_ >> 6) & 3];
    const uint32_t mps_range = range_ - lps;
    const uint64_t scaled_range = uint64_t(mps_range) << bits_;
    const unsigned is_lps = value_ >= scaled_range;
    value_ -= scaled_range & (uint64_t{0} - is_lps);
    range_ = is_lps ? lps : mps_range;
    ctx = kNextState[is_lps][2 * state + mps];
    // 9.3.3.2.1 RenormD: shift until codIRange >= 256 (codIRange >= 6 here).
    const int shift = renorm_shift(range_);
    range_ <<= shift;
    bits_ -= shift;
    if (bits_ < 16) refill();
    return int(mps ^ is_lps);
  }
  // 9.3.3.3 DecodeBypass.
  int decode_bypass() {
    ++bins_;
    if (--bits_ < 16) refill();
    const uint64_t scaled_range = uint64_t(range_) << bits_;
    if (value_ >= scaled_range) {
      value_ -= scaled_range;
      return 1;
    }
    return 0;
  }
  // n consecutive DecodeBypass bins (0 < n <= 16), the first in the most significant bit.
  // Bypass decoding doubles codIOffset and subtracts codIRange where it can: n of them are the
  // long division of codIOffset * 2^n + the next n bits by codIRange, done at once (bin by bin
  // when they are too few to pay for a division).
  uint32_t decode_bypass_bins(int n) {
    if (n <= 3) {
      uint32_t bins = 0;
      for (int i = 0; i < n; ++i) bins = (bins << 1) | uint32_t(decode_bypass());
      return bins;
    }
    bins_ += uint64_t(n);
    bits_ -= n;
    const uint32_t numerator = uint32_t(value_ >> bits_);  // < codIRange * 2^n <= 2^25
    const uint32_t bins = numerator / range_;
    value_ -= (uint64_t(bins) * range_) << bits_;
    if (bits_ < 16) refill();
    return bins;
  }
  // 9.3.3.4 DecodeTerminate.
  int decode_terminate();

  // The stream bit position after the last bit the arithmetic decoder consumed, and whether it
  // lies beyond the data.
  uint64_t consumed_bits() const { return next_bit_ - uint64_t(bits_); }
  bool read_past_end() const { return consumed_bits() > size_bits_; }

  // Bins decoded since init, the position the trace gives ae(v) elements.
  uint64_t bin_count() const { return bins_; }

 private:
  static int renorm_shift(uint32_t range) {
    const int shift = __builtin_clz(range) - 23;
    return shift > 0 ? shift : 0;
  }
  // The 32 bits of the data from bit position next_bit_ on (zeros past its end).
  void refill() {
    uint32_t word;
    const uint64_t byte = next_bit_ >> 3;
    if (next_bit_ + 64 <= size_bits_) {
      uint64_t window;  // eight bytes, big-endian
      std::memcpy(&window, data_ + byte, sizeof window);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
      window = __builtin_bswap64(window);
#endif
      word = uint32_t(window >> (32 - (next_bit_ & 7)));
    } else {
      word = read_tail(data_, size_bits_, next_bit_);
    }
    value_ = (value_ << 32) | word;
    bits_ += 32;
    next_bit_ += 32;
  }
  static uint32_t read_tail(const uint8_t* data, uint64_t size_bits, uint64_t position);

  uint32_t range_ = 0;
  uint64_t value_ = 0;
  int bits_ = 0;
  uint64_t bins_ = 0;
  uint64_t next_bit_ = 0;  // of the first data bit not yet in value_
  const uint8_t* data_ = nullptr;
  uint64_t size_bits_ = 0;
};

// 9.2.2 TU for cell_mode, one context per bin: cMax = 2 with ctx[0], ctx[1]; cMax = 3 (spatial
// prediction enabled) with bin2_ctx for the third bin.
int decode_cell_mode_bins(CabacDecoder& cabac, ContextState* ctx, ContextState* bin2_ctx);

// 9.2.3 signed UEGk: a truncated-unary prefix of at most unary_cutoff context-coded bins
// (bin i uses prefix_ctx[i]), an Exp-Golomb suffix of order eg_order in bypass bins, and a
// bypass sign bin. Returns false on an Exp-Golomb prefix longer than kMaxEgPrefix.
inline bool decode_uegk(CabacDecoder& cabac, ContextState* prefix_ctx, int unary_cutoff, int eg_order,
                        int64_t* value) {
  CabacDecoder engine = cabac;  // in registers for the element's bins
  int64_t magnitude = 0;
  while (magnitude < unary_cutoff && engine.decode_decision(prefix_ctx[magnitude]) == 1) ++magnitude;
  if (unary_cutoff == 0) D3DMC_COVER("uegk:cutoff_0");
  if (unary_cutoff == kMaxUnaryCutoff) D3DMC_COVER("uegk:cutoff_max");
  if (eg_order == 0) D3DMC_COVER("uegk:order_0");
  if (eg_order == kMaxEgOrder) D3DMC_COVER("uegk:order_max");
  if (magnitude == unary_cutoff) {
    D3DMC_COVER("uegk:suffix");
    int k = eg_order;
    while (engine.decode_bypass() == 1) {
      magnitude += int64_t{1} << k;
      if (++k - eg_order > kMaxEgPrefix) {
        cabac = engine;
        return false;
      }
    }
    if (k - eg_order >= 8) D3DMC_COVER("uegk:suffix_long");
    // The k suffix bins, and the sign bin with them when the magnitude cannot be 0.
    const bool sign_follows = magnitude != 0;
    int n = k + (sign_follows ? 1 : 0);
    uint64_t bins = 0;
    while (n > 16) {
      bins = (bins << 16) | engine.decode_bypass_bins(16);
      n -= 16;
    }
    if (n > 0) bins = (bins << n) | engine.decode_bypass_bins(n);
    if (sign_follows) {
      magnitude += int64_t(bins >> 1);
      if (bins & 1) magnitude = -magnitude;
    } else {
      magnitude += int64_t(bins);
      if (magnitude != 0 && engine.decode_bypass() == 1) magnitude = -magnitude;
    }
  } else {
    D3DMC_COVER("uegk:prefix_only");
    if (magnitude != 0 && engine.decode_bypass() == 1) magnitude = -magnitude;
  }
  D3DMC_COVER(magnitude < 0 ? "uegk:negative" : magnitude > 0 ? "uegk:positive" : "uegk:zero");
  cabac = engine;
  *value = magnitude;
  return true;
}

}  // namespace d3dmc::dec
