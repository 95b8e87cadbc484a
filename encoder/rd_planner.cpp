#include "rd_planner.h"

#include <algorithm>
#include <cmath>
#include <thread>
#include <tuple>

#include "rd_search.h"

namespace d3dmc::enc {

namespace rd {

Search::Search(const std::vector<LatticePoint>& reference, const std::vector<Motion>& motion, const OctreeGeometry& geometry,
               const ContextTable& contexts, const RdParams& params)
    : reference_(reference), motion_(motion), geometry_(geometry), contexts_(contexts), params_(params) {
  max_depth_ = params.modes == RdModes::direct_only ? 0 : geometry.root_log2 - params.depth_reduction;
  order_.resize(reference.size());
  for (uint32_t v = 0; v < order_.size(); ++v) order_[v] = v;
  scratch_.resize(order_.size());
  // The tree's storage from the last search on this thread: grown once rather than from
  // empty for every mesh (most of the copying of the search's set-up).
  nodes_.swap(node_storage());
  fits_.swap(fit_storage());
  nodes_.clear();
  fits_.clear();
  build(0, uint32_t(order_.size()), 0, geometry.root_origin);
  all_cells_.reserve(nodes_.size());
  other_cells_.reserve(nodes_.size());
  single_cells_.reserve(order_.size());
  for (size_t n = nodes_.size(); n-- > 0;) {
    const Node& node = nodes_[n];
    all_cells_.push_back(uint32_t(n));
    if (params.modes == RdModes::all && node.end - node.begin == 1 && !node.splittable && node.fit < 0)
      single_cells_.push_back({uint32_t(n), node.begin, std::min(node.depth, kDepthContexts - 1)});
    else
      other_cells_.push_back(uint32_t(n));
  }
  // The motion and the reference in the search's order: the sweeps over a cell's vertices
  // read them in sequence rather than gathered through order_.
  ordered_motion_.resize(order_.size());
  ordered_reference_.resize(order_.size());
  for (size_t i = 0; i < order_.size(); ++i) {
    ordered_motion_[i] = motion_[order_[i]];
    ordered_reference_[i] = reference_[order_[i]];
  }
  if (params.predicted_residuals) {
    ordered_predicted_.resize(order_.size());
    for (size_t i = 0; i < order_.size(); ++i) ordered_predicted_[i] = (*params.predicted_residuals)[order_[i]];
  }
  exact_motion_ = !params.snap;
  ordered_x_.resize(order_.size());
  ordered_y_.resize(order_.size());
  ordered_z_.resize(order_.size());
  for (auto* p : {&ordered_px_, &ordered_py_, &ordered_pz_}) p->resize(order_.size());
  for (size_t i = 0; i < order_.size(); ++i) {
    ordered_px_[i] = double(ordered_reference_[i][0]);
    ordered_py_[i] = double(ordered_reference_[i][1]);
    ordered_pz_[i] = double(ordered_reference_[i][2]);
  }
  largest_motion_.assign(1, Motion{0, 0, 0});
  for (size_t i = 0; i < order_.size(); ++i) {
    const Motion& m = ordered_motion_[i];
    for (int c = 0; c < 3; ++c) largest_motion_[0][c] = std::max<int64_t>(largest_motion_[0][c], m[c] < 0 ? -m[c] : m[c]);
    for (int c = 0; c < 3; ++c) exact_motion_ = exact_motion_ && std::abs(m[c]) < (int64_t{1} << 50);
    ordered_x_[i] = double(m[0]);
    ordered_y_[i] = double(m[1]);
    ordered_z_[i] = double(m[2]);
  }
  zero_prefix_.assign(order_.size() + 1, 0);
  for (size_t i = 0; i < order_.size(); ++i) {
    zero_prefix_[i + 1] = zero_prefix_[i] + vertex_error_at(i, Motion{0, 0, 0});
  }
  // The context states are those the mesh starts with: each flag's and mode's bits, by depth
  // context, are the same for every cell and every quantization.
  for (int d = 0; d < kDepthContexts; ++d) {
    const ContextState& nonzero_ctx = contexts_[kCtxCellNonzero + d];
    const ContextState& split_ctx = contexts_[kCtxSplit + d];
    flag_bits_[d].zero = bin_bits(nonzero_ctx, 0);
    flag_bits_[d].leaf[0] = bin_bits(nonzero_ctx, 1);
    flag_bits_[d].leaf[1] = bin_bits(nonzero_ctx, 1) + bin_bits(split_ctx, 0);
    flag_bits_[d].split = bin_bits(nonzero_ctx, 1) + bin_bits(split_ctx, 1);
  }
  for (const Choice c : {kDirect, kMean, kTrilinear, kPredicted}) mode_bits_[c] = compute_mode_bits(c);
  if (params.residual_classes) {
    // The neighbours earlier in the prediction order, by their place in the search's order:
    // the same for every quantization tried.
    const Neighbourhood& nb = *params.residual_classes;
    std::vector<uint32_t> position(order_.size());
    for (size_t i = 0; i < order_.size(); ++i) position[order_[i]] = uint32_t(i);
    earlier_first_.assign(1, 0);
    for (const uint32_t v : order_) {
      for (uint32_t k = nb.first[v]; k < nb.first[v + 1]; ++k)
        if (nb.rank[nb.neighbours[k]] <= nb.rank[v]) earlier_.push_back(position[nb.neighbours[k]]);
      earlier_first_.push_back(uint32_t(earlier_.size()));
    }
  }
}

RdPlan Search::run() {
  if (params_.fixed_quantizer) {
    const Evaluation e = evaluate(*params_.fixed_quantizer);
    return result(e, *params_.fixed_quantizer, params_.fixed_quant_bits, {&e});
  }
  const int count = params_.max_quant_bits - params_.min_quant_bits + 1;
  std::vector<Tried> tried;
  // Up to 7 quantizations are all tried; more (version 1.1) every other one, then the two
  // beside the best of those (J is unimodal in the quantization in practice), then the
  // half-octave steps on either side of the best, through a smaller mv_range (the decoder
  // knows only mv_range: no syntax is involved).
  std::vector<Candidate> first;
  for (int i = 0; i < count; i += count > 7 ? 2 : 1) first.push_back({params_.min_quant_bits + i, 256});
  if (first.back().bits != params_.max_quant_bits) first.push_back({params_.max_quant_bits, 256});
  evaluate_all(first, &tried);
  const int b = tried[best_of(tried)].candidate.bits;
  evaluate_all({{b - 1, 256}, {b + 1, 256}}, &tried);
  if (count > 7) {
    const int best_bits = tried[best_of(tried)].candidate.bits;
    evaluate_all({{best_bits, kHalfOctave}, {best_bits - 1, kHalfOctave}}, &tried);
  }
  const Tried& chosen = tried[best_of(tried)];
  std::vector<const Evaluation*> evaluations;
  for (const Tried& t : tried) evaluations.push_back(&t.evaluation);
  return result(chosen.evaluation, Quantizer(largest_motion_, chosen.candidate.bits, chosen.candidate.range_scale, params_.uniform_step),
                chosen.candidate.bits, evaluations);
}

RdPlan Search::result(const Evaluation& e, const Quantizer& quantizer, int quant_bits,
                      const std::vector<const Evaluation*>& evaluations) const {
  RdPlan out;
  out.mv_quant_bits = quant_bits;
  out.quantizer = quantizer;
  out.max_depth = max_depth_;
  out.binarization = e.binarization;
  out.residual_binarization = e.residual_binarization;
  out.cost = e.cost;
  out.distortion = e.distortion;
  out.plan = build_plan(0, e.choice, out.quantizer);
  if (params_.lambda_grid) {
    // At each grid lambda, the tried quantization of least J there.
    out.grid.resize(params_.lambda_grid->size());
    for (size_t j = 0; j < out.grid.size(); ++j) {
      const double lambda = (*params_.lambda_grid)[j];
      size_t best = 0;
      for (size_t t = 1; t < evaluations.size(); ++t)
        if (evaluations[t]->grid[j].distortion + lambda * evaluations[t]->grid[j].bits <
            evaluations[best]->grid[j].distortion + lambda * evaluations[best]->grid[j].bits)
          best = t;
      out.grid[j] = evaluations[best]->grid[j];
    }
  }
  return out;
}

void Search::evaluate_all(const std::vector<Candidate>& candidates, std::vector<Tried>* tried) const {
  std::vector<Candidate> todo;
  for (const Candidate& c : candidates) {
    const bool known = std::any_of(tried->begin(), tried->end(), [&](const Tried& t) {
      return t.candidate.bits == c.bits && t.candidate.range_scale == c.range_scale;
    });
    if (!known && c.bits >= params_.min_quant_bits && c.bits <= params_.max_quant_bits) todo.push_back(c);
  }
  const int n = int(todo.size());
  std::vector<Evaluation> results(todo.size());
  const int threads = std::max(1, std::min(params_.threads, n));
  auto work = [&](int t) {
    for (int j = t; j < n; j += threads)
      results[size_t(j)] = evaluate(Quantizer(largest_motion_, todo[size_t(j)].bits, todo[size_t(j)].range_scale, params_.uniform_step));
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (std::thread& t : pool) t.join();
  for (size_t j = 0; j < todo.size(); ++j) tried->push_back({todo[j], std::move(results[j])});
}

int32_t Search::build(uint32_t begin, uint32_t end, int depth, const LatticePoint& origin) {
  const int32_t index = int32_t(nodes_.size());
  nodes_.push_back(Node{});
  Node node{};
  node.begin = begin;
  node.end = end;
  node.depth = depth;
  node.origin = origin;
  node.splittable = depth < max_depth_ && end - begin >= 2;
  node.fit = -1;
  std::fill(node.child, node.child + 8, -1);
  double sum[3] = {0, 0, 0};
  for (uint32_t i = begin; i < end; ++i)
    for (int c = 0; c < 3; ++c) sum[c] += double(motion_[order_[i]][c]);
  for (int c = 0; c < 3; ++c) node.mean[c] = sum[c] / double(end - begin);
  if (trilinear_considered(end - begin)) {
    node.fit = int32_t(fits_.size());
    fits_.emplace_back();
    fit_trilinear(reference_, motion_, order_.data() + begin, end - begin, origin, geometry_.root_log2 - depth,
                  fits_.back().data);
  }
  if (node.splittable) {
    uint32_t counts[9] = {0};
    for (uint32_t i = begin; i < end; ++i) ++counts[geometry_.child_index(reference_[order_[i]], depth) + 1];
    for (int k = 1; k < 9; ++k) counts[k] += counts[k - 1];
    uint32_t fill[8];
    for (int k = 0; k < 8; ++k) fill[k] = begin + counts[k];
    for (uint32_t i = begin; i < end; ++i)
      scratch_[fill[geometry_.child_index(reference_[order_[i]], depth)]++] = order_[i];
    std::copy(scratch_.begin() + begin, scratch_.begin() + end, order_.begin() + begin);
    for (int k = 0; k < 8; ++k) {
      if (counts[k + 1] == counts[k]) continue;
      node.single_child = counts[k + 1] - counts[k] == end - begin;
      node.child[k] = build(begin + counts[k], begin + counts[k + 1], depth + 1, geometry_.child_origin(origin, depth, k));
    }
  }
  nodes_[size_t(index)] = node;
  return index;
}

}  // namespace rd

RdPlan rd_plan(const std::vector<LatticePoint>& reference, const std::vector<Motion>& motion,
               const OctreeGeometry& geometry, const ContextTable& contexts, const RdParams& params) {
  return rd::Search(reference, motion, geometry, contexts, params).run();
}

}  // namespace d3dmc::enc
