// Context variables of the P-mesh data (clause 9.3.1): their index ranges and initial states.
#pragma once

#include <array>
#include <cstdint>

namespace d3dmc {

struct ContextState {
  uint8_t p_state_idx;
  uint8_t val_mps;
};

// One row of Table 9-1: a syntax element's contexts are ctxIdx = offset + ctxInc.
struct ContextSet {
  const char* syntax_element;
  int offset;
  int count;
  ContextState init;
};

inline constexpr int kDepthContexts = 4;  // ctxInc = Min( depth, 3 )
inline constexpr int kCellModeContexts = 2;
inline constexpr int kMvPrefixContextsPerComponent = 16;

inline constexpr int kCtxCellNonzero = 0;
inline constexpr int kCtxSplit = kCtxCellNonzero + kDepthContexts;
inline constexpr int kCtxCellMode = kCtxSplit + kDepthContexts;
inline constexpr int kCtxMvPrefix = kCtxCellMode + kCellModeContexts;  // + 16 * c + binIdx
// Version 1.1 (spatial prediction): the third cell_mode bin and the mv_residual prefixes.
inline constexpr int kCtxCellModeBin2 = kCtxMvPrefix + 3 * kMvPrefixContextsPerComponent;
inline constexpr int kCtxResidualPrefix = kCtxCellModeBin2 + 1;  // + 16 * c + binIdx
// Version 1.3 (residual contexts): the mv_residual prefixes of context classes 1 .. 4; class 0
// is kCtxResidualPrefix. + 48 * ( class - 1 ) + 16 * c + binIdx.
inline constexpr int kResidualContextClasses = 5;
inline constexpr int kCtxResidualClassPrefix = kCtxResidualPrefix + 3 * kMvPrefixContextsPerComponent;
inline constexpr int kContextCount =
    kCtxResidualClassPrefix + (kResidualContextClasses - 1) * 3 * kMvPrefixContextsPerComponent;

// 9.3.2 (version 1.3, residual_context_enabled_flag): the context class of component c of an
// mv_residual from its n neighbours decoded before it in predicted cells and the sum of the
// magnitudes of their mv_residual in c: 0 without such a neighbour, else by their mean
// magnitude: below 1, below 2.5, below 6, or more.
// The thresholds are nested (sum >= 6 n implies 2 sum >= 5 n implies sum >= n), so the class is
// one more than the thresholds passed, counted without a branch: the decoder and the RD search
// take it for every component of every predicted vertex, and its outcome is hard to predict.
inline constexpr int residual_context_class(int64_t n, int64_t sum) {
  return int(n != 0) * (1 + int(sum >= n) + int(2 * sum >= 5 * n) + int(sum >= 6 * n));
}
// The first context of the mv_residual prefixes of component c in a context class: class 0's
// are kCtxResidualPrefix, and those of classes 1 .. 4 follow them, 3 components a class.
static_assert(kCtxResidualClassPrefix == kCtxResidualPrefix + 3 * kMvPrefixContextsPerComponent);
inline constexpr int residual_prefix_context(int context_class, int c) {
  return kCtxResidualPrefix + 3 * kMvPrefixContextsPerComponent * context_class + kMvPrefixContextsPerComponent * c;
}

inline constexpr int kContextSetCount = 7;
extern const ContextSet kContextSets[kContextSetCount];

using ContextTable = std::array<ContextState, kContextCount>;

// 9.3.1.2: the states every context takes at an I-mesh.
ContextTable initial_contexts();

}  // namespace d3dmc
