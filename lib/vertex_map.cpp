#include "vertex_map.h"

#include <algorithm>
#include <numeric>

namespace d3dmc {

const ContextSet kMapContextSets[kMapContextSetCount] = {
    {"vertex_map_reuse_flag", kMapCtxReuse, 1, {0, 0}},
    {"vertex_map_candidate_idx", kMapCtxCandidate, kMapCandidateContexts, {0, 0}},
    {"vertex_map_far_class", kMapCtxFarClass, kMapClassContexts, {0, 0}},
    {"vertex_map_near_class", kMapCtxNearClass, kMapClassContexts, {0, 0}},
};

MapContextTable initial_map_contexts() {
  MapContextTable table{};
  for (const ContextSet& set : kMapContextSets)
    for (int i = 0; i < set.count; ++i) table[size_t(set.offset + i)] = set.init;
  return table;
}

VertexMapModel::VertexMapModel(const std::vector<LatticePoint>& points, const std::vector<Triangle>& faces,
                               uint32_t vertex_count)
    : map_(points.size(), 0), assigned_(vertex_count, false), unused_tree_(size_t(vertex_count) + 1, 0),
      stamp_(vertex_count, 0) {
  // Every vertex unused: node i of the tree counts the lowbit( i ) vertices up to i.
  for (uint32_t i = 1; i <= vertex_count; ++i) unused_tree_[i] = i & (~i + 1);
  while ((int64_t{1} << (tree_top_ + 1)) <= int64_t(vertex_count)) ++tree_top_;
  const size_t n = points.size();
  adjacency_start_.assign(n + 1, 0);
  for (const Triangle& t : faces)
    for (uint32_t p : t) adjacency_start_[p + 1] += 2;
  for (size_t p = 0; p < n; ++p) adjacency_start_[p + 1] += adjacency_start_[p];
  adjacency_.resize(adjacency_start_[n]);
  std::vector<uint32_t> fill(adjacency_start_.begin(), adjacency_start_.end() - 1);
  for (const Triangle& t : faces)
    for (int c = 0; c < 3; ++c) {
      adjacency_[fill[t[c]]++] = t[(c + 1) % 3];
      adjacency_[fill[t[c]]++] = t[(c + 2) % 3];
    }
  // Points with equal positions form a group; a group's vertex list has room for one vertex per point.
  // The points sorted by position, then index: a key of plain integers compares without a call.
  // x and y in one unsigned word, each offset by 2^31 so that unsigned order is signed order.
  struct Keyed {
    uint64_t xy;
    int32_t z;
    uint32_t point;
  };
  const auto biased = [](int32_t c) { return uint64_t(uint32_t(c) ^ 0x80000000u); };
  std::vector<Keyed> order(n);
  for (size_t p = 0; p < n; ++p) order[p] = {biased(points[p][0]) << 32 | biased(points[p][1]), points[p][2], uint32_t(p)};
  std::sort(order.begin(), order.end(), [](const Keyed& a, const Keyed& b) {
    return a.xy != b.xy ? a.xy < b.xy : a.z != b.z ? a.z < b.z : a.point < b.point;
  });
  group_of_.resize(n);
  group_vertices_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    if (i == 0 || order[i].xy != order[i - 1].xy || order[i].z != order[i - 1].z) {
      group_start_.push_back(uint32_t(i));
      group_size_.push_back(0);
    }
    group_of_[order[i].point] = uint32_t(group_start_.size() - 1);
  }
}

const uint32_t* VertexMapModel::reuse_list(uint32_t j, uint32_t* count) const {
  const uint32_t g = group_of_[j];
  *count = group_size_[g];
  return group_vertices_.data() + group_start_[g];
}

const std::vector<uint32_t>& VertexMapModel::candidates(uint32_t j) {
  scratch_.clear();
  for (uint32_t i = adjacency_start_[j]; i < adjacency_start_[j + 1]; ++i)
    if (adjacency_[i] < j) scratch_.push_back(adjacency_[i]);
  // Decreasing point index; the lists are a point's few neighbours, so an insertion sort.
  for (size_t i = 1; i < scratch_.size(); ++i) {
    const uint32_t x = scratch_[i];
    size_t at = i;
    for (; at > 0 && scratch_[at - 1] < x; --at) scratch_[at] = scratch_[at - 1];
    scratch_[at] = x;
  }
  candidates_.clear();
  for (uint32_t k : scratch_) {
    const uint32_t v = map_[k];
    if (stamp_[v] == j + 1) continue;
    stamp_[v] = j + 1;
    candidates_.push_back(v);
  }
  return candidates_;
}

uint32_t VertexMapModel::unused_below(uint32_t vertex) const {
  uint32_t count = 0;
  for (uint32_t i = vertex; i > 0; i &= i - 1) count += unused_tree_[i];
  return count;
}

int64_t VertexMapModel::kth_unused(uint64_t k) const {
  if (k == 0 || k > uint64_t(assigned_.size()) - assigned_count_) return -1;
  uint64_t at = 0;  // the tree position below which fewer than k vertices are unused
  for (int b = tree_top_; b >= 0; --b) {
    const uint64_t next = at + (uint64_t{1} << b);
    if (next < unused_tree_.size() && unused_tree_[next] < k) {
      at = next;
      k -= unused_tree_[next];
    }
  }
  return int64_t(at);  // vertex at (0-based) is the k-th
}

int64_t VertexMapModel::step_unused(uint32_t pred, int64_t delta) const {
  if (delta == 0) return pred < assigned_.size() && !assigned_[pred] ? int64_t(pred) : -1;
  // Unused vertices up to and including pred, then count on from there.
  const uint64_t through = unused_below(pred) + (pred < assigned_.size() && !assigned_[pred] ? 1 : 0);
  if (delta > 0) return kth_unused(through + uint64_t(delta));
  const uint64_t before = unused_below(pred);
  return uint64_t(-delta) > before ? -1 : kth_unused(before - uint64_t(-delta) + 1);
}

int64_t VertexMapModel::unused_delta(uint32_t pred, uint32_t vertex) const {
  if (vertex == pred) return 0;
  if (vertex > pred) return int64_t(unused_below(vertex + 1)) - int64_t(unused_below(pred + 1));
  return -(int64_t(unused_below(pred)) - int64_t(unused_below(vertex)));
}

void VertexMapModel::assign(uint32_t j, uint32_t vertex) {
  map_[j] = vertex;
  if (assigned_[vertex]) return;
  assigned_[vertex] = true;
  ++assigned_count_;
  for (uint32_t i = vertex + 1; i < unused_tree_.size(); i += i & (~i + 1)) --unused_tree_[i];
  const uint32_t g = group_of_[j];
  group_vertices_[group_start_[g] + group_size_[g]++] = vertex;
}

}  // namespace d3dmc
