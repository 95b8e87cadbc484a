// One quantization evaluated in the RD search: every vertex coded on its own value (its motion
// or its predicted residual), summed along the order, then every cell's options bottom-up.
#include <algorithm>
#include <cmath>
#include <vector>

#include "rd_search.h"

namespace d3dmc::enc::rd {

void Search::per_vertex(const std::vector<Motion>& values, const Quantizer& quantizer, const Dequantizer& dequantize,
                        const bool coded[3], int prefix_offset, PerVertex* out_buffer) const {
  const size_t count = order_.size();
  thread_local std::vector<Values> quantized_buffer;
  quantized_buffer.resize(count);
  Values* const quantized = quantized_buffer.data();  // not looked up per vertex
  const MeshLattice* snap = params_.snap;
  int32_t largest[3] = {0, 0, 0};
  for (size_t i = 0; i < count; ++i) {
    const Motion& d = values[i];
    const double dd[3] = {double(d[0]), double(d[1]), double(d[2])};
    quantized[i] = quantizer.quantize(dd);
    if (snap)
      for (int c = 0; c < 3; ++c) {
        const int64_t target = int64_t(ordered_reference_[i][c]) + ordered_motion_[i][c];
        quantized[i][c] = snapped_value(*snap, quantizer, c, quantized[i][c], target - d[c], target);
      }
    for (int c = 0; c < 3; ++c) largest[c] = std::max(largest[c], std::abs(quantized[i][c]));
  }
  // The histograms up to the largest magnitude, not to MaxCodedMv (up to 2^15 bins each, cleared
  // at every quantization): choose_binarization leaves the empty bins above it out anyway.
  thread_local std::vector<int64_t> histogram[3];
  for (int c = 0; c < 3; ++c) histogram[c].assign(size_t(largest[c]) + 1, 0);
  for (size_t i = 0; i < count; ++i)
    for (int c = 0; c < 3; ++c) ++histogram[c][size_t(std::abs(quantized[i][c]))];
  const Binarization binarization = choose_binarization(histogram, coded);
  PerVertex& out = *out_buffer;
  out.binarization = binarization;
  out.rates = ValueRates(contexts_, binarization, quantizer.max_coded, coded, prefix_offset);
  // Residual contexts: each vertex's classes from the quantized values of its neighbours
  // earlier in the prediction order.
  const bool nb = prefix_offset == kCtxResidualPrefix && params_.residual_classes;
  std::vector<ValueRates> class_rates;
  if (nb)
    for (int k = 0; k < kResidualContextClasses; ++k)
      class_rates.emplace_back(contexts_, binarization, quantizer.max_coded, coded, residual_prefix_context(k, 0));
  out.cost.assign(count + 1, 0);
  out.distortion.assign(count + 1, 0);
  if (params_.lambda_grid) out.bits.assign(count + 1, 0);
  const bool keep = prefix_offset == kCtxMvPrefix && !snap && params_.modes == RdModes::all;
  out.vertex_distortion.resize(keep ? count : 0);
  out.vertex_bits.resize(keep ? count : 0);
  double* const vertex_distortion = out.vertex_distortion.data();
  double* const vertex_bits = out.vertex_bits.data();
  for (size_t i = 0; i < count; ++i) {
    const Motion r = dequantize(quantized[i]);
    const Motion& d = values[i];
    double dist;
    if (!snap) {
      dist = error_measure(double(r[0] - d[0]), double(r[1] - d[1]), double(r[2] - d[2]));
    } else {
      double e[3];
      for (int c = 0; c < 3; ++c) {
        const int64_t target = int64_t(ordered_reference_[i][c]) + ordered_motion_[i][c];
        const int64_t x = std::clamp<int64_t>(target - d[c] + r[c], 0, snap->lattice_max);
        e[c] = double(snap->snap(x, c) - target);
      }
      dist = error_measure(e[0], e[1], e[2]);
    }
    double bits = 0;
    if (nb) {
      const int64_t n = earlier_first_[i + 1] - earlier_first_[i];
      int64_t sum[3] = {0, 0, 0};
      for (uint32_t k = earlier_first_[i]; k < earlier_first_[i + 1]; ++k)
        for (int c = 0; c < 3; ++c) sum[c] += std::abs(quantized[earlier_[k]][c]);
      for (int c = 0; c < 3; ++c) bits += class_rates[size_t(residual_context_class(n, sum[c]))].bits(c, quantized[i][c]);
    } else {
      bits = out.rates.bits(0, quantized[i][0]) + out.rates.bits(1, quantized[i][1]) + out.rates.bits(2, quantized[i][2]);
    }
    if (keep) {
      vertex_distortion[i] = dist;
      vertex_bits[i] = bits;
    }
    out.distortion[i + 1] = out.distortion[i] + dist;
    out.cost[i + 1] = out.cost[i] + dist + params_.lambda * bits;
    if (params_.lambda_grid) out.bits[i + 1] = out.bits[i] + bits;
  }
}

Search::Evaluation Search::evaluate(const Quantizer& quantizer) const {
  const bool coded[3] = {quantizer.range[0] > 0, quantizer.range[1] > 0, quantizer.range[2] > 0};
  const double lambda = params_.lambda;

  // Direct coding of every vertex, and predicted coding estimated from the open-loop residuals:
  // their distortion and J, summed along the order.
  const Dequantizer dequantize(quantizer);
  thread_local PerVertex direct_buffer, predicted_buffer;
  per_vertex(ordered_motion_, quantizer, dequantize, coded, kCtxMvPrefix, &direct_buffer);
  const PerVertex& direct = direct_buffer;
  Evaluation e;
  e.binarization = direct.binarization;
  const ValueRates& rates = direct.rates;
  auto vector_bits = [&](const Values& q) { return rates.bits(0, q[0]) + rates.bits(1, q[1]) + rates.bits(2, q[2]); };
  const std::vector<double>& direct_cost = direct.cost;
  const std::vector<double>& direct_distortion = direct.distortion;
  const PerVertex* predicted = nullptr;
  if (spatial()) {
    per_vertex(ordered_predicted_, quantizer, dequantize, coded, kCtxResidualPrefix, &predicted_buffer);
    predicted = &predicted_buffer;
    e.residual_binarization = predicted->binarization;
  }

  // Bottom-up: children follow their parent in nodes_, so a reverse sweep sees them first.
  // The tree-sized buffers are kept per thread from evaluation to evaluation: fresh ones per
  // quantization cost more in page faults (the freed heap given back each time) than the
  // search's sweeps. Every node's entry is written before it is read.
  thread_local std::vector<double> best_buffer, best_distortion_buffer;
  // A mean replacement's distortion summed along the order up to mean_reached (its end when
  // the sum was not cut short): a cell whose one child holds all its vertices goes on from it.
  thread_local std::vector<double> mean_distortion_buffer;
  thread_local std::vector<uint32_t> mean_reached_buffer;
  for (auto* v : {&best_buffer, &best_distortion_buffer, &mean_distortion_buffer}) v->resize(nodes_.size());
  mean_reached_buffer.resize(nodes_.size());
  // The buffers by pointer: the sweep does not look the thread's storage up at every node.
  double* const best = best_buffer.data();
  double* const best_distortion = best_distortion_buffer.data();
  double* const mean_distortion = mean_distortion_buffer.data();
  uint32_t* const mean_reached = mean_reached_buffer.data();
  e.choice.assign(nodes_.size(), kZero);
  const bool grid = params_.lambda_grid != nullptr;
  thread_local std::vector<NodeOptions> options;
  if (grid) options.assign(nodes_.size(), NodeOptions{});
  // The cells of one vertex first, in a sweep of their own where direct coding's errors and
  // bits serve the mean (as below): they are most of the tree, and nothing in them depends on
  // another cell. Then the others, bottom-up.
  const bool single_sweep = !grid && !direct.vertex_bits.empty();
  if (single_sweep) {
    const double direct_mode_bits = mode_bits(kDirect), mean_mode_bits = mode_bits(kMean);
    const double predicted_mode_bits = mode_bits(kPredicted);
    for (const SingleCell& cell : single_cells_) {
      const size_t n = cell.node;
      const uint32_t b = cell.begin;
      const FlagBits& flags = flag_bits_[cell.depth_context];
      const double leaf_bits = flags.leaf[0];
      Choice choice = kZero;
      double distortion = zero_prefix_[b + 1] - zero_prefix_[b];
      double cost = distortion + lambda * flags.zero;
      {
        const double c_cost = direct_cost[b + 1] - direct_cost[b] + lambda * (leaf_bits + direct_mode_bits);
        if (c_cost < cost) {
          cost = c_cost;
          choice = kDirect;
          distortion = direct_distortion[b + 1] - direct_distortion[b];
        }
      }
      if (predicted) {
        const double c_cost =
            predicted->cost[b + 1] - predicted->cost[b] + lambda * (leaf_bits + predicted_mode_bits);
        if (c_cost < cost) {
          cost = c_cost;
          choice = kPredicted;
          distortion = predicted->distortion[b + 1] - predicted->distortion[b];
        }
      }
      const double bits = leaf_bits + mean_mode_bits + direct.vertex_bits[b];
      double d = 0;
      uint32_t reached = b;
      if (!(d + lambda * bits >= cost)) {  // hopeless, with no split to exceed
        d = direct.vertex_distortion[b];
        reached = b + 1;
        const double c_cost = d + lambda * bits;
        if (c_cost < cost) {
          cost = c_cost;
          choice = kMean;
          distortion = d;
        }
      }
      mean_distortion[n] = d;
      mean_reached[n] = reached;
      best[n] = cost;
      best_distortion[n] = distortion;
      e.choice[n] = choice;
    }
  }
  const std::vector<uint32_t>& sweep = single_sweep ? other_cells_ : all_cells_;
  for (const uint32_t n : sweep) {
    const Node& node = nodes_[n];
    const FlagBits& flags = flag_bits_[std::min(node.depth, kDepthContexts - 1)];
    const double leaf_bits = flags.leaf[node.splittable ? 1 : 0];

    Choice choice = kZero;
    double distortion = zero_prefix_[node.end] - zero_prefix_[node.begin];
    double cost = distortion + lambda * flags.zero;
    NodeOptions* opts = grid ? &options[n] : nullptr;
    if (opts) opts->add(distortion, flags.zero);
    auto consider = [&](Choice c, double c_cost, double c_distortion) {
      if (c_cost < cost) {
        cost = c_cost;
        choice = c;
        distortion = c_distortion;
      }
    };
    // The split's J, known before the leaf options are (the children come first in the sweep).
    double split_cost = INFINITY, split_distortion = 0;
    if (node.splittable) {
      split_cost = lambda * flags.split;
      for (int32_t child : node.child)
        if (child >= 0) {
          split_cost += best[size_t(child)];
          split_distortion += best_distortion[size_t(child)];
        }
    }
    // The distortion sums only grow: a leaf option whose J, part summed, reaches the best J
    // so far (consider takes a strictly smaller J) or exceeds the split's (considered last)
    // cannot be chosen: its sum stops there and it is not considered (the others' J stay
    // exact), unless the lambda grid needs the whole sum.
    const bool whole = opts != nullptr;
    auto hopeless = [&](double partial_cost) { return !whole && (partial_cost >= cost || partial_cost > split_cost); };
    if (params_.modes != RdModes::trilinear_only) {
      const double d = direct_distortion[node.end] - direct_distortion[node.begin];
      consider(kDirect, direct_cost[node.end] - direct_cost[node.begin] + lambda * (leaf_bits + mode_bits(kDirect)), d);
      if (opts) opts->add(d, direct.bits[node.end] - direct.bits[node.begin] + leaf_bits + mode_bits(kDirect));
    }
    if (predicted && params_.modes == RdModes::all) {
      const double d = predicted->distortion[node.end] - predicted->distortion[node.begin];
      consider(kPredicted,
               predicted->cost[node.end] - predicted->cost[node.begin] + lambda * (leaf_bits + mode_bits(kPredicted)), d);
      if (opts) opts->add(d, predicted->bits[node.end] - predicted->bits[node.begin] + leaf_bits + mode_bits(kPredicted));
    }
    if (params_.modes == RdModes::all) {
      // Mean replacement codes the same vectors whatever the cell's size: a cell whose one
      // child holds all its vertices has that child's distortion.
      // The vertices' order within the cell is the child's, so the sums agree to the bit.
      double d = 0;
      uint32_t i = node.begin;
      if (node.end - node.begin == 1 && !direct.vertex_bits.empty()) {
        // One vertex: its mean is its motion, quantized and coded as direct coding codes it,
        // and its error is the one per_vertex found (as the sum below computes it).
        const double bits = leaf_bits + mode_bits(kMean) + direct.vertex_bits[node.begin];
        if (!hopeless(d + lambda * bits)) {
          d = direct.vertex_distortion[node.begin];
          i = node.end;
        }
        mean_distortion[n] = d;
        mean_reached[n] = i;
        if (i == node.end) consider(kMean, d + lambda * bits, d);
        if (opts) opts->add(d, bits);
      } else {
        const Values q = quantizer.quantize(node.mean);
        const double bits = leaf_bits + mode_bits(kMean) + vector_bits(q);
        if (node.single_child) {
          const size_t child = size_t(*std::max_element(node.child, node.child + 8));
          d = mean_distortion[child];
          i = mean_reached[child];
        }
        const Motion r = dequantize(q);
        if (doubles_exact(r)) {
          // The errors a block at a time (the square roots two by two), summed in order as
          // below; the sum is checked a block at a time, which changes where a hopeless sum
          // stops but not what is chosen (the sum only grows).
          const double rx = double(r[0]), ry = double(r[1]), rz = double(r[2]);
          while (i < node.end && !hopeless(d + lambda * bits)) {
            const uint32_t stop = std::min<uint32_t>(node.end, i + kBlock);
            double error[kBlock];
            plain_errors(rx, ry, rz, i, stop, error);
            for (uint32_t k = 0; k < stop - i; ++k) d += error[k];
            i = stop;
          }
        }
        for (; i < node.end && !hopeless(d + lambda * bits); ++i) d += vertex_error_at(i, r);
        mean_distortion[n] = d;
        mean_reached[n] = i;
        if (i == node.end) consider(kMean, d + lambda * bits, d);
        if (opts) opts->add(d, bits);
      }
    }
    if (node.fit >= 0) {
      Motion corner[8];
      double bits = leaf_bits + mode_bits(kTrilinear);
      for (int k = 0; k < 8; ++k) {
        const Values q = quantizer.quantize(fits_[size_t(node.fit)].data[k]);
        bits += vector_bits(q);
        corner[k] = dequantize(q);
      }
      const int s = geometry_.root_log2 - node.depth;
      // Four vertices at a time in doubles where that is exact (trilinear_errors).
      const bool fast = exact_motion_ && trilinear_exact_in_doubles(corner, s);
      TrilinearCell cell;
      if (fast) {
        for (int k = 0; k < 8; ++k)
          for (int c = 0; c < 3; ++c) cell.corner[k][c] = double(corner[k][c]);
        for (int c = 0; c < 3; ++c) cell.origin[c] = double(node.origin[c]);
        cell.s = s;
        cell.squared = params_.squared_error;
      }
      double d = 0;
      uint32_t i = node.begin;
      // A block of errors at a time, then their sum in order (as for the mean).
      while (i < node.end && !hopeless(d + lambda * bits)) {
        const uint32_t stop = std::min<uint32_t>(node.end, i + kBlock);
        double error[kBlock];
        uint32_t j = i;
        if (fast)
          j += trilinear_errors(cell, ordered_px_.data() + i, ordered_py_.data() + i, ordered_pz_.data() + i,
                                ordered_x_.data() + i, ordered_y_.data() + i, ordered_z_.data() + i, stop - i, error);
        for (; j < stop; ++j) {
          const LatticePoint& p = ordered_reference_[j];
          const int64_t u[3] = {p[0] - node.origin[0], p[1] - node.origin[1], p[2] - node.origin[2]};
          error[j - i] = vertex_error_at(j, trilinear_motion(corner, u, s));
        }
        for (uint32_t k = 0; k < stop - i; ++k) d += error[k];
        i = stop;
      }
      if (i == node.end) consider(kTrilinear, d + lambda * bits, d);
      if (opts) opts->add(d, bits);
    }
    if (node.splittable) {
      if (opts) opts->split_bits = flags.split;
      consider(kSplit, split_cost, split_distortion);
    }
    best[n] = cost;
    best_distortion[n] = distortion;
    e.choice[n] = choice;
  }
  e.cost = best[0];
  e.distortion = best_distortion[0];
  if (grid) e.grid = grid_search(nodes_, options, *params_.lambda_grid);
  return e;
}

}  // namespace d3dmc::enc::rd
