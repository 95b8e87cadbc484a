#include "neighbourhood.h"

#include <algorithm>

namespace d3dmc::enc {

Neighbourhood build_neighbourhood(uint32_t vertex_count, const std::vector<Triangle>& faces) {
  // Every (vertex, other vertex of a face) pair, sorted: each vertex's neighbour list in order.
  std::vector<uint64_t> pairs;
  pairs.reserve(faces.size() * 6);
  for (const Triangle& f : faces)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (f[a] != f[b]) pairs.push_back(uint64_t(f[a]) << 32 | f[b]);
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  Neighbourhood n;
  n.first.assign(size_t(vertex_count) + 1, 0);
  n.neighbours.reserve(pairs.size());
  for (uint64_t p : pairs) {
    ++n.first[size_t(p >> 32) + 1];
    n.neighbours.push_back(uint32_t(p));
  }
  for (uint32_t v = 0; v < vertex_count; ++v) n.first[v + 1] += n.first[v];
  // Breadth first from each vertex not yet reached, lowest index first, neighbours in increasing order.
  n.rank.assign(vertex_count, UINT32_MAX);
  n.order.reserve(vertex_count);
  for (uint32_t s = 0; s < vertex_count; ++s) {
    if (n.rank[s] != UINT32_MAX) continue;
    n.rank[s] = uint32_t(n.order.size());
    n.order.push_back(s);
    for (size_t head = n.rank[s]; head < n.order.size(); ++head) {
      const uint32_t u = n.order[head];
      for (uint32_t k = n.first[u]; k < n.first[u + 1]; ++k) {
        const uint32_t w = n.neighbours[k];
        if (n.rank[w] != UINT32_MAX) continue;
        n.rank[w] = uint32_t(n.order.size());
        n.order.push_back(w);
      }
    }
  }
  return n;
}

}  // namespace d3dmc::enc
