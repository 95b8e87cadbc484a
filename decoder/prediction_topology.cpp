#include "prediction_topology.h"

#include <algorithm>

namespace d3dmc::dec {

PredictionTopology build_prediction_topology(uint32_t vertex_count, const std::vector<Triangle>& faces) {
  PredictionTopology t;
  // Neighbours( v ): the vertices other than v that share a face with v.
  std::vector<uint32_t> degree(size_t(vertex_count) + 1, 0);
  for (const Triangle& f : faces)
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        if (f[j] != f[k]) ++degree[f[k]];
  t.first.assign(size_t(vertex_count) + 1, 0);
  for (uint32_t v = 0; v < vertex_count; ++v) t.first[v + 1] = t.first[v] + degree[v];
  t.neighbours.resize(t.first[vertex_count]);
  std::vector<uint32_t> fill(t.first.begin(), t.first.end() - 1);
  for (const Triangle& f : faces)
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        if (f[j] != f[k]) t.neighbours[fill[f[k]]++] = f[j];
  // Remove repeats (an edge shared by two faces is listed twice) by marking the neighbours
  // taken, then sort the few that are left, compacting in place.
  std::vector<uint32_t> taken_by(vertex_count, 0);  // v + 1 once taken as a neighbour of v
  uint32_t out = 0;
  for (uint32_t v = 0; v < vertex_count; ++v) {
    const uint32_t begin = t.first[v], end = t.first[v + 1], list = out;
    for (uint32_t k = begin; k < end; ++k) {
      const uint32_t w = t.neighbours[k];
      if (taken_by[w] == v + 1) continue;
      taken_by[w] = v + 1;
      t.neighbours[out++] = w;
    }
    // Increasing order, by insertion: a vertex has few neighbours.
    for (uint32_t i = list + 1; i < out; ++i) {
      const uint32_t x = t.neighbours[i];
      uint32_t at = i;
      for (; at > list && t.neighbours[at - 1] > x; --at) t.neighbours[at] = t.neighbours[at - 1];
      t.neighbours[at] = x;
    }
    t.first[v] = list;
  }
  t.first[vertex_count] = out;
  t.neighbours.resize(out);
  // PredictionOrder: for each vertex s in increasing order not yet visited, a breadth-first
  // traversal from s that visits each vertex's neighbours in increasing order.
  t.order.reserve(vertex_count);
  std::vector<uint8_t> visited(vertex_count, 0);
  for (uint32_t s = 0; s < vertex_count; ++s) {
    if (visited[s]) continue;
    visited[s] = 1;
    size_t head = t.order.size();
    t.order.push_back(s);
    while (head < t.order.size()) {
      const uint32_t u = t.order[head++];
      for (uint32_t k = t.first[u]; k < t.first[u + 1]; ++k) {
        const uint32_t w = t.neighbours[k];
        if (!visited[w]) {
          visited[w] = 1;
          t.order.push_back(w);
        }
      }
    }
  }
  t.rank.resize(vertex_count);
  for (uint32_t i = 0; i < vertex_count; ++i) t.rank[t.order[i]] = i;
  t.ranked_first.resize(size_t(vertex_count) + 1);
  t.ranked_neighbours.resize(t.neighbours.size());
  uint32_t filled = 0;
  for (uint32_t i = 0; i < vertex_count; ++i) {
    const uint32_t v = t.order[i];
    t.ranked_first[i] = filled;
    for (uint32_t k = t.first[v]; k < t.first[v + 1]; ++k) t.ranked_neighbours[filled++] = t.rank[t.neighbours[k]];
  }
  t.ranked_first[vertex_count] = filled;
  return t;
}

}  // namespace d3dmc::dec
