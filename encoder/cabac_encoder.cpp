#include "cabac_encoder.h"

#include "cabac_tables.h"

namespace d3dmc::enc {

void CabacEncoder::put_bit(uint32_t bit) {
  if (first_bit_) first_bit_ = false;
  else writer_->write_bit(bit);
  for (; outstanding_ > 0; --outstanding_) writer_->write_bit(1 - bit);
}

void CabacEncoder::renormalize() {
  while (range_ < 256) {
    if (low_ < 256) {
      put_bit(0);
    } else if (low_ >= 512) {
      low_ -= 512;
      put_bit(1);
    } else {
      low_ -= 256;
      ++outstanding_;
    }
    range_ <<= 1;
    low_ <<= 1;
  }
}

void CabacEncoder::encode_decision(ContextState& ctx, int bin) {
  ++bins_;
  const uint32_t lps = kRangeTabLps[ctx.p_state_idx][(range_ >> 6) & 3];
  range_ -= lps;
  if (bin != ctx.val_mps) {
    low_ += range_;
    range_ = lps;
    if (ctx.p_state_idx == 0) ctx.val_mps = uint8_t(1 - ctx.val_mps);
    ctx.p_state_idx = kTransIdxLps[ctx.p_state_idx];
  } else {
    ctx.p_state_idx = kTransIdxMps[ctx.p_state_idx];
  }
  renormalize();
}

void CabacEncoder::encode_bypass(int bin) {
  ++bins_;
  low_ <<= 1;
  if (bin) low_ += range_;
  if (low_ >= 1024) {
    put_bit(1);
    low_ -= 1024;
  } else if (low_ < 512) {
    put_bit(0);
  } else {
    low_ -= 512;
    ++outstanding_;
  }
}

void CabacEncoder::encode_terminate(int bin) {
  ++bins_;
  range_ -= 2;
  if (!bin) {
    renormalize();
    return;
  }
  low_ += range_;
  range_ = 2;  // EncodeFlush
  renormalize();
  put_bit((low_ >> 9) & 1);
  writer_->write_bits(((low_ >> 7) & 3) | 1, 2);
}

void encode_cell_mode_bins(CabacEncoder& cabac, ContextState* ctx, ContextState* bin2_ctx, int mode) {
  cabac.encode_decision(ctx[0], mode > 0);
  if (mode > 0) cabac.encode_decision(ctx[1], mode > 1);
  if (mode > 1 && bin2_ctx != nullptr) cabac.encode_decision(*bin2_ctx, mode > 2);
}

void encode_uegk(CabacEncoder& cabac, ContextState* prefix_ctx, int unary_cutoff, int eg_order, int64_t value) {
  const int64_t magnitude = value < 0 ? -value : value;
  const int64_t prefix = magnitude < unary_cutoff ? magnitude : unary_cutoff;
  for (int64_t i = 0; i < prefix; ++i) cabac.encode_decision(prefix_ctx[i], 1);
  if (prefix < unary_cutoff) {
    cabac.encode_decision(prefix_ctx[prefix], 0);
  } else {
    int64_t suffix = magnitude - unary_cutoff;
    int k = eg_order;
    while (suffix >= (int64_t{1} << k)) {
      cabac.encode_bypass(1);
      suffix -= int64_t{1} << k;
      ++k;
    }
    cabac.encode_bypass(0);
    while (k-- > 0) cabac.encode_bypass(int(suffix >> k) & 1);
  }
  if (magnitude != 0) cabac.encode_bypass(value < 0);
}

}  // namespace d3dmc::enc
