// Rate estimates for the encoder's decisions: the fractional bits CABAC spends on a bin at a
// given context state, and on a motion value under a binarization (clause 9.2.3).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "contexts.h"
#include "syntax.h"

namespace d3dmc::enc {

// -log2 of the probability the state gives the bin (H.264's states: pLPS = 0.5 * a^pStateIdx,
// a = (0.01875 / 0.5)^(1/63)).
double bin_bits(const ContextState& state, int bin);

struct Binarization {
  int unary_cutoff = 2;
  int eg_order = 0;
};

// Bits of every coded value magnitude for each component, at frozen context states.
class ValueRates {
 public:
  ValueRates() = default;  // no component coded, to be assigned
  // prefix_offset: kCtxMvPrefix for motion values, kCtxResidualPrefix for mv_residual.
  ValueRates(const ContextTable& contexts, const Binarization& binarization, int64_t max_magnitude, const bool coded[3],
             int prefix_offset = kCtxMvPrefix);
  double bits(int c, int32_t q) const {
    if (!coded_[c]) return 0;
    const size_t m = size_t(q < 0 ? -q : q);
    if (m < table_[c].size()) return table_[c][m];
    // Past the unary cut-off every magnitude costs the cut-off's prefix ones, its Exp-Golomb
    // suffix and the sign: computed rather than tabulated up to the largest magnitude.
    return ones_at_cutoff_[c] + double(exp_golomb_bits(uint64_t(m) - uint64_t(cutoff_), eg_order_)) + 1;
  }
  // Bits of value's order-k Exp-Golomb code (9.2.3).
  // The length is Floor( Log2( x ) ) of x = ( value >> k ) + 1 >= 1: the position of its
  // highest one (the RD search asks for it for every value past the unary cut-off).
  static int exp_golomb_bits(uint64_t value, int k) {
    const uint64_t x = (value >> k) + 1;
#if defined(__GNUC__)
    const int length = x == 0 ? 0 : 63 - __builtin_clzll(x);
#else
    int length = 0;
    while ((x >> length) > 1) ++length;
#endif
    return 2 * length + 1 + k;
  }

 private:
  std::vector<double> table_[3];  // magnitudes 0 .. Min( cut-off, max_magnitude )
  double ones_at_cutoff_[3] = {0, 0, 0};
  int cutoff_ = 0;
  int eg_order_ = 0;
  bool coded_[3] = {false, false, false};
};

// The paper derives the unary and Exp-Golomb part sizes from the data: the pair that minimizes
// an estimate of the code length of the magnitudes in histogram (context-coded bins at their
// empirical entropy, bypass bins at one bit each).
Binarization choose_binarization(const std::vector<int64_t> histogram[3], const bool coded[3]);
// The same estimate for one binarization (version 1.6: whether the previous P-mesh's will do).
double binarization_bits(const std::vector<int64_t> histogram[3], const bool coded[3], const Binarization& b);
// Bits of an ue(v) code of value.
int ue_bits(uint64_t value);
// Version 1.6 (Annex A.5.1e): whether a P-mesh header inherits from the previous P-mesh's, whose
// quantization and depth must be this one's: where forced (0 or 1; -1: the encoder's choice), or
// where coding the magnitudes (and, with residual_histogram, the residuals) with the previous
// binarizations costs, by the estimate that chose this mesh's, no more than the header bits the
// flag leaves out. When it does, *binarization and *residual become the previous ones.
bool inherit_header(const PHeaderHistory& previous, int quant_bits, int depth_reduction,
                    const std::vector<int64_t> histogram[3], const std::vector<int64_t>* residual_histogram,
                    const bool coded[3], int forced, Binarization* binarization, Binarization* residual);

}  // namespace d3dmc::enc
