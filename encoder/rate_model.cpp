#include "rate_model.h"

#include <algorithm>
#include <cmath>

#include "syntax.h"

namespace d3dmc::enc {

namespace {

struct StateBits {
  double mps[64];
  double lps[64];
  StateBits() {
    const double a = std::pow(0.01875 / 0.5, 1.0 / 63);
    for (int s = 0; s < 64; ++s) {
      const double p_lps = 0.5 * std::pow(a, s);
      lps[s] = -std::log2(p_lps);
      mps[s] = -std::log2(1 - p_lps);
    }
  }
};
const StateBits kStateBits;

double binary_entropy_bits(double ones, double total) {
  if (ones <= 0 || ones >= total) return 0;
  const double p = ones / total;
  return -total * (p * std::log2(p) + (1 - p) * std::log2(1 - p));
}

}  // namespace

double bin_bits(const ContextState& state, int bin) {
  return bin == state.val_mps ? kStateBits.mps[state.p_state_idx] : kStateBits.lps[state.p_state_idx];
}

ValueRates::ValueRates(const ContextTable& contexts, const Binarization& b, int64_t max_magnitude, const bool coded[3],
                       int prefix_offset) {
  cutoff_ = b.unary_cutoff;
  eg_order_ = b.eg_order;
  const int64_t tabulated = std::min<int64_t>(max_magnitude, b.unary_cutoff);
  for (int c = 0; c < 3; ++c) {
    coded_[c] = coded[c];
    table_[c].resize(size_t(tabulated) + 1);
    const ContextState* prefix = &contexts[prefix_offset + kMvPrefixContextsPerComponent * c];
    double ones = 0;  // bits of the first m prefix ones
    for (int64_t m = 0; m < b.unary_cutoff; ++m) ones_at_cutoff_[c] += bin_bits(prefix[m], 1);
    for (int64_t m = 0; m <= tabulated; ++m) {
      double bits;
      if (m < b.unary_cutoff) {
        bits = ones + bin_bits(prefix[m], 0);
        ones += bin_bits(prefix[m], 1);
      } else {
        bits = ones + exp_golomb_bits(uint64_t(m - b.unary_cutoff), b.eg_order);
      }
      table_[c][size_t(m)] = bits + (m != 0 ? 1 : 0);
    }
  }
}

Binarization choose_binarization(const std::vector<int64_t> histogram_in[3], const bool coded[3]) {
  std::vector<int64_t> histogram[3];  // without trailing empty bins, which cost nothing
  for (int c = 0; c < 3; ++c) {
    size_t used = histogram_in[c].size();
    while (used > 0 && histogram_in[c][used - 1] == 0) --used;
    histogram[c].assign(histogram_in[c].begin(), histogram_in[c].begin() + std::ptrdiff_t(used));
  }
  // The Exp-Golomb part by intervals of equal code length: with at_most[ c ][ m ] the number of
  // magnitudes below m, the magnitudes u + v whose suffix value v has (v >> k) + 1 in
  // [ 2^j, 2^(j+1) ) all cost 2 j + 1 + k bits.
  std::vector<int64_t> below[3];
  double total[3] = {0, 0, 0};
  for (int c = 0; c < 3; ++c) {
    below[c].assign(histogram[c].size() + 1, 0);
    for (size_t m = 0; m < histogram[c].size(); ++m) {
      total[c] += double(histogram[c][m]);
      below[c][m + 1] = below[c][m] + histogram[c][m];
    }
  }
  auto count = [&](int c, uint64_t lo, uint64_t hi) {
    const uint64_t size = histogram[c].size();
    return below[c][size_t(std::min(hi, size))] - below[c][size_t(std::min(lo, size))];
  };
  // The unary part's bins, the same for every cut-off that reaches them and every order:
  // unary[ c ][ i ] the entropy of bin i, for the bins before the magnitudes run out (reached).
  double unary[3][kMaxUnaryCutoff];
  int reached[3] = {0, 0, 0};
  for (int c = 0; c < 3; ++c) {
    const std::vector<int64_t>& h = histogram[c];
    double at_least = total[c];
    for (int i = 0; i < kMaxUnaryCutoff && at_least > 0; ++i) {
      const double equal = i < int(h.size()) ? double(h[size_t(i)]) : 0;
      unary[c][i] = binary_entropy_bits(at_least - equal, at_least);
      at_least -= equal;
      reached[c] = i + 1;
    }
  }
  Binarization best_binarization;
  double best = -1;
  for (int u = 0; u <= kMaxUnaryCutoff; ++u)
    for (int k = 0; k <= kMaxEgOrder; ++k) {
      double bits = 0;
      for (int c = 0; c < 3; ++c) {
        if (!coded[c]) continue;
        const std::vector<int64_t>& h = histogram[c];
        for (int i = 0; i < std::min(u, reached[c]); ++i) bits += unary[c][i];
        int64_t suffix_bits = 0;
        for (int j = 0;; ++j) {
          const uint64_t lo = uint64_t(u) + (((uint64_t{1} << j) - 1) << k);
          if (lo >= h.size()) break;
          const uint64_t hi = uint64_t(u) + (((uint64_t{1} << (j + 1)) - 1) << k);
          suffix_bits += int64_t(2 * j + 1 + k) * count(c, lo, hi);
        }
        bits += double(suffix_bits);
      }
      if (best < 0 || bits < best) {
        best = bits;
        best_binarization = {u, k};
      }
    }
  return best_binarization;
}

double binarization_bits(const std::vector<int64_t> histogram[3], const bool coded[3], const Binarization& b) {
  double bits = 0;
  for (int c = 0; c < 3; ++c) {
    if (!coded[c]) continue;
    const std::vector<int64_t>& h = histogram[c];
    double at_least = 0;
    for (int64_t n : h) at_least += double(n);
    for (int i = 0; i < b.unary_cutoff && at_least > 0; ++i) {
      const double equal = i < int(h.size()) ? double(h[size_t(i)]) : 0;
      bits += binary_entropy_bits(at_least - equal, at_least);
      at_least -= equal;
    }
    for (size_t m = size_t(std::max(b.unary_cutoff, 0)); m < h.size(); ++m) {
      if (h[m] == 0) continue;
      const uint64_t x = ((uint64_t(m) - uint64_t(b.unary_cutoff)) >> b.eg_order) + 1;
      int j = 0;
      while ((x >> (j + 1)) != 0) ++j;
      bits += double(h[m]) * double(2 * j + 1 + b.eg_order);
    }
  }
  return bits;
}

bool inherit_header(const PHeaderHistory& previous, int quant_bits, int depth_reduction,
                    const std::vector<int64_t> histogram[3], const std::vector<int64_t>* residual_histogram,
                    const bool coded[3], int forced, Binarization* binarization, Binarization* residual) {
  if (previous.mv_quant_bits != quant_bits || previous.octree_depth_reduction != depth_reduction) return false;
  const Binarization motion{previous.mv_unary_cutoff, previous.mv_eg_order};
  const Binarization residuals{previous.residual_unary_cutoff, previous.residual_eg_order};
  bool inherit = forced == 1;
  if (forced < 0) {
    double extra = binarization_bits(histogram, coded, motion) - binarization_bits(histogram, coded, *binarization);
    double saved = double(info(SyntaxElement::mv_quant_bits).bits + ue_bits(uint64_t(depth_reduction)) +
                          info(SyntaxElement::mv_unary_cutoff).bits + info(SyntaxElement::mv_eg_order).bits);
    if (residual_histogram) {
      extra += binarization_bits(residual_histogram, coded, residuals) -
               binarization_bits(residual_histogram, coded, *residual);
      saved += info(SyntaxElement::residual_unary_cutoff).bits + info(SyntaxElement::residual_eg_order).bits;
    }
    inherit = extra <= saved;
  }
  if (inherit) {
    *binarization = motion;
    if (residual_histogram) *residual = residuals;
  }
  return inherit;
}

int ue_bits(uint64_t value) {
  int j = 0;
  while (((value + 1) >> (j + 1)) != 0) ++j;
  return 2 * j + 1;
}

}  // namespace d3dmc::enc
