#include "cabac_decoder.h"

#include "cabac_tables.h"
#include "coverage.h"
#include "syntax.h"

namespace d3dmc::dec {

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
    while (k-- > 0) magnitude += int64_t(cabac.decode_bypass()) << k;
  } else {
    D3DMC_COVER("uegk:prefix_only");
  }
  if (magnitude != 0 && cabac.decode_bypass() == 1) magnitude = -magnitude;
  D3DMC_COVER(magnitude < 0 ? "uegk:negative" : magnitude > 0 ? "uegk:positive" : "uegk:zero");
  *value = magnitude;
  return true;
}

}  // namespace d3dmc::dec
