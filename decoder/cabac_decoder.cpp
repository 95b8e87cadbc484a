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

bool decode_uegk(CabacDecoder& cabac, ContextState* prefix_ctx, int unary_cutoff, int eg_order,
                 int64_t* value) {
  int64_t magnitude = 0;
  while (magnitude < unary_cutoff && cabac.decode_decision(prefix_ctx[magnitude]) == 1) ++magnitude;
  if (unary_cutoff == 0) D3DMC_COVER("uegk:cutoff_0");
  if (unary_cutoff == kMaxUnaryCutoff) D3DMC_COVER("uegk:cutoff_max");
  if (eg_order == 0) D3DMC_COVER("uegk:order_0");
  if (eg_order == kMaxEgOrder) D3DMC_COVER("uegk:order_max");
  if (magnitude == unary_cutoff) {
    D3DMC_COVER("uegk:suffix");
    int k = eg_order;
    while (cabac.decode_bypass() == 1) {
      magnitude += int64_t{1} << k;
      if (++k - eg_order > kMaxEgPrefix) return false;
    }
    if (k - eg_order >= 8) D3DMC_COVER("uegk:suffix_long");
    // The k suffix bins, and the sign bin with them when the magnitude cannot be 0.
    const bool sign_follows = magnitude != 0;
    int n = k + (sign_follows ? 1 : 0);
    uint64_t bins = 0;
    while (n > 16) {
      bins = (bins << 16) | cabac.decode_bypass_bins(16);
      n -= 16;
    }
    if (n > 0) bins = (bins << n) | cabac.decode_bypass_bins(n);
    if (sign_follows) {
      magnitude += int64_t(bins >> 1);
      if (bins & 1) magnitude = -magnitude;
    } else {
      magnitude += int64_t(bins);
      if (magnitude != 0 && cabac.decode_bypass() == 1) magnitude = -magnitude;
    }
  } else {
    D3DMC_COVER("uegk:prefix_only");
    if (magnitude != 0 && cabac.decode_bypass() == 1) magnitude = -magnitude;
  }
  D3DMC_COVER(magnitude < 0 ? "uegk:negative" : magnitude > 0 ? "uegk:positive" : "uegk:zero");
  *value = magnitude;
  return true;
}

}  // namespace d3dmc::dec
