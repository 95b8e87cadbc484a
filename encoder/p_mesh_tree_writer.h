// The P-mesh payload's octree and predicted vertices written in the order of 7.3.7 and 7.3.10,
// with what each kind of bin costs (p_mesh_coder.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>

#include "cabac_encoder.h"
#include "contexts.h"
#include "octree_plan.h"
#include "p_mesh_coder.h"
#include "rate_model.h"
#include "spatial_prediction.h"
#include "trace_format.h"

namespace d3dmc::enc {

// Codes a plan in the order of 7.3.7, counting what each kind of bin costs.
class TreeWriter {
 public:
  TreeWriter(CabacEncoder& cabac, ContextTable& contexts, Tracer& trace, const Quantizer& quantizer, int max_depth,
             const Binarization& binarization, const Binarization& residual_binarization, bool spatial,
             PMeshCoded* stats)
      : cabac_(cabac), contexts_(contexts), trace_(trace), quantizer_(quantizer), max_depth_(max_depth),
        binarization_(binarization), residual_binarization_(residual_binarization), spatial_(spatial),
        stats_(*stats) {}

  // 7.3.10 predicted_vertices( ).
  void predicted(const PredictedVertices& p) {
    for (size_t i = 0; i < p.vertices.size(); ++i)
      vector(SyntaxElement::mv_residual, p.residuals[i], trace_.on() ? "[" + std::to_string(p.vertices[i]) + "]" : "",
             p.classes.empty() ? nullptr : &p.classes[i]);
  }

  void cell(const CellPlan& plan, int depth) {
    if (plan.vertices.empty()) return;
    flag(SyntaxElement::cell_nonzero_flag, kCtxCellNonzero + std::min(depth, kDepthContexts - 1), plan.nonzero, depth);
    if (!plan.nonzero) {
      ++stats_.leaf_cells;
      ++stats_.zero_cells;
      return;
    }
    if (depth < max_depth_ && plan.vertices.size() >= 2)
      flag(SyntaxElement::split_flag, kCtxSplit + std::min(depth, kDepthContexts - 1), plan.split, depth);
    if (plan.split) {
      for (const CellPlan& child : plan.children) cell(child, depth + 1);
      return;
    }
    ++stats_.leaf_cells;
    ++stats_.mode_cells[int(plan.mode)];
    const uint64_t position = cabac_.bin_count();
    ContextState* mode_ctx = &contexts_[kCtxCellMode];
    ContextState* bin2_ctx = spatial_ ? &contexts_[kCtxCellModeBin2] : nullptr;
    const int mode = int(plan.mode);
    stats_.bits_modes += bin_bits(mode_ctx[0], mode > 0);
    if (mode > 0) stats_.bits_modes += bin_bits(mode_ctx[1], mode > 1);
    if (mode > 1 && bin2_ctx) stats_.bits_modes += bin_bits(*bin2_ctx, mode > 2);
    encode_cell_mode_bins(cabac_, mode_ctx, bin2_ctx, mode);
    trace_.element(position, SyntaxElement::cell_mode, int(plan.mode));
    switch (plan.mode) {
      case CellMode::direct:
        for (size_t i = 0; i < plan.vertices.size(); ++i)
          vector(SyntaxElement::direct_mv, plan.values[i], trace_.on() ? "[" + std::to_string(plan.vertices[i]) + "]" : "");
        break;
      case CellMode::mean: vector(SyntaxElement::mean_mv, plan.values[0], ""); break;
      case CellMode::trilinear:
        for (int k = 0; k < 8; ++k)
          vector(SyntaxElement::corner_mv, plan.values[k], trace_.on() ? "[" + std::to_string(k) + "]" : "");
        break;
      case CellMode::predicted: break;  // residuals after the octree
    }
  }

 private:
  void flag(SyntaxElement se, int ctx_idx, bool value, int depth) {
    const uint64_t position = cabac_.bin_count();
    stats_.bits_structure += bin_bits(contexts_[ctx_idx], value);
    cabac_.encode_decision(contexts_[ctx_idx], value);
    if (trace_.on()) trace_.element(position, se, value, "[d" + std::to_string(depth) + "]");
  }

  // classes: an mv_residual's context class per component (9.3.2), or null for class 0.
  void vector(SyntaxElement se, const Values& q, const std::string& indices,
              const std::array<uint8_t, 3>* classes = nullptr) {
    const bool residual = se == SyntaxElement::mv_residual;
    const Binarization& binarization_ = residual ? residual_binarization_ : this->binarization_;
    for (int c = 0; c < 3; ++c) {
      if (quantizer_.range[c] == 0) continue;
      ContextState* prefix = &contexts_[residual ? residual_prefix_context(classes ? (*classes)[c] : 0, c)
                                                 : kCtxMvPrefix + kMvPrefixContextsPerComponent * c];
      const int64_t magnitude = std::abs(q[c]);
      for (int64_t i = 0; i < std::min<int64_t>(magnitude + 1, binarization_.unary_cutoff); ++i)
        stats_.bits_vectors += bin_bits(prefix[i], i < magnitude);
      if (magnitude >= binarization_.unary_cutoff) {
        const uint64_t x = (uint64_t(magnitude - binarization_.unary_cutoff) >> binarization_.eg_order) + 1;
        int length = 0;
        while ((x >> length) > 1) ++length;
        stats_.bits_vectors += 2 * length + 1 + binarization_.eg_order;
      }
      stats_.bits_vectors += magnitude != 0;
      const uint64_t position = cabac_.bin_count();
      encode_uegk(cabac_, prefix, binarization_.unary_cutoff, binarization_.eg_order, q[c]);
      if (trace_.on()) trace_.element(position, se, q[c], indices + "[" + std::to_string(c) + "]");
    }
  }

  CabacEncoder& cabac_;
  ContextTable& contexts_;
  Tracer& trace_;
  const Quantizer& quantizer_;
  const int max_depth_;
  const Binarization binarization_;
  const Binarization residual_binarization_;
  const bool spatial_;
  PMeshCoded& stats_;
};

}  // namespace d3dmc::enc
