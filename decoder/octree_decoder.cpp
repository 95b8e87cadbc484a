#include "octree_decoder.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstring>
#include <utility>
#include <vector>

#include "affine_prediction.h"
#include "cabac_decoder.h"
#include "coverage.h"
#include "rounded_division.h"
#include "syntax.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace d3dmc::dec {

namespace {

// 8.4.1: the root cell is the cube of side 2^RootLog2 at the reference mesh's minimum corner.
struct OctreeRoot {
  LatticePoint origin;
  int log2_size;
};

OctreeRoot octree_root(const std::vector<LatticePoint>& reference) {
  LatticePoint lo = reference[0], hi = reference[0];
  for (const LatticePoint& p : reference)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], p[c]);
      hi[c] = std::max(hi[c], p[c]);
    }
  int32_t extent = 0;
  for (int c = 0; c < 3; ++c) extent = std::max(extent, hi[c] - lo[c]);
  int log2_size = 0;
  while ((int64_t{1} << log2_size) <= extent) ++log2_size;
  return {lo, log2_size};
}

// 8.4.5: one linear interpolation step between a (offset 0) and b (offset 2^s), rounded.
// ( a * ( 2^s - u ) + b * u + half ) >> s, as a + ( ( b - a ) * u + half ) >> s: a * 2^s is a
// multiple of 2^s, so the floor is the same with one product.
inline int64_t lerp(int64_t a, int64_t b, int64_t u, int s) {
  return a + (((b - a) * u + ((int64_t{1} << s) >> 1)) >> s);
}

// What spatial prediction (8.4.7) and the residual contexts (9.3.2) know of a vertex while its
// mesh is decoded, in one record of 32 bytes so that a neighbour is one look-up and the records
// of a large mesh stay in the cache. Every field is 0 until it is known, so that the neighbour
// sums need no test: motion (the decoded position minus the prediction reference) and known are
// set when the vertex is reconstructed, level (the magnitudes of its mv_residual) and
// has_residual when it is decoded in a predicted cell. What only some streams need is kept by
// rank beside it (RankedExtras).
struct alignas(32) VertexState {
  int32_t motion[3] = {0, 0, 0};
  int32_t known = 0;
  int32_t level[3] = {0, 0, 0};
  int32_t has_residual = 0;
};

// The records of a vertex's neighbours summed field by field in 32-bit lanes (two vector
// additions a neighbour where the machine has SSE2), over at most 64 neighbours at a time:
// motion below 2^24 and levels below 2^15 cannot overflow them. Exact either way.
static_assert(sizeof(VertexState) == 8 * sizeof(int32_t) && offsetof(VertexState, known) == 12 &&
                  offsetof(VertexState, level) == 16 && offsetof(VertexState, has_residual) == 28,
              "a record is 8 lanes: motion, known, level, has_residual");
inline constexpr uint32_t kRecordLaneBlock = 64;
class RecordLanes {
 public:
  // Adds u, and copies its motion and known (the first 4 lanes) to row.
  D3DMC_ALWAYS_INLINE void add(const VertexState& u, int32_t row[4]) {
#if defined(__SSE2__)
    const __m128i lo = _mm_load_si128(reinterpret_cast<const __m128i*>(&u));
    const __m128i hi = _mm_load_si128(reinterpret_cast<const __m128i*>(&u) + 1);
    lo_ = _mm_add_epi32(lo_, lo);
    hi_ = _mm_add_epi32(hi_, hi);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(row), lo);
#else
    int32_t record[8];
    std::memcpy(record, &u, sizeof record);
    for (int l = 0; l < 8; ++l) lanes_[l] += record[l];
    std::memcpy(row, record, 4 * sizeof(int32_t));
#endif
  }
  // Adds the lanes to total and clears them.
  void flush(int64_t total[8]) {
#if defined(__SSE2__)
    _mm_storeu_si128(reinterpret_cast<__m128i*>(lanes_), lo_);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(lanes_ + 4), hi_);
    lo_ = hi_ = _mm_setzero_si128();
#endif
    for (int l = 0; l < 8; ++l) {
      total[l] += lanes_[l];
      lanes_[l] = 0;
    }
  }

 private:
#if defined(__SSE2__)
  __m128i lo_ = _mm_setzero_si128(), hi_ = _mm_setzero_si128();
#endif
  int32_t lanes_[8] = {0, 0, 0, 0, 0, 0, 0, 0};
};

// By rank too, where a stream needs them: the dequantized residual of a vertex decoded in a
// predicted cell (0 until then), for residual prediction (residual_prediction_weight > 0), and
// the reference position, for the affine fit on the reference (version 1.4 to 1.6, or the flag
// of 1.7 equal to 0).
struct RankedExtras {
  std::array<int32_t, 3>* residual = nullptr;
  LatticePoint* reference = nullptr;
};

// What the octree decoding of a mesh needs beside its output, kept from mesh to mesh so that
// decoding a mesh allocates nothing once the largest mesh has been seen.
struct Workspace {
  std::vector<uint32_t> lists[2];  // the vertices of the cells of even and of odd depth
  std::vector<uint8_t> child;  // child index of lists[ depth % 2 ][ i ] during a split
  std::vector<uint32_t> rank;  // and its rank among that child's vertices
  std::vector<int64_t> dequantized[3];  // by component and magnitude, filled up to the largest seen
  std::vector<VertexState> vertices;  // spatial prediction
  std::vector<std::array<int32_t, 3>> ranked_residual;
  std::vector<LatticePoint> ranked_reference;
};

Workspace& workspace() {
  thread_local Workspace w;
  return w;
}

class OctreeDecoder {
 public:
  OctreeDecoder(const OctreeInput& input, ContextTable& contexts, Tracer& trace, std::vector<LatticePoint>* output)
      : w_(workspace()),
        header_(input.header),
        contexts_(contexts),
        trace_(trace),
        reference_(input.reference),
        topology_(input.topology),
        affine_key_(input.affine_key),
        leaves_(input.leaves),
        mesh_index_(input.mesh_index),
        output_(*output),
        levels_(quant_levels(input.header.mv_quant_bits)),
        max_coded_(max_coded_mv(input.header.mv_quant_bits)),
        lattice_max_((int32_t{1} << input.position_bits) - 1) {}

  uint64_t decode(BitReader& reader) {
    const OctreeRoot root = octree_root(reference_);
    root_origin_ = root.origin;
    root_log2_ = root.log2_size;
    if (header_.octree_depth_reduction >= 0) {
      // 8.4.1 (version 1.5): octree_max_depth = RootLog2 - octree_depth_reduction.
      if (header_.octree_depth_reduction > root_log2_)
        fail(ErrorClass::out_of_range,
             range_message("octree_depth_reduction", header_.octree_depth_reduction, 0, root_log2_));
      max_depth_ = root_log2_ - header_.octree_depth_reduction;
    } else {
      if (header_.octree_max_depth > root_log2_)
        fail(ErrorClass::out_of_range, range_message("octree_max_depth", header_.octree_max_depth, 0, root_log2_));
      max_depth_ = header_.octree_max_depth;
    }
    if (!cabac_.init(&reader)) {
      D3DMC_COVER("rule:cabac_init_p_mesh");
      fail(ErrorClass::out_of_range, "CABAC codIOffset is 510 or 511 at initialization");
    }
    // 8.4.3 is tabulated by magnitude as far as the values decoded reach (dequantized()).
    for (int c = 0; c < 3; ++c) {
      w_.dequantized[c].assign(1, 0);
      range_quotient_[c] = header_.mv_range[c] / levels_;
      range_remainder_[c] = header_.mv_range[c] % levels_;
      next_quotient_[c] = (header_.mv_range[c] + (levels_ >> 1)) / levels_;
      next_remainder_[c] = (header_.mv_range[c] + (levels_ >> 1)) % levels_;
    }
    const uint32_t count = uint32_t(reference_.size());
    for (std::vector<uint32_t>& list : w_.lists) list.resize(count);
    for (uint32_t i = 0; i < count; ++i) w_.lists[0][i] = i;
    w_.child.resize(count);
    w_.rank.resize(count);
    output_.resize(count);
    // The records start empty (unknown, no residual): a leaf sets those of the vertices it
    // reconstructs, and the vertices of predicted cells keep theirs until they are decoded. One
    // sequential clearing costs less than a scattered store for each predicted vertex.
    if (header_.spatial_prediction) {
      w_.vertices.assign(count, VertexState{});
      rank_ = topology_->rank.data();
      if (header_.residual_prediction_weight > 0) {
        w_.ranked_residual.assign(count, {0, 0, 0});
        extras_.residual = w_.ranked_residual.data();
      }
      if (header_.affine_prediction_ridge > 0 && !affine_key_) {
        w_.ranked_reference.resize(count);
        extras_.reference = w_.ranked_reference.data();
      }
    }
    vertices_ = header_.spatial_prediction ? w_.vertices.data() : nullptr;
    cell(0, root_origin_, 0, count);
    if (header_.spatial_prediction) predicted_vertices();
    const uint64_t position = cabac_.bin_count();
    const int end_of_mesh_flag = cabac_.decode_terminate();
    const uint64_t bins = cabac_.bin_count();
    trace_.element(position, SyntaxElement::end_of_mesh_flag, end_of_mesh_flag);
    if (cabac_.read_past_end()) {
      // 10.3: bits needed beyond the payload are found before the value of the flag.
      if (end_of_mesh_flag != 1) D3DMC_COVER("order:truncated_before_end_of_mesh_flag");
      fail(ErrorClass::truncated, "unit ends inside the P-mesh data");
    }
    reader.rewind_to(cabac_.consumed_bits());
    if (end_of_mesh_flag != 1) {
      D3DMC_COVER("rule:end_of_mesh_flag_0");
      fail(ErrorClass::out_of_range, "end_of_mesh_flag is 0");
    }
    // 7.3.6: after the terminating bin only zero bits up to the byte boundary remain.
    while (!reader.byte_aligned())
      if (reader.read_bit() != 0) {
        D3DMC_COVER("rule:cabac_trailing_bit");
        fail(ErrorClass::trailing_data, "nonzero bit after end_of_mesh_flag");
      }
    if (reader.bits_left() != 0) {
      D3DMC_COVER("rule:cabac_trailing_byte");
      fail(ErrorClass::trailing_data, std::to_string(reader.bits_left() / 8) + " bytes after end_of_mesh_flag");
    }
    return bins;
  }

 private:
  // 8.4.3: D = Sign( q ) * ( ( Abs( q ) * mv_range + ( L >> 1 ) ) / L ), looked up by magnitude.
  int64_t dequantize(int c, int64_t q) {
    const int64_t m = q < 0 ? -q : q;
    const std::vector<int64_t>& table = w_.dequantized[c];
    const int64_t d = m < int64_t(table.size()) ? table[size_t(m)] : extend_dequantized(c, m);
    return q < 0 ? -d : d;
  }
  // The table extended up to magnitude q, one exact division step per magnitude (the numerator
  // grows by mv_range).
  int64_t extend_dequantized(int c, int64_t q) {
    std::vector<int64_t>& table = w_.dequantized[c];
    while (int64_t(table.size()) <= q) {
      table.push_back(next_quotient_[c]);
      next_quotient_[c] += range_quotient_[c];
      next_remainder_[c] += range_remainder_[c];
      if (next_remainder_[c] >= levels_) {
        ++next_quotient_[c];
        next_remainder_[c] -= levels_;
      }
    }
    return table[size_t(q)];
  }

  int decode_flag(SyntaxElement se, int ctx_idx, int depth) {
    const uint64_t position = cabac_.bin_count();
    const int value = cabac_.decode_decision(contexts_[size_t(ctx_idx)]);
    if (D3DMC_UNLIKELY(trace_.on())) trace_flag(position, se, value, depth);
    return value;
  }
  D3DMC_COLD void trace_flag(uint64_t position, SyntaxElement se, int value, int depth) {
    trace_.element(position, se, value, "[d" + std::to_string(depth) + "]");
  }

  // One ae(v) motion value of component c, binarized UEGk (9.2.3) with the prefix contexts
  // prefix, checked against 7.4.7. index: the vertex of a direct_mv or mv_residual, the corner
  // of a corner_mv, -1 for mean_mv (for the trace).
  D3DMC_ALWAYS_INLINE int64_t decode_level(SyntaxElement se, int c, int64_t index, ContextState* prefix,
                                           int unary_cutoff, int eg_order) {
    return decode_level(cabac_, se, c, index, prefix, unary_cutoff, eg_order);
  }
  // The same with the engine given: a pass that decodes many elements keeps it in a local,
  // which the context updates (byte stores) cannot alias, and writes it back at its end.
  D3DMC_ALWAYS_INLINE int64_t decode_level(CabacDecoder& engine, SyntaxElement se, int c, int64_t index,
                                           ContextState* prefix, int unary_cutoff, int eg_order) {
    const uint64_t position = engine.bin_count();
    int64_t q = 0;
    if (D3DMC_UNLIKELY(!decode_uegk(engine, prefix, unary_cutoff, eg_order, &q))) prefix_failure(se);
    if (D3DMC_UNLIKELY(trace_.on())) trace_level(position, se, q, c, index);
    if (D3DMC_UNLIKELY(q < -max_coded_ || q > max_coded_)) range_failure(se, q);
    if (q == max_coded_ || q == -max_coded_) D3DMC_COVER("uegk:magnitude_max");
    return q;
  }
  [[noreturn]] D3DMC_COLD void prefix_failure(SyntaxElement se) const {
    fail(ErrorClass::out_of_range,
         std::string(info(se).name) + ": Exp-Golomb prefix longer than " + std::to_string(kMaxEgPrefix));
  }
  [[noreturn]] D3DMC_COLD void range_failure(SyntaxElement se, int64_t q) const {
    fail(ErrorClass::out_of_range, range_message(info(se).name, q, -max_coded_, max_coded_));
  }
  D3DMC_COLD void trace_level(uint64_t position, SyntaxElement se, int64_t q, int c, int64_t index) {
    trace_.element(position, se, q,
                   (index >= 0 ? "[" + std::to_string(index) + "]" : std::string()) + "[" + std::to_string(c) + "]");
  }

  // Reads one motion vector of a direct, mean or trilinear cell, dequantized (components with
  // mv_range[ c ] = 0 are not coded and are 0).
  std::array<int64_t, 3> decode_vector(SyntaxElement se, int64_t index) {
    std::array<int64_t, 3> d{0, 0, 0};
    for (int c = 0; c < 3; ++c)
      if (header_.mv_range[c] > 0) {
        ContextState* prefix = &contexts_[size_t(kCtxMvPrefix + kMvPrefixContextsPerComponent * c)];
        d[c] = dequantize(c, decode_level(se, c, index, prefix, header_.mv_unary_cutoff, header_.mv_eg_order));
      }
    return d;
  }

  // 8.4.6 (and 8.4.8): the vertex's position, its reference moved by d, clipped to the lattice.
  void reconstruct(uint32_t vertex, const std::array<int64_t, 3>& d) {
    const LatticePoint& r = reference_[vertex];
    LatticePoint& out = output_[vertex];
    for (int c = 0; c < 3; ++c) out[c] = position(r[c], d[c], c);
    if (vertices_) {
      const uint32_t i = rank_[vertex];
      vertices_[i] = VertexState{{out[0] - r[0], out[1] - r[1], out[2] - r[2]}, 1, {0, 0, 0}, 0};
      if (extras_.reference) extras_.reference[i] = r;
    }
  }

  // One component of 8.4.6 (and 8.4.8): the reference moved by d, clipped to the lattice.
  int32_t position(int64_t reference, int64_t d, int c) const {
    const int64_t p = reference + d;
    if (p < 0) D3DMC_COVER("recon:clip_low");
    if (p > lattice_max_) D3DMC_COVER("recon:clip_high");
    const int64_t clipped = std::clamp<int64_t>(p, 0, lattice_max_);
    return header_.mesh_lattice_flag ? snap(clipped, c) : int32_t(clipped);
  }

  // 8.4.8: with mesh_lattice_flag, a position moves to the nearest point of the mesh lattice,
  // origin + Round( k * period / 256 ), k >= 0 (halves of k rounded up).
  int32_t snap(int64_t x, int c) const {
    const int64_t origin = header_.mesh_lattice_origin[c], period = header_.mesh_lattice_period[c];
    const int64_t t = x > origin ? x - origin : 0;
    if (x < origin) D3DMC_COVER("mesh_lattice:below_origin");
    const int64_t k = (2 * (t << kMeshLatticePeriodShift) + period) / (2 * period);
    const int64_t y = origin + ((k * period + (int64_t{1} << (kMeshLatticePeriodShift - 1))) >> kMeshLatticePeriodShift);
    if (y > lattice_max_) D3DMC_COVER("mesh_lattice:clip_high");
    return int32_t(std::min<int64_t>(y, lattice_max_));
  }

  // 7.3.7 octree_cell( depth ): the vertices lists[ depth % 2 ][ begin, end ) lie in the cell at
  // origin, in increasing order.
  void cell(int depth, const LatticePoint& origin, uint32_t begin, uint32_t end) {
    if (begin == end) return;
    const uint32_t* order = w_.lists[depth & 1].data();
    const int cell_nonzero_flag = decode_flag(SyntaxElement::cell_nonzero_flag,
                                              kCtxCellNonzero + std::min(depth, kDepthContexts - 1), depth);
    if (end - begin == 1) D3DMC_COVER("cell:single_vertex");
    if (!cell_nonzero_flag) {
      D3DMC_COVER("cell:zero:d" + std::to_string(depth));
      if (leaves_) report_leaf(depth, origin, -1, end - begin);
      for (uint32_t i = begin; i < end; ++i) reconstruct(order[i], {0, 0, 0});
      return;
    }
    int split_flag = 0;
    if (depth < max_depth_ && end - begin >= 2)
      split_flag = decode_flag(SyntaxElement::split_flag, kCtxSplit + std::min(depth, kDepthContexts - 1), depth);
    if (split_flag) {
      D3DMC_COVER("cell:split:d" + std::to_string(depth));
      split(depth, origin, begin, end);
      return;
    }
    const uint64_t position = cabac_.bin_count();
    const auto mode = CellMode(decode_cell_mode_bins(
        cabac_, &contexts_[kCtxCellMode], header_.spatial_prediction ? &contexts_[kCtxCellModeBin2] : nullptr));
    if (trace_.on()) trace_.element(position, SyntaxElement::cell_mode, int(mode));
    D3DMC_COVER(std::string("cell:") + cell_mode_name(mode) + ":d" + std::to_string(depth));
    if (depth == root_log2_) D3DMC_COVER("cell:unit_side");
    if (depth == max_depth_ && end - begin >= 2) D3DMC_COVER("cell:at_max_depth_multi");
    if (leaves_) report_leaf(depth, origin, int(mode), end - begin);
    switch (mode) {
      case CellMode::predicted:
        // 8.4.7: decoded after the octree, in PredictionOrder; nothing is known of them yet
        // (their records are empty).
        if (extras_.reference)
          for (uint32_t i = begin; i < end; ++i) extras_.reference[rank_[order[i]]] = reference_[order[i]];
        break;
      case CellMode::direct:
        for (uint32_t i = begin; i < end; ++i)
          reconstruct(order[i], decode_vector(SyntaxElement::direct_mv, order[i]));
        break;
      case CellMode::mean: {
        const std::array<int64_t, 3> d = decode_vector(SyntaxElement::mean_mv, -1);
        for (uint32_t i = begin; i < end; ++i) reconstruct(order[i], d);
        break;
      }
      case CellMode::trilinear:
        trilinear(depth, origin, order + begin, end - begin);
        break;
    }
  }

  // 8.4.5: the eight corner_mv and every vertex's motion interpolated from them.
  void trilinear(int depth, const LatticePoint& origin, const uint32_t* vertices, uint32_t count) {
    std::array<int64_t, 3> corner[8];
    for (int k = 0; k < 8; ++k) corner[k] = decode_vector(SyntaxElement::corner_mv, k);
    const int s = root_log2_ - depth;
    for (uint32_t i = 0; i < count; ++i) {
      const uint32_t v = vertices[i];
      const int64_t ux = reference_[v][0] - origin[0];
      const int64_t uy = reference_[v][1] - origin[1];
      const int64_t uz = reference_[v][2] - origin[2];
      std::array<int64_t, 3> d;
      for (int c = 0; c < 3; ++c) {
        // Along x, then y, then z; corner k has offsets (k & 1, (k >> 1) & 1, k >> 2).
        const int64_t x00 = lerp(corner[0][c], corner[1][c], ux, s);
        const int64_t x10 = lerp(corner[2][c], corner[3][c], ux, s);
        const int64_t x01 = lerp(corner[4][c], corner[5][c], ux, s);
        const int64_t x11 = lerp(corner[6][c], corner[7][c], ux, s);
        const int64_t y0 = lerp(x00, x10, uy, s);
        const int64_t y1 = lerp(x01, x11, uy, s);
        d[c] = lerp(y0, y1, uz, s);
      }
      reconstruct(v, d);
    }
  }

  // 7.3.10 predicted_vertices( ) and 8.4.7: every vertex of a predicted cell, in PredictionOrder;
  // its motion is the rounded mean of the decoded motion of its neighbours decoded before it
  // plus the dequantized mv_residual.
  void predicted_vertices() {
    const PredictionTopology& t = *topology_;
    const uint32_t* first = t.ranked_first.data();
    const uint32_t* neighbours = t.ranked_neighbours.data();
    const uint32_t* order = t.order.data();
    // Records and neighbours by rank in PredictionOrder (prediction_topology.h).
    VertexState* const state = vertices_;
    const uint32_t count_vertices = uint32_t(t.order.size());
    // Read once: the contexts' updates are byte stores, which could otherwise alias them.
    const bool residual_context = header_.residual_context;
    const int64_t weight = header_.residual_prediction_weight;
    const int ridge = header_.affine_prediction_ridge;
    // Version 1.7: the fit's geometry is KeyPos; the weights of a vertex's last two fits are kept.
    AffineKeyGeometry* const key = affine_key_;
    // Every position lies in the lattice [ 0, LatticeMax ], the reference's too, so that a motion
    // and a rounded mean of motions lie in [ -LatticeMax, LatticeMax ] and a deviation of 8.4.7.1
    // within 2 LatticeMax: with at most 19 position bits none is clipped.
    const bool unclipped = 2 * int64_t(lattice_max_) <= kAffineMotionClip;
    const std::array<int32_t, 3>* const ranked_residual = extras_.residual;
    const LatticePoint* const ranked_reference = extras_.reference;
    const int unary_cutoff = header_.residual_unary_cutoff, eg_order = header_.residual_eg_order;
    const bool coded[3] = {header_.mv_range[0] > 0, header_.mv_range[1] > 0, header_.mv_range[2] > 0};
    CabacDecoder engine = cabac_;
    for (uint32_t i = 0; i < count_vertices; ++i) {
      if (state[i].known) continue;
      const uint32_t v = order[i];
      // The neighbours decoded before v (n), and among them those of predicted cells (count),
      // their mv_residual magnitudes (context classes, 9.3.2) and dequantized residuals
      // (residual prediction): unknown ones add zeros.
      AffineNeighbours fit;
      // The count of the fit's rows in a local: the rows' stores could otherwise alias it.
      int taken = 0;
      uint64_t fitted = 0;  // bit j: the j-th neighbour is in the fit (first 64 neighbours)
      int64_t total[8] = {0, 0, 0, 0, 0, 0, 0, 0};
      int64_t residual_sum[3] = {0, 0, 0};
      RecordLanes lanes;
      const uint32_t begin = first[i], end = first[i + 1];
      for (uint32_t block = begin; block < end; block += kRecordLaneBlock) {
        const uint32_t block_end = std::min(end, block + kRecordLaneBlock);
        for (uint32_t k = block; k < block_end; ++k) {
          const uint32_t r = neighbours[k];
          const VertexState& u = state[r];
          // 8.4.7.1: the first known neighbours, in increasing index. Each is written to the
          // next row and counted if known, without a branch on it (the ninth row takes the rest).
          lanes.add(u, fit.motion[taken]);
          if (ridge > 0) {
            if (ranked_reference)
              for (int c = 0; c < 3; ++c) fit.reference[taken][c] = ranked_reference[r][c];
            fit.index[taken] = r;
            const int take = u.known & int(taken < kAffineMaxNeighbours);
            fitted |= uint64_t(take) << ((k - begin) & 63);
            taken += take;
          }
          if (ranked_residual)
            for (int c = 0; c < 3; ++c) residual_sum[c] += ranked_residual[r][c];
        }
        lanes.flush(total);
      }
      fit.count = taken;
      // n neighbours decoded before v, count of them in predicted cells.
      const int64_t n = total[3], count = total[7];
      const int64_t sum[3] = {total[0], total[1], total[2]}, magnitude_sum[3] = {total[4], total[5], total[6]};
      if (n == 0) D3DMC_COVER("predicted:no_neighbour");
      if (n >= 6) D3DMC_COVER("predicted:six_neighbours");
      std::array<int64_t, 3> d{0, 0, 0};
      // The mv_residual first: its parsing does not depend on the prediction, so that the
      // arithmetic decoder's chain of bins and the prediction's arithmetic below can overlap.
      int32_t level[3] = {0, 0, 0}, residual[3] = {0, 0, 0};
      for (int c = 0; c < 3; ++c) {
        int context_class = 0;
        if (residual_context) {
          context_class = residual_context_class(count, magnitude_sum[c]);
          D3DMC_COVER("residual_context:class_" + std::to_string(context_class));
        }
        if (coded[c]) {
          ContextState* prefix = &contexts_[size_t(residual_prefix_context(context_class, c))];
          const int64_t q = decode_level(engine, SyntaxElement::mv_residual, c, v, prefix, unary_cutoff, eg_order);
          residual[c] = int32_t(dequantize(c, q));
          level[c] = int32_t(q < 0 ? -q : q);
        }
      }
      for (int c = 0; c < 3; ++c)
        if (n > 0) d[c] = signed_quotient(sum[c], n >> 1, n);
      if (ridge > 0) {
        if (fit.count < 2) D3DMC_COVER("affine_prediction:too_few_neighbours");
        if (fit.count == kAffineMaxNeighbours) D3DMC_COVER("affine_prediction:neighbours_capped");
        const int64_t mean[3] = {d[0], d[1], d[2]};
        int64_t correction[3];
        if (key) {
          // The same KeyPos, K and ridge give the same weights: they are computed again only
          // when K or the ridge differs from both of this vertex's last two in the GOM.
          KeptAffineFit& kept = key->kept[i];
          const bool keepable = end - begin <= 64;
          if (!keepable || kept.known != fitted || kept.ridge != ridge) {
            if (kept.known != ~uint64_t{0}) {
              if (kept.known != fitted) D3DMC_COVER("affine_key:neighbours_changed");
              else if (kept.ridge != ridge) D3DMC_COVER("affine_key:ridge_changed");
            }
            KeptAffineFit& earlier = key->earlier[i];
            if (keepable && earlier.known == fitted && earlier.ridge == ridge) {
              std::swap(kept, earlier);
            } else {
              earlier = kept;
              kept.known = keepable ? fitted : ~uint64_t{0};
              kept.ridge = uint8_t(ridge);
              for (int j = 0; j < fit.count; ++j)
                for (int c = 0; c < 3; ++c) fit.reference[j][c] = key->key[fit.index[j]][c];
              const std::array<int32_t, 3>& p = key->key[i];
              const int64_t key_v[3] = {p[0], p[1], p[2]};
              AffineShape shape;
              affine_shape(fit, key_v, &shape);
              int32_t y[3];
              affine_solve(ridge, shape, y);
              kept.count = uint8_t(affine_weights(shape, y, kept.w));
            }
          }
          if (unclipped)
            apply_affine_fit_unclipped(kept.count, kept.w, fit, mean, correction);
          else
            apply_affine_fit(kept.count, kept.w, fit, mean, correction);
        } else {
          const LatticePoint& r = ranked_reference[i];
          const int64_t reference_v[3] = {r[0], r[1], r[2]};
          affine_correction(ridge, fit, reference_v, mean, correction);
        }
        for (int c = 0; c < 3; ++c) d[c] += correction[c];
      }
      for (int c = 0; c < 3; ++c) {
        if (weight > 0 && count > 0) d[c] += signed_quotient(weight * residual_sum[c], 2 * count, 4 * count);
        d[c] += residual[c];
      }
      // reconstruct( v, d ), with the mv_residual's magnitudes and value recorded.
      VertexState& s = state[i];
      const LatticePoint& r = reference_[v];
      LatticePoint& out = output_[v];
      for (int c = 0; c < 3; ++c) {
        out[c] = position(r[c], d[c], c);
        s.motion[c] = out[c] - r[c];
        s.level[c] = level[c];
      }
      s.known = 1;
      s.has_residual = 1;
      if (ranked_residual) extras_.residual[i] = {residual[0], residual[1], residual[2]};
    }
    cabac_ = engine;
  }

  void report_leaf(int depth, const LatticePoint& origin, int mode, uint32_t vertex_count) const {
    OctreeLeaf leaf;
    leaf.mesh_index = mesh_index_;
    leaf.depth = depth;
    leaf.origin = origin;
    leaf.log2_size = root_log2_ - depth;
    leaf.mode = mode;
    leaf.vertex_count = vertex_count;
    (*leaves_)(leaf);
  }

  // 8.4.2: children in order k = bx + 2 by + 4 bz, vertices keep their relative order. A cell's
  // children are listed in the other list, over the same range: siblings' ranges are disjoint.
  void split(int depth, const LatticePoint& origin, uint32_t begin, uint32_t end) {
    const int bit = root_log2_ - depth - 1;
    const uint32_t* order = w_.lists[depth & 1].data();
    uint32_t* children = w_.lists[(depth + 1) & 1].data();
    uint8_t* child = w_.child.data();
    uint32_t* rank = w_.rank.data();
    // In locals: the byte stores below may alias any member.
    const LatticePoint* reference = reference_.data();
    const int32_t x0 = root_origin_[0], y0 = root_origin_[1], z0 = root_origin_[2];
    uint32_t counts[9] = {0};
    // Each vertex's child and its rank among the child's vertices, so that the second pass is
    // a plain scatter with no chain of dependent counter updates.
    for (uint32_t i = begin; i < end; ++i) {
      const LatticePoint& p = reference[order[i]];
      const unsigned k = (unsigned((p[0] - x0) >> bit) & 1) | ((unsigned((p[1] - y0) >> bit) & 1) << 1) |
                         ((unsigned((p[2] - z0) >> bit) & 1) << 2);
      child[i] = uint8_t(k);
      rank[i] = counts[k + 1]++;
    }
    for (int k = 1; k < 9; ++k) counts[k] += counts[k - 1];
    uint32_t* base[8];
    for (int k = 0; k < 8; ++k) base[k] = children + begin + counts[k];
    for (uint32_t i = begin; i < end; ++i) base[child[i]][rank[i]] = order[i];
    for (int k = 0; k < 8; ++k) {
      LatticePoint child_origin = origin;
      for (int c = 0; c < 3; ++c) child_origin[c] += ((k >> c) & 1) << bit;
      if (counts[k] == counts[k + 1]) D3DMC_COVER("cell:empty_child");
      cell(depth + 1, child_origin, begin + counts[k], begin + counts[k + 1]);
    }
  }

  Workspace& w_;
  const PMeshHeader& header_;
  ContextTable& contexts_;
  Tracer& trace_;
  const std::vector<LatticePoint>& reference_;
  const PredictionTopology* topology_;
  AffineKeyGeometry* affine_key_;
  const OctreeLeafSink* leaves_;
  const uint32_t mesh_index_;
  std::vector<LatticePoint>& output_;
  const int64_t levels_;
  const int64_t max_coded_;
  const int32_t lattice_max_;
  VertexState* vertices_ = nullptr;  // with spatial prediction, by rank in PredictionOrder
  RankedExtras extras_;
  const uint32_t* rank_ = nullptr;
  CabacDecoder cabac_;
  LatticePoint root_origin_{};
  int root_log2_ = 0;
  int max_depth_ = 0;  // octree_max_depth, coded or derived (8.4.1)
  // dequantize( ): mv_range = quotient * L + remainder, and the next magnitude's numerator.
  int64_t range_quotient_[3] = {0, 0, 0}, range_remainder_[3] = {0, 0, 0};
  int64_t next_quotient_[3] = {0, 0, 0}, next_remainder_[3] = {0, 0, 0};
};

}  // namespace

uint64_t decode_octree(BitReader& reader, const OctreeInput& input, ContextTable& contexts, Tracer& trace,
                       std::vector<LatticePoint>* output) {
  return OctreeDecoder(input, contexts, trace, output).decode(reader);
}

}  // namespace d3dmc::dec
