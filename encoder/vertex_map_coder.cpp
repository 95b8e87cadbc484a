#include "vertex_map_coder.h"

#include <cstdlib>
#include <string>

#include "cabac_encoder.h"
#include "encoder.h"
#include "vertex_map.h"

namespace d3dmc::enc {

namespace {

std::string at(uint32_t j) { return "[" + std::to_string(j) + "]"; }

// 8.3.3.3 class Exp-Golomb of value >= 0.
void write_class_value(CabacEncoder& cabac, ContextState* contexts, uint64_t value) {
  const uint64_t x = value + 1;
  int n = 0;
  while ((x >> (n + 1)) != 0) ++n;
  for (int i = 0; i < n; ++i) cabac.encode_decision(contexts[i], 1);
  if (n < kMapMaxClass) cabac.encode_decision(contexts[n], 0);
  for (int b = n - 1; b >= 0; --b) cabac.encode_bypass(int(x >> b) & 1);
}

}  // namespace

void write_vertex_map(BitWriter& writer, Tracer& trace, const std::vector<LatticePoint>& points,
                      const std::vector<Triangle>& faces, uint32_t vertex_count, const std::vector<uint32_t>& map) {
  if (map.size() != points.size()) throw EncodeError("the vertex map does not cover every Draco point");
  VertexMapModel model(points, faces, vertex_count);
  MapContextTable contexts = initial_map_contexts();
  CabacEncoder cabac(&writer);
  for (uint32_t j = 0; j < uint32_t(points.size()); ++j) {
    const uint32_t v = map[j];
    uint32_t reuse_count = 0;
    const uint32_t* reuse = model.reuse_list(j, &reuse_count);
    const bool reused = v < vertex_count && model.assigned(v);
    if (reuse_count > 0) {
      trace.element(cabac.bin_count(), SyntaxElement::vertex_map_reuse_flag, reused, at(j));
      cabac.encode_decision(contexts[kMapCtxReuse], reused);
    }
    if (reused) {
      uint32_t idx = 0;
      while (idx < reuse_count && reuse[idx] != v) ++idx;
      if (idx == reuse_count)
        throw EncodeError("Draco point " + std::to_string(j) + " repeats vertex " + std::to_string(v) +
                          " at another position");
      if (reuse_count > 1) {
        trace.element(cabac.bin_count(), SyntaxElement::vertex_map_reuse_idx, idx, at(j));
        for (int b = permutation_bits(reuse_count) - 1; b >= 0; --b) cabac.encode_bypass(int(idx >> b) & 1);
      }
      model.assign(j, v);
      continue;
    }
    if (v >= vertex_count) throw EncodeError("the vertex map has a vertex beyond vertex_count");
    const std::vector<uint32_t>& candidates = model.candidates(j);
    if (candidates.empty()) {
      const int64_t delta = model.unused_delta(model.previous(j), v);
      trace.element(cabac.bin_count(), SyntaxElement::vertex_map_delta, delta, at(j));
      write_class_value(cabac, contexts.data() + kMapCtxFarClass, uint64_t(std::llabs(delta)));
      if (delta != 0) cabac.encode_bypass(delta < 0);
    } else {
      // The nearest candidate, counted in unused vertices; every candidate is a vertex already
      // assigned, so the difference is not 0.
      size_t idx = 0;
      int64_t best = std::llabs(model.unused_delta(candidates[0], v));
      for (size_t i = 1; i < candidates.size(); ++i) {
        const int64_t d = std::llabs(model.unused_delta(candidates[i], v));
        if (d < best) {
          best = d;
          idx = i;
        }
      }
      if (candidates.size() > 1) {
        trace.element(cabac.bin_count(), SyntaxElement::vertex_map_candidate_idx, int64_t(idx), at(j));
        for (size_t i = 0; i < idx; ++i)
          cabac.encode_decision(contexts[kMapCtxCandidate + std::min<size_t>(i, kMapCandidateContexts - 1)], 1);
        if (idx + 1 < candidates.size())
          cabac.encode_decision(contexts[kMapCtxCandidate + std::min<size_t>(idx, kMapCandidateContexts - 1)], 0);
      }
      const int64_t delta = model.unused_delta(candidates[idx], v);
      trace.element(cabac.bin_count(), SyntaxElement::vertex_map_delta, delta, at(j));
      write_class_value(cabac, contexts.data() + kMapCtxNearClass, uint64_t(std::llabs(delta)) - 1);
      cabac.encode_bypass(delta < 0);
    }
    model.assign(j, v);
  }
  if (model.assigned_count() != vertex_count) throw EncodeError("the vertex map leaves a vertex without a Draco point");
  trace.element(cabac.bin_count(), SyntaxElement::end_of_map_flag, 1);
  cabac.encode_terminate(1);
}

uint64_t vertex_map_bits(const std::vector<LatticePoint>& points, const std::vector<Triangle>& faces,
                         uint32_t vertex_count, const std::vector<uint32_t>& map) {
  BitWriter writer;
  Tracer none(nullptr);
  write_vertex_map(writer, none, points, faces, vertex_count, map);
  return writer.position();
}

}  // namespace d3dmc::enc
