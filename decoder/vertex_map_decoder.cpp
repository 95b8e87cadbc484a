#include "vertex_map_decoder.h"

#include <string>

#include "cabac_decoder.h"
#include "coverage.h"
#include "syntax.h"
#include "vertex_map.h"

namespace d3dmc::dec {

namespace {

[[noreturn]] void fail(ErrorClass error_class, const std::string& message) {
  throw SyntaxFailure{error_class, message};
}

std::string at(uint32_t j) { return "[" + std::to_string(j) + "]"; }

class VertexMapParser {
 public:
  VertexMapParser(BitReader& reader, Tracer& trace, const std::vector<LatticePoint>& points,
                  const std::vector<Triangle>& faces, uint32_t vertex_count)
      : reader_(reader), trace_(trace), point_count_(uint32_t(points.size())), vertex_count_(vertex_count),
        model_(points, faces, vertex_count), contexts_(initial_map_contexts()) {}

  std::vector<uint32_t> parse() {
    // 8.3.3: the arithmetic decoding engine starts at the byte boundary after draco_data.
    if (!cabac_.init(&reader_)) {
      D3DMC_COVER("rule:cabac_init_vertex_map");
      fail(ErrorClass::out_of_range, "CABAC codIOffset is 510 or 511 at the vertex map");
    }
    for (uint32_t j = 0; j < point_count_; ++j) model_.assign(j, point(j));
    if (model_.assigned_count() != vertex_count_) {
      uint32_t missing = 0;
      while (model_.assigned(missing)) ++missing;
      fail(ErrorClass::out_of_range, "the vertex map gives no Draco point to vertex " + std::to_string(missing) +
                                         " (" + std::to_string(model_.assigned_count()) + " of " +
                                         std::to_string(vertex_count_) + " vertices have one)");
    }
    const uint64_t position = cabac_.bin_count();
    const int end_of_map_flag = cabac_.decode_terminate();
    trace_.element(position, SyntaxElement::end_of_map_flag, end_of_map_flag);
    if (cabac_.read_past_end()) fail(ErrorClass::truncated, "unit ends inside the vertex map data");
    reader_.rewind_to(cabac_.consumed_bits());
    if (end_of_map_flag != 1) fail(ErrorClass::out_of_range, "end_of_map_flag is 0");
    return model_.map();
  }

 private:
  // 8.3.3.2: Map[ j ] of point j.
  uint32_t point(uint32_t j) {
    uint32_t reuse_count = 0;
    const uint32_t* reuse = model_.reuse_list(j, &reuse_count);
    if (reuse_count > 0) {
      const uint64_t position = cabac_.bin_count();
      const int reuse_flag = cabac_.decode_decision(contexts_[kMapCtxReuse]);
      if (trace_.on()) trace_.element(position, SyntaxElement::vertex_map_reuse_flag, reuse_flag, at(j));
      if (reuse_flag) {
        D3DMC_COVER("vertex_map:reuse");
        uint32_t idx = 0;
        if (reuse_count > 1) {
          D3DMC_COVER("vertex_map:reuse_choice");
          const uint64_t idx_position = cabac_.bin_count();
          for (int b = permutation_bits(reuse_count); b > 0; --b) idx = idx << 1 | uint32_t(cabac_.decode_bypass());
          if (trace_.on()) trace_.element(idx_position, SyntaxElement::vertex_map_reuse_idx, idx, at(j));
          if (idx >= reuse_count)
            fail(ErrorClass::out_of_range, "vertex_map_reuse_idx" + at(j) + " = " + std::to_string(idx) +
                                               " is not below the " + std::to_string(reuse_count) +
                                               " vertices at the point's position");
        }
        return reuse[idx];
      }
    }
    const std::vector<uint32_t>& candidates = model_.candidates(j);
    int64_t prediction = 0;
    int64_t delta = 0;
    const uint64_t position = cabac_.bin_count();
    if (candidates.empty()) {
      D3DMC_COVER("vertex_map:far");
      prediction = model_.previous(j);
      const int64_t magnitude = class_value(kMapCtxFarClass);
      delta = magnitude != 0 && cabac_.decode_bypass() ? -magnitude : magnitude;
    } else {
      uint32_t idx = 0;
      if (candidates.size() > 1) {
        D3DMC_COVER("vertex_map:candidate_choice");
        while (idx + 1 < candidates.size() &&
               cabac_.decode_decision(contexts_[kMapCtxCandidate + std::min<uint32_t>(idx, kMapCandidateContexts - 1)]) == 1)
          ++idx;
        if (trace_.on()) trace_.element(position, SyntaxElement::vertex_map_candidate_idx, idx, at(j));
      }
      D3DMC_COVER("vertex_map:near");
      prediction = candidates[idx];
      const int64_t magnitude = class_value(kMapCtxNearClass) + 1;
      delta = cabac_.decode_bypass() ? -magnitude : magnitude;
    }
    D3DMC_COVER(delta < 0 ? "vertex_map:delta_negative" : delta > 0 ? "vertex_map:delta_positive" : "vertex_map:delta_zero");
    if (trace_.on()) trace_.element(delta_start_, SyntaxElement::vertex_map_delta, delta, at(j));
    // Map[ j ] = StepUnused( Pred, vertex_map_delta[ j ] ): counted among the vertices no earlier point has.
    const int64_t value = model_.step_unused(uint32_t(prediction), delta);
    if (value < 0 && delta == 0)
      fail(ErrorClass::out_of_range, "Map" + at(j) + ": vertex_map_delta = 0 names vertex " + std::to_string(prediction) +
                                         ", which an earlier point has");
    if (value < 0)
      fail(ErrorClass::out_of_range, "Map" + at(j) + ": vertex_map_delta = " + std::to_string(delta) + " from " +
                                         std::to_string(prediction) + " counts past the " +
                                         std::to_string(vertex_count_ - model_.assigned_count()) +
                                         " vertices that no earlier point has");
    return uint32_t(value);
  }

  // 8.3.3.3 class Exp-Golomb: a class n, TU with cMax 24 over contexts offset + binIdx, then n
  // bypass bins; the value is 2^n - 1 plus those n bits. Notes the first bin for the trace.
  int64_t class_value(int offset) {
    delta_start_ = cabac_.bin_count();
    int n = 0;
    while (n < kMapMaxClass && cabac_.decode_decision(contexts_[size_t(offset + n)]) == 1) ++n;
    if (n >= 8) D3DMC_COVER("vertex_map:class_long");
    int64_t suffix = 0;
    for (int b = 0; b < n; ++b) suffix = suffix << 1 | cabac_.decode_bypass();
    return (int64_t{1} << n) - 1 + suffix;
  }

  BitReader& reader_;
  Tracer& trace_;
  uint32_t point_count_;
  uint32_t vertex_count_;
  VertexMapModel model_;
  MapContextTable contexts_;
  CabacDecoder cabac_;
  uint64_t delta_start_ = 0;
};

}  // namespace

std::vector<uint32_t> decode_vertex_map(BitReader& reader, Tracer& trace, const std::vector<LatticePoint>& points,
                                        const std::vector<Triangle>& faces, uint32_t vertex_count) {
  return VertexMapParser(reader, trace, points, faces, vertex_count).parse();
}

}  // namespace d3dmc::dec
