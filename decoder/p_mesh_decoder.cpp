#include "p_mesh_decoder.h"

#include <algorithm>
#include <array>
#include <vector>

#include "cabac_decoder.h"
#include "coverage.h"
#include "syntax.h"

namespace d3dmc::dec {

namespace {

[[noreturn]] void fail(ErrorClass error_class, const std::string& message) {
  throw SyntaxFailure{error_class, message};
}

std::string range_message(const char* name, int64_t value, int64_t min, int64_t max) {
  return std::string(name) + " = " + std::to_string(value) + " is outside [" + std::to_string(min) + ", " +
         std::to_string(max) + "]";
}

// 7.3.5 p_mesh_header( ).
struct PMeshHeader {
  uint64_t mesh_time_delta_minus1 = 0;
  int temporal_prediction_weight = 0;
  int mv_quant_bits = 0;
  int64_t mv_range[3] = {0, 0, 0};
  int octree_max_depth = 0;
  int mv_unary_cutoff = 0;
  int mv_eg_order = 0;
  bool spatial_prediction = false;  // spatial_prediction_enabled_flag of the sequence
  bool residual_context = false;    // residual_context_enabled_flag of the sequence (9.3.2)
  int residual_prediction_weight = 0;  // 8.4.7: quarters of the neighbours' mean residual added
  int residual_unary_cutoff = 0;
  int residual_eg_order = 0;
  bool mesh_lattice_flag = false;   // 8.4.8: positions snapped to the mesh lattice
  int64_t mesh_lattice_origin[3] = {0, 0, 0};
  int64_t mesh_lattice_period[3] = {0, 0, 0};  // 1/256 lattice units
};

class HeaderReader {
 public:
  HeaderReader(BitReader& reader, Tracer& trace) : reader_(reader), trace_(trace) {}

  int64_t read(SyntaxElement se, int64_t max, const std::string& indices = "") {
    const SyntaxElementInfo& element = info(se);
    const uint64_t position = reader_.stream_position();
    const uint64_t raw = element.descriptor == Descriptor::UE ? reader_.read_ue() : reader_.read_bits(element.bits);
    if (reader_.error()) fail(ErrorClass::truncated, std::string("unit ends inside ") + element.name);
    trace_.element(position, se, int64_t(raw), indices);
    if (raw > uint64_t(max) || int64_t(raw) < element.min)
      fail(ErrorClass::out_of_range, range_message(element.name, int64_t(raw), element.min, max));
    return int64_t(raw);
  }

 private:
  BitReader& reader_;
  Tracer& trace_;
};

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

// 8.4.3 dequantization: D = Sign( q ) * ( ( Abs( q ) * mv_range + ( L >> 1 ) ) / L ).
inline int64_t dequantize(int64_t q, int64_t range, int64_t levels) {
  const int64_t magnitude = ((q < 0 ? -q : q) * range + (levels >> 1)) / levels;
  return q < 0 ? -magnitude : magnitude;
}

// 8.4.5: one linear interpolation step between a (offset 0) and b (offset 2^s), rounded.
inline int64_t lerp(int64_t a, int64_t b, int64_t u, int s) {
  return (a * ((int64_t{1} << s) - u) + b * u + ((int64_t{1} << s) >> 1)) >> s;
}

// What the octree decoding of a mesh needs beside its output, kept from mesh to mesh so that
// decoding a mesh allocates nothing once the largest mesh has been seen.
struct Workspace {
  std::vector<uint32_t> lists[2];  // the vertices of the cells of even and of odd depth
  std::vector<uint8_t> child;  // child index of order_[ i ] during a split
  std::vector<int64_t> dequantized[3];  // by component and magnitude, filled up to the largest seen
  std::vector<uint8_t> known;  // spatial prediction: the vertex's motion is decoded
  std::vector<LatticePoint> extrapolated;  // temporal prediction: the extrapolated reference
  std::vector<uint8_t> has_residual;  // residual contexts (9.3.2): the vertex's mv_residual is decoded
  std::vector<std::array<int64_t, 3>> residual_level;  // and its magnitudes
  std::vector<std::array<int64_t, 3>> residual_value;  // and its dequantized values
};

Workspace& workspace() {
  thread_local Workspace w;
  return w;
}

class OctreeDecoder {
 public:
  OctreeDecoder(const PMeshHeader& header, int position_bits, ContextTable& contexts, Tracer& trace,
                const std::vector<LatticePoint>& reference, const PredictionTopology* topology,
                std::vector<LatticePoint>* output)
      : w_(workspace()),
        lists_(w_.lists),
        child_(w_.child),
        dequantized_(w_.dequantized),
        known_(w_.known),
        has_residual_(w_.has_residual),
        residual_level_(w_.residual_level),
        residual_value_(w_.residual_value),
        header_(header),
        contexts_(contexts),
        trace_(trace),
        reference_(reference),
        topology_(topology),
        output_(*output),
        levels_(quant_levels(header.mv_quant_bits)),
        max_coded_(max_coded_mv(header.mv_quant_bits)),
        lattice_max_((int32_t{1} << position_bits) - 1) {}

  void decode(BitReader& reader) {
    const OctreeRoot root = octree_root(reference_);
    root_origin_ = root.origin;
    root_log2_ = root.log2_size;
    if (header_.octree_max_depth > root_log2_)
      fail(ErrorClass::out_of_range, range_message("octree_max_depth", header_.octree_max_depth, 0, root_log2_));
    if (!cabac_.init(&reader)) {
      D3DMC_COVER("rule:cabac_init_p_mesh");
      fail(ErrorClass::out_of_range, "CABAC codIOffset is 510 or 511 at initialization");
    }
    // 8.4.3 is tabulated by magnitude as far as the values decoded reach (dequantized()).
    for (int c = 0; c < 3; ++c) {
      dequantized_[c].clear();
      dequantized_[c].push_back(0);
      range_quotient_[c] = header_.mv_range[c] / levels_;
      range_remainder_[c] = header_.mv_range[c] % levels_;
      next_quotient_[c] = (header_.mv_range[c] + (levels_ >> 1)) / levels_;
      next_remainder_[c] = (header_.mv_range[c] + (levels_ >> 1)) % levels_;
    }
    const uint32_t count = uint32_t(reference_.size());
    lists_[0].resize(count);
    for (uint32_t i = 0; i < count; ++i) lists_[0][i] = i;
    lists_[1].resize(count);
    child_.resize(count);
    output_.resize(count);
    if (header_.spatial_prediction) known_.assign(count, 1);
    track_residuals_ = header_.residual_context || header_.residual_prediction_weight > 0;
    if (track_residuals_) {
      has_residual_.assign(count, 0);
      residual_level_.resize(count);
      residual_value_.resize(count);
    }
    cell(0, root_origin_, 0, count);
    if (header_.spatial_prediction) predicted_vertices();
    const uint64_t position = cabac_.bin_count();
    const int end_of_mesh_flag = cabac_.decode_terminate();
    bins_ = cabac_.bin_count();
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
  }

 public:
  uint64_t bins() const { return bins_; }

  // Every leaf decoded from here on is passed to sink (OctreeLeaf), as of mesh mesh_index.
  void report_leaves(const OctreeLeafSink* sink, uint32_t mesh_index) {
    leaves_ = sink;
    mesh_index_ = mesh_index;
  }

 private:
  // 8.4.3, Sign( q ) aside: ( q * mv_range + ( L >> 1 ) ) / L for magnitude q, the table
  // extended by one exact division step per magnitude (the numerator grows by mv_range).
  int64_t dequantized(int c, int64_t q) {
    std::vector<int64_t>& table = dequantized_[c];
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
    const int value = cabac_.decode_decision(contexts_[ctx_idx]);
    if (trace_.on()) trace_.element(position, se, value, "[d" + std::to_string(depth) + "]");
    return value;
  }

  // One ae(v) motion value of component c, binarized UEGk (9.2.3). index: the vertex of a
  // direct_mv or the corner of a corner_mv, -1 for mean_mv (for the trace).
  // context_class: of an mv_residual (9.3.2), 0 otherwise.
  int64_t decode_mv(SyntaxElement se, int c, int64_t index, int context_class = 0, int64_t* level = nullptr) {
    const uint64_t position = cabac_.bin_count();
    int64_t q = 0;
    const bool residual = se == SyntaxElement::mv_residual;
    ContextState* prefix =
        &contexts_[residual ? residual_prefix_context(context_class, c) : kCtxMvPrefix + kMvPrefixContextsPerComponent * c];
    if (!decode_uegk(cabac_, prefix, residual ? header_.residual_unary_cutoff : header_.mv_unary_cutoff,
                     residual ? header_.residual_eg_order : header_.mv_eg_order, &q))
      fail(ErrorClass::out_of_range, std::string(info(se).name) + ": Exp-Golomb prefix longer than " +
                                         std::to_string(kMaxEgPrefix));
    if (trace_.on())
      trace_.element(position, se, q, (index >= 0 ? "[" + std::to_string(index) + "]" : std::string()) + "[" + std::to_string(c) + "]");
    if (q < -max_coded_ || q > max_coded_)
      fail(ErrorClass::out_of_range, range_message(info(se).name, q, -max_coded_, max_coded_));
    if (q == max_coded_ || q == -max_coded_) D3DMC_COVER("uegk:magnitude_max");
    if (level) *level = q < 0 ? -q : q;
    return q < 0 ? -dequantized(c, -q) : dequantized(c, q);
  }

  // Reads one motion vector (components with mv_range[ c ] = 0 are not coded and are 0).
  std::array<int64_t, 3> decode_vector(SyntaxElement se, int64_t index) {
    std::array<int64_t, 3> d{0, 0, 0};
    for (int c = 0; c < 3; ++c)
      if (header_.mv_range[c] > 0) d[c] = decode_mv(se, c, index);
    return d;
  }

  void reconstruct(uint32_t vertex, const std::array<int64_t, 3>& d) {
    for (int c = 0; c < 3; ++c) {
      const int64_t p = reference_[vertex][c] + d[c];
      if (p < 0) D3DMC_COVER("recon:clip_low");
      if (p > lattice_max_) D3DMC_COVER("recon:clip_high");
      output_[vertex][c] = snap(std::clamp<int64_t>(p, 0, lattice_max_), c);
    }
  }

  // 8.4.8: with mesh_lattice_flag, a position moves to the nearest point of the mesh lattice,
  // origin + Round( k * period / 256 ), k >= 0 (halves of k rounded up).
  int32_t snap(int64_t x, int c) const {
    if (!header_.mesh_lattice_flag) return int32_t(x);
    const int64_t origin = header_.mesh_lattice_origin[c], period = header_.mesh_lattice_period[c];
    const int64_t t = x > origin ? x - origin : 0;
    if (x < origin) D3DMC_COVER("mesh_lattice:below_origin");
    const int64_t k = (2 * (t << kMeshLatticePeriodShift) + period) / (2 * period);
    const int64_t y = origin + ((k * period + (int64_t{1} << (kMeshLatticePeriodShift - 1))) >> kMeshLatticePeriodShift);
    if (y > lattice_max_) D3DMC_COVER("mesh_lattice:clip_high");
    return int32_t(std::min<int64_t>(y, lattice_max_));
  }

  // 7.3.7 octree_cell( depth ): the vertices lists_[ depth % 2 ][ begin, end ) lie in the cell at
  // origin, in increasing order.
  void cell(int depth, const LatticePoint& origin, uint32_t begin, uint32_t end) {
    if (begin == end) return;
    const uint32_t* order_ = lists_[depth & 1].data();
    const int cell_nonzero_flag = decode_flag(SyntaxElement::cell_nonzero_flag,
                                              kCtxCellNonzero + std::min(depth, kDepthContexts - 1), depth);
    if (end - begin == 1) D3DMC_COVER("cell:single_vertex");
    if (!cell_nonzero_flag) {
      D3DMC_COVER("cell:zero:d" + std::to_string(depth));
      if (leaves_) report_leaf(depth, origin, -1, end - begin);
      for (uint32_t i = begin; i < end; ++i) reconstruct(order_[i], {0, 0, 0});
      return;
    }
    int split_flag = 0;
    if (depth < header_.octree_max_depth && end - begin >= 2)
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
    if (depth == header_.octree_max_depth && end - begin >= 2) D3DMC_COVER("cell:at_max_depth_multi");
    if (leaves_) report_leaf(depth, origin, int(mode), end - begin);
    switch (mode) {
      case CellMode::predicted:
        // 8.4.7: decoded after the octree, in PredictionOrder.
        for (uint32_t i = begin; i < end; ++i) known_[order_[i]] = 0;
        break;
      case CellMode::direct:
        for (uint32_t i = begin; i < end; ++i)
          reconstruct(order_[i], decode_vector(SyntaxElement::direct_mv, order_[i]));
        break;
      case CellMode::mean: {
        const std::array<int64_t, 3> d = decode_vector(SyntaxElement::mean_mv, -1);
        for (uint32_t i = begin; i < end; ++i) reconstruct(order_[i], d);
        break;
      }
      case CellMode::trilinear: {
        std::array<int64_t, 3> corner[8];
        for (int k = 0; k < 8; ++k)
          corner[k] = decode_vector(SyntaxElement::corner_mv, k);
        const int s = root_log2_ - depth;
        for (uint32_t i = begin; i < end; ++i) {
          const uint32_t v = order_[i];
          const int64_t ux = reference_[v][0] - origin[0];
          const int64_t uy = reference_[v][1] - origin[1];
          const int64_t uz = reference_[v][2] - origin[2];
          std::array<int64_t, 3> d;
          for (int c = 0; c < 3; ++c) {
            // 8.4.5: along x, then y, then z; corner k has offsets (k & 1, (k >> 1) & 1, k >> 2).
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
        break;
      }
    }
  }

  // 7.3.10 predicted_vertices( ) and 8.4.7: every vertex of a predicted cell, in PredictionOrder;
  // its motion is the rounded mean of the decoded motion of its neighbours decoded before it
  // plus the dequantized mv_residual.
  void predicted_vertices() {
    const PredictionTopology& t = *topology_;
    for (const uint32_t v : t.order) {
      if (known_[v]) continue;
      int64_t sum[3] = {0, 0, 0};
      int64_t n = 0;
      for (uint32_t k = t.first[v]; k < t.first[v + 1]; ++k) {
        const uint32_t u = t.neighbours[k];
        if (!known_[u]) continue;
        ++n;
        for (int c = 0; c < 3; ++c) sum[c] += int64_t(output_[u][c]) - reference_[u][c];
      }
      if (n == 0) D3DMC_COVER("predicted:no_neighbour");
      if (n >= 6) D3DMC_COVER("predicted:six_neighbours");
      // 8.4.7 and 9.3.2: the neighbours decoded before v in predicted cells, their mv_residual
      // magnitudes (context classes) and dequantized residuals (residual prediction).
      int context_class[3] = {0, 0, 0};
      int64_t correction[3] = {0, 0, 0};
      if (track_residuals_) {
        int64_t count = 0, magnitude_sum[3] = {0, 0, 0}, residual_sum[3] = {0, 0, 0};
        for (uint32_t k = t.first[v]; k < t.first[v + 1]; ++k) {
          const uint32_t u = t.neighbours[k];
          if (!has_residual_[u]) continue;
          ++count;
          for (int c = 0; c < 3; ++c) {
            magnitude_sum[c] += residual_level_[u][c];
            residual_sum[c] += residual_value_[u][c];
          }
        }
        for (int c = 0; c < 3; ++c) {
          if (header_.residual_context) {
            context_class[c] = residual_context_class(count, magnitude_sum[c]);
            D3DMC_COVER("residual_context:class_" + std::to_string(context_class[c]));
          }
          const int64_t w = header_.residual_prediction_weight;
          if (w > 0 && count > 0) {
            const int64_t a = w * residual_sum[c];
            const int64_t magnitude = ((a < 0 ? -a : a) + 2 * count) / (4 * count);
            correction[c] = a < 0 ? -magnitude : magnitude;
          }
        }
      }
      std::array<int64_t, 3> d{0, 0, 0};
      std::array<int64_t, 3> level{0, 0, 0}, residual{0, 0, 0};
      for (int c = 0; c < 3; ++c) {
        if (n > 0) {
          const int64_t magnitude = ((sum[c] < 0 ? -sum[c] : sum[c]) + (n >> 1)) / n;
          d[c] = sum[c] < 0 ? -magnitude : magnitude;
        }
        d[c] += correction[c];
        if (header_.mv_range[c] > 0) {
          residual[c] = decode_mv(SyntaxElement::mv_residual, c, v, context_class[c], &level[c]);
          d[c] += residual[c];
        }
      }
      reconstruct(v, d);
      known_[v] = 1;
      if (track_residuals_) {
        has_residual_[v] = 1;
        residual_level_[v] = level;
        residual_value_[v] = residual;
      }
    }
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
    const uint32_t* order_ = lists_[depth & 1].data();
    uint32_t* children = lists_[(depth + 1) & 1].data();
    uint32_t counts[9] = {0};
    for (uint32_t i = begin; i < end; ++i) {
      const LatticePoint& p = reference_[order_[i]];
      const uint8_t k = uint8_t((((p[0] - root_origin_[0]) >> bit) & 1) | ((((p[1] - root_origin_[1]) >> bit) & 1) << 1) |
                                ((((p[2] - root_origin_[2]) >> bit) & 1) << 2));
      child_[i] = k;
      ++counts[k + 1];
    }
    for (int k = 1; k < 9; ++k) counts[k] += counts[k - 1];
    uint32_t fill[8];
    for (int k = 0; k < 8; ++k) fill[k] = begin + counts[k];
    for (uint32_t i = begin; i < end; ++i) children[fill[child_[i]]++] = order_[i];
    for (int k = 0; k < 8; ++k) {
      LatticePoint child_origin = origin;
      for (int c = 0; c < 3; ++c) child_origin[c] += ((k >> c) & 1) << bit;
      if (counts[k] == counts[k + 1]) D3DMC_COVER("cell:empty_child");
      cell(depth + 1, child_origin, begin + counts[k], begin + counts[k + 1]);
    }
  }

  Workspace& w_;
  std::vector<uint32_t>* lists_;
  std::vector<uint8_t>& child_;
  std::vector<int64_t>* dequantized_;
  std::vector<uint8_t>& known_;
  std::vector<uint8_t>& has_residual_;                  // 9.3.2: v's mv_residual is decoded
  std::vector<std::array<int64_t, 3>>& residual_level_;  // and the magnitudes of its components
  std::vector<std::array<int64_t, 3>>& residual_value_;  // and its dequantized residual
  bool track_residuals_ = false;
  const PMeshHeader& header_;
  ContextTable& contexts_;
  Tracer& trace_;
  const std::vector<LatticePoint>& reference_;
  const PredictionTopology* topology_;
  std::vector<LatticePoint>& output_;
  const int64_t levels_;
  const int64_t max_coded_;
  const int32_t lattice_max_;
  CabacDecoder cabac_;
  LatticePoint root_origin_{};
  int root_log2_ = 0;
  uint64_t bins_ = 0;
  const OctreeLeafSink* leaves_ = nullptr;
  uint32_t mesh_index_ = 0;
  // dequantized( ): mv_range = quotient * L + remainder, and the next magnitude's numerator.
  int64_t range_quotient_[3] = {0, 0, 0}, range_remainder_[3] = {0, 0, 0};
  int64_t next_quotient_[3] = {0, 0, 0}, next_remainder_[3] = {0, 0, 0};
};

}  // namespace

void decode_p_mesh(BitReader& reader, const SequenceHeader& sequence, ContextTable& contexts, Tracer& trace,
                   const PMeshReferences& references, LatticeFrame* frame) {
  const LatticeFrame& reference = references.reference;
  HeaderReader header_reader(reader, trace);
  PMeshHeader header;
  header.mesh_time_delta_minus1 = uint64_t(header_reader.read(SyntaxElement::mesh_time_delta_minus1,
                                                              info(SyntaxElement::mesh_time_delta_minus1).max));
  if (sequence.temporal_prediction_enabled && references.before_reference) {
    header.temporal_prediction_weight = int(header_reader.read(SyntaxElement::temporal_prediction_weight, 3));
    D3DMC_COVER("temporal:weight_" + std::to_string(header.temporal_prediction_weight));
  }
  const int64_t max_range = (int64_t{1} << sequence.position_bits) - 1;
  if (sequence.mesh_lattice_enabled) {
    header.mesh_lattice_flag = header_reader.read(SyntaxElement::mesh_lattice_flag, 1) != 0;
    D3DMC_COVER(std::string("mesh_lattice:") + (header.mesh_lattice_flag ? "on" : "off"));
    if (header.mesh_lattice_flag)
      for (int c = 0; c < 3; ++c) {
        const std::string index = "[" + std::to_string(c) + "]";
        header.mesh_lattice_origin[c] = header_reader.read(SyntaxElement::mesh_lattice_origin, max_range, index);
        header.mesh_lattice_period[c] =
            header_reader.read(SyntaxElement::mesh_lattice_period, kMaxMeshLatticePeriod, index);
      }
  }
  header.mv_quant_bits = int(header_reader.read(SyntaxElement::mv_quant_bits, max_quant_bits(sequence.version_minor)));
  for (int c = 0; c < 3; ++c)
    header.mv_range[c] = header_reader.read(SyntaxElement::mv_range, max_range, "[" + std::to_string(c) + "]");
  header.octree_max_depth = int(header_reader.read(SyntaxElement::octree_max_depth, kMaxPositionBits));
  header.mv_unary_cutoff = int(header_reader.read(SyntaxElement::mv_unary_cutoff, kMaxUnaryCutoff));
  header.mv_eg_order = int(header_reader.read(SyntaxElement::mv_eg_order, kMaxEgOrder));
  header.spatial_prediction = sequence.spatial_prediction_enabled;
  header.residual_context = sequence.residual_context_enabled && sequence.spatial_prediction_enabled;
  if (header.spatial_prediction) {
    header.residual_unary_cutoff = int(header_reader.read(SyntaxElement::residual_unary_cutoff, kMaxUnaryCutoff));
    header.residual_eg_order = int(header_reader.read(SyntaxElement::residual_eg_order, kMaxEgOrder));
    if (sequence.residual_prediction_enabled) {
      header.residual_prediction_weight = int(header_reader.read(SyntaxElement::residual_prediction_weight, 3));
      D3DMC_COVER("residual_prediction:weight_" + std::to_string(header.residual_prediction_weight));
    }
  }
  while (!reader.byte_aligned()) {
    const uint64_t position = reader.stream_position();
    const uint32_t bit = reader.read_bit();
    trace.element(position, SyntaxElement::cabac_alignment_zero_bit, bit);
    if (bit != 0) {
      D3DMC_COVER("rule:cabac_alignment_bit");
      fail(ErrorClass::out_of_range, "cabac_alignment_zero_bit is 1");
    }
  }
  if (reader.error()) fail(ErrorClass::truncated, "unit ends inside the P-mesh header");

  D3DMC_COVER("mv_quant_bits:" + std::to_string(header.mv_quant_bits));
  for (int c = 0; c < 3; ++c)
    if (header.mv_range[c] == 0) D3DMC_COVER("mv_range:zero_component");
  D3DMC_COVER(header.mesh_time_delta_minus1 == 0 ? "time:delta_1" : header.mesh_time_delta_minus1 >= 65535 ? "time:delta_large" : "time:delta_other");
  const uint64_t time = uint64_t(reference.mesh_time) + header.mesh_time_delta_minus1 + 1;
  if (time > 0xFFFFFFFFu) fail(ErrorClass::out_of_range, "mesh time exceeds 2^32 - 1");
  frame->mesh_index = reference.mesh_index + 1;
  frame->mesh_time = uint32_t(time);
  frame->faces = reference.faces;
  // 8.4.1: with temporal prediction the motion is relative to the reference extrapolated with
  // W / 4 of the velocity since the frame before it, clipped to the lattice.
  std::vector<LatticePoint>& extrapolated = workspace().extrapolated;
  if (header.temporal_prediction_weight != 0) {
    const std::vector<LatticePoint>& before = *references.before_reference;
    const int64_t weight = kTemporalWeight[header.temporal_prediction_weight];
    const int32_t lattice_max = int32_t((int64_t{1} << sequence.position_bits) - 1);
    extrapolated.resize(reference.positions.size());
    for (size_t v = 0; v < extrapolated.size(); ++v)
      for (int c = 0; c < 3; ++c) {
        const int64_t p = reference.positions[v][c];
        const int64_t x = p + ((weight * (p - before[v][c]) + 2) >> 2);
        if (x < 0 || x > lattice_max) D3DMC_COVER("temporal:clip");
        extrapolated[v][c] = int32_t(std::clamp<int64_t>(x, 0, lattice_max));
      }
  }
  const std::vector<LatticePoint>& prediction_reference =
      header.temporal_prediction_weight != 0 ? extrapolated : reference.positions;
  OctreeDecoder octree(header, sequence.position_bits, contexts, trace, prediction_reference, references.topology,
                       &frame->positions);
  octree.report_leaves(references.octree_leaves, frame->mesh_index);
  octree.decode(reader);
  if (references.bin_count) *references.bin_count += octree.bins();
}

}  // namespace d3dmc::dec
