#include "contexts.h"

namespace d3dmc {

// The mv prefix row covers all three components: ctxIdx = 10 + 16 * c + binIdx; the
// mv_residual prefix row likewise: ctxIdx = 59 + 16 * c + binIdx; the rows of the residual
// context classes 1 .. 4 (version 1.3): ctxIdx = 107 + 48 * ( class - 1 ) + 16 * c + binIdx.
const ContextSet kContextSets[kContextSetCount] = {
    {"cell_nonzero_flag", kCtxCellNonzero, kDepthContexts, {0, 1}},
    {"split_flag", kCtxSplit, kDepthContexts, {0, 0}},
    {"cell_mode", kCtxCellMode, kCellModeContexts, {0, 0}},
    {"mv_prefix", kCtxMvPrefix, 3 * kMvPrefixContextsPerComponent, {0, 0}},
    {"cell_mode_bin2", kCtxCellModeBin2, 1, {0, 0}},
    {"mv_residual_prefix", kCtxResidualPrefix, 3 * kMvPrefixContextsPerComponent, {0, 0}},
    {"mv_residual_class_prefix", kCtxResidualClassPrefix, (kResidualContextClasses - 1) * 3 * kMvPrefixContextsPerComponent,
     {0, 0}},
};

ContextTable initial_contexts() {
  ContextTable table{};
  for (const ContextSet& set : kContextSets)
    for (int i = 0; i < set.count; ++i) table[set.offset + i] = set.init;
  return table;
}

}  // namespace d3dmc
