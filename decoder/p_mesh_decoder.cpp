#include "p_mesh_decoder.h"

#include <algorithm>
#include <array>
#include <vector>

#include "coverage.h"
#include "octree_decoder.h"
#include "syntax.h"

namespace d3dmc::dec {

namespace {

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

  // An se(v) element: a difference, whose range the caller checks on the sum it gives.
  int64_t read_signed(SyntaxElement se, const std::string& indices = "") {
    const SyntaxElementInfo& element = info(se);
    const uint64_t position = reader_.stream_position();
    const int64_t value = reader_.read_se();
    if (reader_.error()) fail(ErrorClass::truncated, std::string("unit ends inside ") + element.name);
    trace_.element(position, se, value, indices);
    if (value < element.min || value > element.max)
      fail(ErrorClass::out_of_range, range_message(element.name, value, element.min, element.max));
    return value;
  }

 private:
  BitReader& reader_;
  Tracer& trace_;
};

// 8.4.1 temporal prediction: the extrapolated reference, kept from mesh to mesh.
std::vector<LatticePoint>& extrapolated_reference() {
  thread_local std::vector<LatticePoint> extrapolated;
  return extrapolated;
}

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
  // Version 1.6: after the first P-mesh of the GOM, p_header_inherit_flag, and the motion ranges
  // as differences from the previous P-mesh's (7.4.5, 8.4.1).
  PHeaderHistory* history = references.header_history;
  const bool compact = compact_p_mesh_header(sequence.version_minor) && history && history->available;
  const bool inherit = compact && header_reader.read(SyntaxElement::p_header_inherit_flag, 1) != 0;
  if (compact) D3DMC_COVER(inherit ? "p_header:inherited" : "p_header:not_inherited");
  header.mv_quant_bits = inherit ? history->mv_quant_bits
                                 : int(header_reader.read(SyntaxElement::mv_quant_bits, max_quant_bits(sequence.version_minor)));
  // The range a difference gives: out_of_range outside [ 0, 2^position_bits - 1 ].
  auto range_from_delta = [&](SyntaxElement se, int64_t previous, const std::string& indices) {
    const int64_t delta = header_reader.read_signed(se, indices);
    if (delta != 0) D3DMC_COVER("p_header:mv_range_changed");
    const int64_t range = previous + delta;
    if (range < 0 || range > max_range)
      fail(ErrorClass::out_of_range, std::string(info(se).name) + indices + " gives mv_range " + std::to_string(range) +
                                         ", outside [0, " + std::to_string(max_range) + "]");
    return range;
  };
  // Version 1.5: one mv_range for the three components, or the three; octree_max_depth as its
  // distance below RootLog2, which the octree decoding knows (8.4.1).
  const bool lean = lean_p_mesh_header(sequence.version_minor);
  const bool shared = lean && header_reader.read(SyntaxElement::mv_range_shared_flag, 1) != 0;
  if (lean) D3DMC_COVER(shared ? "p_header:mv_range_shared" : "p_header:mv_range_per_component");
  if (shared) {
    const int64_t range = compact ? range_from_delta(SyntaxElement::mv_range_shared_delta, history->mv_range[0], "")
                                  : header_reader.read(SyntaxElement::mv_range_shared, max_range);
    for (int64_t& r : header.mv_range) r = range;
  } else {
    for (int c = 0; c < 3; ++c) {
      const std::string index = "[" + std::to_string(c) + "]";
      header.mv_range[c] = compact ? range_from_delta(SyntaxElement::mv_range_delta, history->mv_range[c], index)
                                   : header_reader.read(SyntaxElement::mv_range, max_range, index);
    }
  }
  if (inherit) {
    header.octree_depth_reduction = history->octree_depth_reduction;
  } else if (lean) {
    header.octree_depth_reduction = int(header_reader.read(SyntaxElement::octree_depth_reduction, kMaxPositionBits));
  } else {
    header.octree_max_depth = int(header_reader.read(SyntaxElement::octree_max_depth, kMaxPositionBits));
  }
  if (header.octree_depth_reduction > 0) D3DMC_COVER("p_header:depth_reduced");
  header.mv_unary_cutoff = inherit ? history->mv_unary_cutoff
                                   : int(header_reader.read(SyntaxElement::mv_unary_cutoff, kMaxUnaryCutoff));
  header.mv_eg_order = inherit ? history->mv_eg_order : int(header_reader.read(SyntaxElement::mv_eg_order, kMaxEgOrder));
  header.spatial_prediction = sequence.spatial_prediction_enabled;
  header.residual_context = sequence.residual_context_enabled && sequence.spatial_prediction_enabled;
  if (header.spatial_prediction) {
    header.residual_unary_cutoff = inherit ? history->residual_unary_cutoff
                                           : int(header_reader.read(SyntaxElement::residual_unary_cutoff, kMaxUnaryCutoff));
    header.residual_eg_order =
        inherit ? history->residual_eg_order : int(header_reader.read(SyntaxElement::residual_eg_order, kMaxEgOrder));
    if (sequence.residual_prediction_enabled) {
      header.residual_prediction_weight = int(header_reader.read(SyntaxElement::residual_prediction_weight, 3));
      D3DMC_COVER("residual_prediction:weight_" + std::to_string(header.residual_prediction_weight));
    }
    if (sequence.affine_prediction_enabled) {
      header.affine_prediction_ridge = int(header_reader.read(SyntaxElement::affine_prediction_ridge, 3));
      D3DMC_COVER("affine_prediction:ridge_" + std::to_string(header.affine_prediction_ridge));
    }
  }
  if (history && compact_p_mesh_header(sequence.version_minor)) {
    // 8.4.1: what the next P-mesh of the GOM may take from this one.
    history->available = true;
    history->mv_quant_bits = header.mv_quant_bits;
    for (int c = 0; c < 3; ++c) history->mv_range[c] = header.mv_range[c];
    history->octree_depth_reduction = header.octree_depth_reduction;
    history->mv_unary_cutoff = header.mv_unary_cutoff;
    history->mv_eg_order = header.mv_eg_order;
    history->residual_unary_cutoff = header.residual_unary_cutoff;
    history->residual_eg_order = header.residual_eg_order;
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
  std::vector<LatticePoint>& extrapolated = extrapolated_reference();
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
  const OctreeInput input{header,          sequence.position_bits,  prediction_reference, references.topology,
                          references.affine_key, references.octree_leaves, frame->mesh_index};
  const uint64_t bins = decode_octree(reader, input, contexts, trace, &frame->positions);
  if (references.bin_count) *references.bin_count += bins;
}

}  // namespace d3dmc::dec
