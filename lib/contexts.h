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
inline constexpr int kContextCount = kCtxResidualPrefix + 3 * kMvPrefixContextsPerComponent;

inline constexpr int kContextSetCount = 6;
extern const ContextSet kContextSets[kContextSetCount];

using ContextTable = std::array<ContextState, kContextCount>;

// 9.3.1.2: the states every context takes at an I-mesh.
ContextTable initial_contexts();

}  // namespace d3dmc
