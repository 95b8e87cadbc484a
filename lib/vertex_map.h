// The point-to-vertex map of intra_order_mode 4 (clause 8.3.3), shared by decoder and encoder:
// its context variables (Table 8-1) and the lists ReuseList and CandList that both derive from
// the decoded Draco mesh and the map values before the current point.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "canonical.h"
#include "contexts.h"

namespace d3dmc {

// Table 8-1: ctxIdx ranges of the vertex map data (a context table of its own, initialized at
// the start of the vertex map data of every I-mesh; it is not the P-mesh table of clause 9.3.1).
inline constexpr int kMapCtxReuse = 0;           // vertex_map_reuse_flag
inline constexpr int kMapCandidateContexts = 4;  // ctxInc = Min( binIdx, 3 )
inline constexpr int kMapCtxCandidate = kMapCtxReuse + 1;
inline constexpr int kMapClassContexts = 24;     // ctxInc = binIdx of the class prefix, cMax 24
inline constexpr int kMapCtxFarClass = kMapCtxCandidate + kMapCandidateContexts;
inline constexpr int kMapCtxNearClass = kMapCtxFarClass + kMapClassContexts;
inline constexpr int kMapContextCount = kMapCtxNearClass + kMapClassContexts;
inline constexpr int kMapMaxClass = 24;  // 8.3.3.2: the class prefix is TU with cMax = 24

inline constexpr int kMapContextSetCount = 4;
extern const ContextSet kMapContextSets[kMapContextSetCount];

using MapContextTable = std::array<ContextState, kMapContextCount>;
MapContextTable initial_map_contexts();

// The derivations of clauses 8.3.3.1 and 8.3.3.2 over the Draco points, visited in order j = 0, 1, ...: call
// reuse_list( j ) and candidates( j ), then assign( j, Map[ j ] ), before moving to j + 1.
// Face corners must be below points.size(); vertex indices below vertex_count.
class VertexMapModel {
 public:
  VertexMapModel(const std::vector<LatticePoint>& points, const std::vector<Triangle>& faces, uint32_t vertex_count);

  // ReuseList( j ): the vertices already assigned to points before j with the position of point
  // j, in the order in which they were first assigned.
  const uint32_t* reuse_list(uint32_t j, uint32_t* count) const;
  // CandList( j ): Map[ k ] of the points k < j that share a face with j, by decreasing k, each
  // vertex once.
  const std::vector<uint32_t>& candidates(uint32_t j);
  // Map[ j ] = vertex; a vertex not assigned before must not be assigned now through reuse.
  void assign(uint32_t j, uint32_t vertex);

  bool assigned(uint32_t vertex) const { return assigned_[vertex]; }
  // 8.3.3.2 StepUnused( pred, delta ): the delta-th vertex after pred (delta > 0) or before it
  // (delta < 0) among the vertices no point has yet, pred itself when delta is 0; -1 when there
  // are fewer than |delta| such vertices (or pred is taken, for delta 0).
  int64_t step_unused(uint32_t pred, int64_t delta) const;
  // The inverse, for a vertex no point has yet: the delta with step_unused( pred, delta ) = vertex.
  int64_t unused_delta(uint32_t pred, uint32_t vertex) const;
  uint32_t assigned_count() const { return assigned_count_; }
  // Map[ j - 1 ], and 0 for j = 0.
  uint32_t previous(uint32_t j) const { return j == 0 ? 0 : map_[j - 1]; }
  const std::vector<uint32_t>& map() const { return map_; }

 private:
  std::vector<uint32_t> adjacency_start_;  // CSR: the neighbours of point p are
  std::vector<uint32_t> adjacency_;        // adjacency_[ adjacency_start_[ p ] ... [ p + 1 ] )
  std::vector<uint32_t> group_of_;         // point -> its position group
  std::vector<uint32_t> group_start_;      // group -> first slot of its vertex list in group_vertices_
  std::vector<uint32_t> group_size_;       // group -> vertices assigned in it so far
  std::vector<uint32_t> group_vertices_;
  std::vector<uint32_t> map_;
  std::vector<bool> assigned_;
  uint32_t assigned_count_ = 0;
  // Binary indexed tree over the vertices, counting those no point has yet.
  std::vector<uint32_t> unused_tree_;
  int tree_top_ = 0;  // the largest power of two not above vertex_count
  uint32_t unused_below(uint32_t vertex) const;  // unused vertices < vertex
  int64_t kth_unused(uint64_t k) const;          // the k-th unused vertex (k from 1), or -1
  std::vector<uint32_t> stamp_;            // vertex -> 1 + the point whose candidates last listed it
  std::vector<uint32_t> scratch_;
  std::vector<uint32_t> candidates_;
};

}  // namespace d3dmc
