#include "rd_planner.h"

#include <algorithm>
#include <cmath>
#include <thread>
#include <tuple>

#include "mesh_lattice.h"
#include "rd_search_parts.h"

namespace d3dmc::enc {

namespace {

using namespace rd;

class Search {
 public:
  Search(const std::vector<LatticePoint>& reference, const std::vector<Motion>& motion, const OctreeGeometry& geometry,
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

  ~Search() {
    node_storage().swap(nodes_);
    fit_storage().swap(fits_);
  }
  Search(const Search&) = delete;
  Search& operator=(const Search&) = delete;

  RdPlan run() {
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

 private:
  struct Evaluation;

  // The plan of evaluation e; the lambda grid's points from the best of all the evaluations.
  RdPlan result(const Evaluation& e, const Quantizer& quantizer, int quant_bits,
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
  void evaluate_all(const std::vector<Candidate>& candidates, std::vector<Tried>* tried) const {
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

  // The least J; ties go to the fewer bits, then to the full mv_range, so that the choice does
  // not depend on the order of evaluation.
  static size_t best_of(const std::vector<Tried>& tried) {
    auto key = [](const Tried& t) { return std::make_tuple(t.evaluation.cost, t.candidate.bits, -t.candidate.range_scale); };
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
  int32_t build(uint32_t begin, uint32_t end, int depth, const LatticePoint& origin) {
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

  Evaluation evaluate(const Quantizer& quantizer) const {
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

}  // namespace

RdPlan rd_plan(const std::vector<LatticePoint>& reference, const std::vector<Motion>& motion,
               const OctreeGeometry& geometry, const ContextTable& contexts, const RdParams& params) {
  return Search(reference, motion, geometry, contexts, params).run();
}

}  // namespace d3dmc::enc
