// The arithmetic encoding engine (H.264 clause 9.3.4) and the binarizations of clause 9.2,
// encoder side.
#pragma once

#include <cstdint>

#include "bit_writer.h"
#include "contexts.h"

namespace d3dmc::enc {

class CabacEncoder {
 public:
  explicit CabacEncoder(BitWriter* writer) : writer_(writer) {}

  void encode_decision(ContextState& ctx, int bin);
  void encode_bypass(int bin);
  // A terminating bin; bin = 1 also flushes the engine (EncodeFlush), ending the data with
  // the stop bit.
  void encode_terminate(int bin);

  uint64_t bin_count() const { return bins_; }

 private:
  void renormalize();
  void put_bit(uint32_t bit);

  BitWriter* writer_;
  uint32_t low_ = 0;
  uint32_t range_ = 510;
  bool first_bit_ = true;
  uint64_t outstanding_ = 0;
  uint64_t bins_ = 0;
};

// bin2_ctx: the third bin's context when spatial prediction is enabled (cMax = 3), else null.
void encode_cell_mode_bins(CabacEncoder& cabac, ContextState* ctx, ContextState* bin2_ctx, int mode);
void encode_uegk(CabacEncoder& cabac, ContextState* prefix_ctx, int unary_cutoff, int eg_order, int64_t value);

}  // namespace d3dmc::enc
