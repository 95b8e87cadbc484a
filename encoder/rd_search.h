// The RD search of one P-mesh (rd_plan), shared by rd_planner.cpp (its set-up, the octree
// mirrored from 8.4.2, the quantizations tried and the plan of the best) and rd_sweep.cpp (one
// quantization evaluated: every vertex coded on its own, then the cells bottom-up).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "mesh_lattice.h"
#include "rd_planner.h"
#include "rd_search_parts.h"

namespace d3dmc::enc::rd {

class Search {
 public:
  Search(const std::vector<LatticePoint>& reference, const std::vector<Motion>& motion, const OctreeGeometry& geometry,
         const ContextTable& contexts, const RdParams& params);

  ~Search() {
    node_storage().swap(nodes_);
    fit_storage().swap(fits_);
  }
  Search(const Search&) = delete;
  Search& operator=(const Search&) = delete;

  RdPlan run();

 private:
  struct Evaluation;

  // The plan of evaluation e; the lambda grid's points from the best of all the evaluations.
  RdPlan result(const Evaluation& e, const Quantizer& quantizer, int quant_bits,
                const std::vector<const Evaluation*>& evaluations) const;

  struct Evaluation {
    double cost = 0;
    double distortion = 0;
    Binarization binarization;
    Binarization residual_binarization;
    std::vector<uint8_t> choice;
    std::vector<RdGridPoint> grid;  // the best tree at each RdParams::lambda_grid lambda
  };

  struct Candidate {
    int bits;         // mv_quant_bits
    int range_scale;  // of mv_range, / 256 (Quantizer)
  };
  struct Tried {
    Candidate candidate;
    Evaluation evaluation;
  };

  // Evaluates the candidates within the quantizer range not tried yet, on up to
  // params_.threads threads, and appends them to tried.
  void evaluate_all(const std::vector<Candidate>& candidates, std::vector<Tried>* tried) const;

  // The least J with D weighted by RdParams::quant_distortion_weight; ties go to the fewer
  // bits, then to the full mv_range, so that the choice does not depend on the order of
  // evaluation.
  size_t best_of(const std::vector<Tried>& tried) const {
    const double extra = params_.quant_distortion_weight - 1;
    auto key = [&](const Tried& t) {
      return std::make_tuple(t.evaluation.cost + extra * t.evaluation.distortion, t.candidate.bits, -t.candidate.range_scale);
    };
    size_t best = 0;
    for (size_t i = 1; i < tried.size(); ++i)
      if (key(tried[i]) < key(tried[best])) best = i;
    return best;
  }

  // A vertex's distortion: its Euclidean error, or its square (RdParams::squared_error).
  double error_measure(double x, double y, double z) const {
    return params_.squared_error ? x * x + y * y + z * z : euclidean(x, y, z);
  }

  static constexpr uint32_t kBlock = rd::kBlock;

  // Whether the errors against motion r may be taken from the motion as doubles (rd::distances):
  // no mesh lattice, and every difference exact.
  bool doubles_exact(const Motion& r) const {
    constexpr int64_t kExact = int64_t{1} << 50;
    return exact_motion_ && std::abs(r[0]) < kExact && std::abs(r[1]) < kExact && std::abs(r[2]) < kExact;
  }

  // error[ k ] = the distortion of motion r against the motion at place begin + k of the order,
  // for the places begin .. end (at most kBlock): as vertex_error_at computes it (each difference
  // of integers below 2^51 is exact as a difference of doubles; sqrt is exact IEEE).
  void plain_errors(double rx, double ry, double rz, uint32_t begin, uint32_t end, double* error) const {
    const double* mx = ordered_x_.data() + begin;
    const double* my = ordered_y_.data() + begin;
    const double* mz = ordered_z_.data() + begin;
    if (params_.squared_error) rd::distances<true>(rx, ry, rz, mx, my, mz, end - begin, error);
    else rd::distances<false>(rx, ry, rz, mx, my, mz, end - begin, error);
  }

  // The distortion of the vertex at place i of the search's order reconstructed with motion r
  // (clipped and, with a mesh lattice, snapped to it as the decoder does).
  double vertex_error_at(size_t i, const Motion& r) const {
    const Motion& m = ordered_motion_[i];
    if (!params_.snap) return error_measure(double(r[0] - m[0]), double(r[1] - m[1]), double(r[2] - m[2]));
    const LatticePoint& p = ordered_reference_[i];
    double e[3];
    for (int c = 0; c < 3; ++c) {
      const int64_t x = std::clamp<int64_t>(int64_t(p[c]) + r[c], 0, params_.snap->lattice_max);
      e[c] = double(params_.snap->snap(x, c) - (int64_t(p[c]) + m[c]));
    }
    return error_measure(e[0], e[1], e[2]);
  }

  bool trilinear_considered(uint32_t count) const {
    if (params_.modes == RdModes::direct_only) return false;
    return params_.modes == RdModes::trilinear_only || count > 8;
  }

  // 8.4.2 mirrored: nodes in pre-order, so that children follow their parent.
  int32_t build(uint32_t begin, uint32_t end, int depth, const LatticePoint& origin);

  bool spatial() const { return params_.predicted_residuals != nullptr; }

  // 9.2.2: TU with cMax 2, or 3 with spatial prediction enabled (computed once: mode_bits).
  double mode_bits(Choice choice) const { return mode_bits_[choice]; }
  double compute_mode_bits(Choice choice) const {
    const ContextState* ctx = &contexts_[kCtxCellMode];
    const ContextState& bin2 = contexts_[kCtxCellModeBin2];
    switch (choice) {
      case kDirect: return bin_bits(ctx[0], 0);
      case kMean: return bin_bits(ctx[0], 1) + bin_bits(ctx[1], 0);
      case kTrilinear: return bin_bits(ctx[0], 1) + bin_bits(ctx[1], 1) + (spatial() ? bin_bits(bin2, 0) : 0);
      default: return bin_bits(ctx[0], 1) + bin_bits(ctx[1], 1) + bin_bits(bin2, 1);
    }
  }

  static constexpr int kHalfOctave = 181;  // 256 / sqrt( 2 )

  // Every vertex coded on its own value (its motion, or its residual): the binarization the
  // quantized values suggest, their rates, and distortion and J summed along the order.
  struct PerVertex {
    Binarization binarization;
    ValueRates rates;
    std::vector<double> cost, distortion;
    std::vector<double> bits;  // prefix sums, for the lambda grid only
    // Each vertex's own distortion and bits (the terms of the sums), kept for direct coding
    // without a mesh lattice: a cell of one vertex replaced by its mean codes that vector.
    std::vector<double> vertex_distortion, vertex_bits;
  };

  // values: in the search's order (ordered_motion_ or ordered_predicted_). out: kept per thread
  // from evaluation to evaluation (fresh sums per quantization cost page faults).
  void per_vertex(const std::vector<Motion>& values, const Quantizer& quantizer, const Dequantizer& dequantize,
                  const bool coded[3], int prefix_offset, PerVertex* out_buffer) const;

  Evaluation evaluate(const Quantizer& quantizer) const;

  CellPlan build_plan(size_t n, const std::vector<uint8_t>& choice, const Quantizer& quantizer) const {
    return build_cell_plan({nodes_, order_, fits_, motion_}, n, choice, quantizer);
  }

  static std::vector<Node>& node_storage() {
    thread_local std::vector<Node> storage;
    return storage;
  }
  static std::vector<Fit>& fit_storage() {
    thread_local std::vector<Fit> storage;
    return storage;
  }

  const std::vector<LatticePoint>& reference_;
  const std::vector<Motion>& motion_;
  const OctreeGeometry& geometry_;
  const ContextTable& contexts_;
  const RdParams& params_;
  int max_depth_ = 0;
  std::vector<uint32_t> order_, scratch_;
  std::vector<Node> nodes_;
  // The cells bottom-up (nodes_ reversed); those of one vertex that neither split nor fit
  // (with RdModes::all), with the depth context of their flags; the others.
  struct SingleCell {
    uint32_t node, begin;
    int depth_context;
  };
  std::vector<uint32_t> all_cells_, other_cells_;
  std::vector<SingleCell> single_cells_;
  std::vector<Fit> fits_;
  std::vector<double> zero_prefix_;
  std::vector<Motion> ordered_motion_;          // motion_[ order_[ i ] ]
  std::vector<Motion> ordered_predicted_;       // ( *params_.predicted_residuals )[ order_[ i ] ]
  std::vector<LatticePoint> ordered_reference_;  // reference_[ order_[ i ] ]
  std::vector<double> ordered_x_, ordered_y_, ordered_z_;  // ordered_motion_'s components
  std::vector<double> ordered_px_, ordered_py_, ordered_pz_;  // ordered_reference_'s
  bool exact_motion_ = false;  // no snap, every motion component below 2^50
  // One motion of each component's largest magnitude: the quantizers of the motion from it
  // (their mv_range is that magnitude) without a pass over the vertices each.
  std::vector<Motion> largest_motion_;
  struct FlagBits {
    double zero;     // cell_nonzero_flag 0
    double leaf[2];  // cell_nonzero_flag 1 and, where the cell may split (leaf[ 1 ]), split 0
    double split;    // cell_nonzero_flag 1, split 1
  };
  FlagBits flag_bits_[kDepthContexts];
  double mode_bits_[kSplit + 1] = {};
  // With residual contexts: the places in order_ of each vertex's neighbours earlier in the
  // prediction order, earlier_[ earlier_first_[ i ] .. earlier_first_[ i + 1 ] ) for order_[ i ].
  std::vector<uint32_t> earlier_first_, earlier_;
};

}  // namespace d3dmc::enc::rd
