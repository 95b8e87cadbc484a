// The arithmetic decoding engine (clause 9.3.3) and the binarizations of clause 9.2, decoder side.
#pragma once

#include <cstdint>

#include "bit_reader.h"
#include "cabac_tables.h"
#include "contexts.h"

namespace d3dmc::dec {

// codIOffset is kept with lookahead bits below it, value_ = codIOffset * 2^bits_ + the next
// bits_ bits of the data, so that renormalization is a subtraction and the data is read 32 bits
// at a time; the arithmetic is that of 9.3.3 exactly.
class CabacDecoder {
 public:
  // 9.3.3.1: codIRange = 510, codIOffset = read_bits( 9 ). Returns false when codIOffset is
  // 510 or 511, which a conforming stream never has.
  bool init(BitReader* reader) {
    reader_ = reader;
    range_ = kCabacInitialRange;
    value_ = reader_->read_bits_padded(9);
    bits_ = 0;
    bins_ = 0;
    refill();
    return (value_ >> bits_) < 510;
  }

  // 9.3.3.2 DecodeDecision (inline: it is the decoder's innermost loop).
  int decode_decision(ContextState& ctx) {
    ++bins_;
    const uint32_t lps = kRangeTabLps[ctx.p_state_idx][(range_ >> 6) & 3];
    range_ -= lps;
    const uint64_t scaled_range = uint64_t(range_) << bits_;
    int bin;
    if (value_ >= scaled_range) {
      bin = 1 - ctx.val_mps;
      value_ -= scaled_range;
      range_ = lps;
      if (ctx.p_state_idx == 0) ctx.val_mps = uint8_t(1 - ctx.val_mps);
      ctx.p_state_idx = kTransIdxLps[ctx.p_state_idx];
    } else {
      bin = ctx.val_mps;
      ctx.p_state_idx = kTransIdxMps[ctx.p_state_idx];
    }
    if (range_ < 256) {  // 9.3.3.2.1 RenormD: shift until codIRange >= 256
      const int shift = __builtin_clz(range_) - 23;
      range_ <<= shift;
      bits_ -= shift;
      if (bits_ < 16) refill();
    }
    return bin;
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
  // 9.3.3.4 DecodeTerminate.
  int decode_terminate();

  // The stream bit position after the last bit the arithmetic decoder consumed, and whether it
  // lies beyond the data.
  uint64_t consumed_bits() const { return reader_->position() - uint64_t(bits_); }
  bool read_past_end() const { return consumed_bits() > reader_->size_bits(); }

  // Bins decoded since init, the position the trace gives ae(v) elements.
  uint64_t bin_count() const { return bins_; }

 private:
  void refill() {
    value_ = (value_ << 32) | reader_->read_bits_padded(32);
    bits_ += 32;
  }

  BitReader* reader_ = nullptr;
  uint32_t range_ = 0;
  uint64_t value_ = 0;
  int bits_ = 0;
  uint64_t bins_ = 0;
};

// 9.2.2 TU for cell_mode, one context per bin: cMax = 2 with ctx[0], ctx[1]; cMax = 3 (spatial
// prediction enabled) with bin2_ctx for the third bin.
int decode_cell_mode_bins(CabacDecoder& cabac, ContextState* ctx, ContextState* bin2_ctx);

// 9.2.3 signed UEGk: a truncated-unary prefix of at most unary_cutoff context-coded bins
// (bin i uses prefix_ctx[i]), an Exp-Golomb suffix of order eg_order in bypass bins, and a
// bypass sign bin. Returns false on an Exp-Golomb prefix longer than kMaxEgPrefix.
bool decode_uegk(CabacDecoder& cabac, ContextState* prefix_ctx, int unary_cutoff, int eg_order,
                 int64_t* value);

}  // namespace d3dmc::dec
