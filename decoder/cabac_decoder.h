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

// Portable hints: the bin decoding inlined where it is used, error paths kept out of line.
#if defined(__GNUC__) || defined(__clang__)
#define D3DMC_ALWAYS_INLINE inline __attribute__((always_inline))
#define D3DMC_COLD __attribute__((noinline, cold))
#define D3DMC_LIKELY(x) __builtin_expect(!!(x), 1)
#define D3DMC_UNLIKELY(x) __builtin_expect(!!(x), 0)
#else
#define D3DMC_ALWAYS_INLINE inline
#define D3DMC_COLD
#define D3DMC_LIKELY(x) (x)
#define D3DMC_UNLIKELY(x) (x)
#endif

// The engine's tables, indexed by the packed state s = 2 pStateIdx + valMPS of a context, so
// that a decision needs one look-up in lps and one in next.
struct CabacDecodeTables {
  // By s: rangeTabLPS[ pStateIdx ][ qCodIRangeIdx ] (Table 9-2) in byte qCodIRangeIdx, and
  // RenormD's shift after the LPS, for that codIRange, in byte 4 + qCodIRangeIdx.
  uint64_t lps[2 * kCabacStateCount];
  // The context after a bin (Table 9-3, valMPS flipped after an LPS in state 0): [ s ] after
  // the MPS, [ 255 - s ] after the LPS, so that the index's lowest bit is the bin's value.
  ContextState next[4 * kCabacStateCount];
  // RenormD's shift for a codIRange (1 .. 511): until codIRange >= 256 (DecodeTerminate).
  uint8_t renorm_shift[512];
};
extern const CabacDecodeTables kCabacDecodeTables;

// codIOffset is kept at a fixed position of a 64-bit word with lookahead bits of the data below
// it, value_ = codIOffset * 2^kOffsetShift + the next bits_ data bits (then zeros), so that the
// comparisons with codIRange are of constant shifts, renormalization shifts the word, and the
// data is read 32 bits at a time straight from the payload's bytes; the arithmetic is that of
// 9.3.3 exactly. codIOffset < codIRange <= 510 keeps value_ below 2^63.
//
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
    return (value_ >> kOffsetShift) < 510;
  }

  // 9.3.3.2 DecodeDecision, counted in bin_count().
  int decode_decision(ContextState& ctx) {
    ++bins_;
    return decision(ctx);
  }
  // 9.3.3.3 DecodeBypass, counted.
  int decode_bypass() {
    ++bins_;
    return bypass();
  }
  // n consecutive DecodeBypass bins (0 < n <= 16), the first in the most significant bit, counted.
  uint32_t decode_bypass_bins(int n) {
    bins_ += uint64_t(n);
    return bypass_bins(n);
  }
  // 9.3.3.4 DecodeTerminate, counted.
  int decode_terminate();

  // The same bins uncounted, for binarizations that count the bins of a syntax element at once
  // (count_bins()).
  //
  // DecodeDecision: the LPS range and shift are one look-up by the packed state, the state
  // transition one look-up by the packed state and the bin's outcome, and the renormalization
  // shift is selected, not looped.
  D3DMC_ALWAYS_INLINE int decision(ContextState& ctx) {
    const CabacDecodeTables& t = kCabacDecodeTables;
    const unsigned s = 2u * ctx.p_state_idx + ctx.val_mps;
    // The look-up depends on the context alone, not on codIRange: it is out of the chain of
    // dependent steps from one bin to the next.
    const uint64_t lps_word = t.lps[s];
    const unsigned q8 = (range_ >> 3) & 0x18u;  // 8 qCodIRangeIdx
    const uint32_t lps = uint32_t(lps_word >> q8) & 0xFFu;
    const uint32_t mps_range = range_ - lps;  // >= 128: at most one renormalization step
    const uint64_t scaled_range = uint64_t(mps_range) << kOffsetShift;
    // Selections, which compilers may make a branch: most bins are the MPS, and a predicted
    // branch lets the next bin start before this one's comparison is resolved (measured faster
    // than arithmetic masks).
    const bool is_lps = value_ >= scaled_range;
    value_ = is_lps ? value_ - scaled_range : value_;
    range_ = is_lps ? lps : mps_range;
    const uint32_t mps_shift = (mps_range >> 8) ^ 1u;
    const uint32_t lps_shift = uint32_t(lps_word >> (q8 + 32)) & 0xFFu;
    const int shift = int(is_lps ? lps_shift : mps_shift);
    const unsigned outcome = is_lps ? 255u - s : s;
    ctx = t.next[outcome];
    range_ <<= shift;
    value_ <<= shift;
    bits_ -= shift;
    if (D3DMC_UNLIKELY(bits_ < kMinLookahead)) refill();
    return int(outcome & 1);
  }
  // DecodeBypass: codIOffset doubled with the next bit, codIRange subtracted where it can be.
  D3DMC_ALWAYS_INLINE int bypass() {
    value_ <<= 1;  // below 2^64: codIOffset * 2 + 1 < 2^10
    --bits_;
    const uint64_t scaled_range = uint64_t(range_) << kOffsetShift;
    const uint64_t one = uint64_t(value_ >= scaled_range);
    value_ -= scaled_range & (uint64_t{0} - one);
    if (D3DMC_UNLIKELY(bits_ < kMinLookahead)) refill();
    return int(one);
  }
  // n bypass bins at once (n <= 16): they are the long division of codIOffset * 2^n + the next n
  // bits by codIRange (bin by bin when they are too few to pay for a division).
  D3DMC_ALWAYS_INLINE uint32_t bypass_bins(int n) {
    if (n <= 3) {
      uint32_t bins = 0;
      for (int i = 0; i < n; ++i) bins = (bins << 1) | uint32_t(bypass());
      return bins;
    }
    const uint32_t numerator = uint32_t(value_ >> (kOffsetShift - n));  // < codIRange * 2^n <= 2^25
    const uint32_t bins = numerator / range_;
    value_ = (value_ - ((uint64_t(bins) * range_) << (kOffsetShift - n))) << n;
    bits_ -= n;
    if (D3DMC_UNLIKELY(bits_ < kMinLookahead)) refill();
    return bins;
  }
  void count_bins(uint64_t n) { bins_ += n; }

  // The stream bit position after the last bit the arithmetic decoder consumed, and whether it
  // lies beyond the data.
  uint64_t consumed_bits() const { return next_bit_ - uint64_t(bits_); }
  bool read_past_end() const { return consumed_bits() > size_bits_; }

  // Bins decoded since init, the position the trace gives ae(v) elements.
  uint64_t bin_count() const { return bins_; }

 private:
  static constexpr int kOffsetShift = 54;
  // Every operation consumes at most 16 lookahead bits (bypass_bins( 16 )); a refill adds 32.
  static constexpr int kMinLookahead = 16;

  // The 32 bits of the data from bit position next_bit_ on (zeros past its end), put below the
  // lookahead bits there are.
  void refill() {
    uint32_t word;
    const uint64_t byte = next_bit_ >> 3;
    if (D3DMC_LIKELY(next_bit_ + 64 <= size_bits_)) {
      uint64_t window;  // eight bytes, big-endian
      std::memcpy(&window, data_ + byte, sizeof window);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
      window = __builtin_bswap64(window);
#elif !(defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__)
      window = big_endian_64(data_ + byte);
#endif
      word = uint32_t(window >> (32 - (next_bit_ & 7)));
    } else {
      word = read_tail(data_, size_bits_, next_bit_);
    }
    value_ |= uint64_t(word) << (kOffsetShift - 32 - bits_);
    bits_ += 32;
    next_bit_ += 32;
  }
  static uint64_t big_endian_64(const uint8_t* p) {
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
    return v;
  }
  static uint32_t read_tail(const uint8_t* data, uint64_t size_bits, uint64_t position);

  uint64_t value_ = 0;
  uint32_t range_ = 0;
  int bits_ = 0;  // lookahead bits in value_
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
D3DMC_ALWAYS_INLINE bool decode_uegk(CabacDecoder& cabac, ContextState* prefix_ctx, int unary_cutoff, int eg_order,
                                     int64_t* value) {
  CabacDecoder engine = cabac;  // in registers for the element's bins
  int prefix = 0;
  while (prefix < unary_cutoff && engine.decision(prefix_ctx[prefix]) == 1) ++prefix;
  uint64_t bins = uint64_t(prefix);  // the bins, counted at the end
  int64_t magnitude = prefix;
  if (unary_cutoff == 0) D3DMC_COVER("uegk:cutoff_0");
  if (unary_cutoff == kMaxUnaryCutoff) D3DMC_COVER("uegk:cutoff_max");
  if (eg_order == 0) D3DMC_COVER("uegk:order_0");
  if (eg_order == kMaxEgOrder) D3DMC_COVER("uegk:order_max");
  if (prefix == unary_cutoff) {
    D3DMC_COVER("uegk:suffix");
    int k = eg_order;
    for (;;) {
      ++bins;
      if (engine.bypass() == 0) break;
      magnitude += int64_t{1} << k;
      if (++k - eg_order > kMaxEgPrefix) {
        engine.count_bins(bins);
        cabac = engine;
        return false;
      }
    }
    if (k - eg_order >= 8) D3DMC_COVER("uegk:suffix_long");
    // The k suffix bins, and the sign bin with them when the magnitude cannot be 0.
    const bool sign_follows = magnitude != 0;
    int n = k + (sign_follows ? 1 : 0);
    bins += uint64_t(n);
    uint64_t suffix = 0;
    while (n > 16) {
      suffix = (suffix << 16) | engine.bypass_bins(16);
      n -= 16;
    }
    if (n > 0) suffix = (suffix << n) | engine.bypass_bins(n);
    if (sign_follows) {
      magnitude += int64_t(suffix >> 1);
      if (suffix & 1) magnitude = -magnitude;
    } else {
      magnitude += int64_t(suffix);
      if (magnitude != 0) {
        ++bins;
        if (engine.bypass() == 1) magnitude = -magnitude;
      }
    }
  } else {
    D3DMC_COVER("uegk:prefix_only");
    ++bins;  // the prefix's 0
    if (magnitude != 0) {
      ++bins;
      if (engine.bypass() == 1) magnitude = -magnitude;
    }
  }
  D3DMC_COVER(magnitude < 0 ? "uegk:negative" : magnitude > 0 ? "uegk:positive" : "uegk:zero");
  engine.count_bins(bins);
  cabac = engine;
  *value = magnitude;
  return true;
}

}  // namespace d3dmc::dec
