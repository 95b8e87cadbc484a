// The coding plan of a searched tree, and the search at a grid of lambdas (rd_search_parts.h).
#include <algorithm>

#include "rd_search_parts.h"

namespace d3dmc::enc::rd {

CellPlan build_cell_plan(const PlanTree& tree, size_t n, const std::vector<uint8_t>& choice, const Quantizer& quantizer) {
  const Node& node = tree.nodes[n];
  CellPlan plan;
  // A cell lists its vertices in increasing index order (8.4.2); the search's order within
  // this range has been permuted further by the partitions of the cells below. A split cell's
  // list is its children's (disjoint, each in order) merged; a leaf's is sorted.
  if (choice[n] == kSplit) {
    plan.nonzero = true;
    plan.split = true;
    plan.children.reserve(8);
    for (int32_t child : node.child)
      plan.children.push_back(child >= 0 ? build_cell_plan(tree, size_t(child), choice, quantizer) : CellPlan{});
    std::vector<uint32_t> merged;
    for (const CellPlan& child : plan.children) {
      if (child.vertices.empty()) continue;
      merged.resize(plan.vertices.size() + child.vertices.size());
      std::merge(plan.vertices.begin(), plan.vertices.end(), child.vertices.begin(), child.vertices.end(), merged.begin());
      plan.vertices.swap(merged);
    }
    return plan;
  }
  plan.vertices.assign(tree.order.begin() + node.begin, tree.order.begin() + node.end);
  std::sort(plan.vertices.begin(), plan.vertices.end());
  switch (Choice(choice[n])) {
    case kZero:
    case kSplit: break;
    case kDirect:
      plan.mode = CellMode::direct;
      for (uint32_t v : plan.vertices) {
        const double d[3] = {double(tree.motion[v][0]), double(tree.motion[v][1]), double(tree.motion[v][2])};
        plan.values.push_back(quantizer.quantize(d));
      }
      break;
    case kMean:
      plan.mode = CellMode::mean;
      plan.values.push_back(quantizer.quantize(node.mean));
      break;
    case kTrilinear:
      plan.mode = CellMode::trilinear;
      for (int k = 0; k < 8; ++k) plan.values.push_back(quantizer.quantize(tree.fits[size_t(node.fit)].data[k]));
      break;
    case kPredicted:
      // The residuals are coded after the octree (8.4.7), in code_predicted_vertices.
      plan.mode = CellMode::predicted;
      plan.nonzero = true;
      break;
  }
  if (choice[n] != kZero && choice[n] != kSplit && choice[n] != kPredicted)
    for (const Values& q : plan.values) plan.nonzero |= q != Values{0, 0, 0};
  return plan;
}

std::vector<RdGridPoint> grid_search(const std::vector<Node>& nodes, const std::vector<NodeOptions>& options,
                                     const std::vector<double>& lambdas) {
  std::vector<RdGridPoint> out(lambdas.size());
  thread_local std::vector<double> bits, distortion;
  bits.resize(nodes.size());
  distortion.resize(nodes.size());
  for (size_t j = 0; j < lambdas.size(); ++j) {
    const double lambda = lambdas[j];
    for (size_t n = nodes.size(); n-- > 0;) {
      const NodeOptions& o = options[n];
      double best_bits = o.option[0].bits, best_distortion = o.option[0].distortion;
      double cost = best_distortion + lambda * best_bits;
      for (int k = 1; k < o.count; ++k) {
        const double c = o.option[k].distortion + lambda * o.option[k].bits;
        if (c < cost) {
          cost = c;
          best_bits = o.option[k].bits;
          best_distortion = o.option[k].distortion;
        }
      }
      if (o.split_bits >= 0) {
        double split_bits = o.split_bits, split_distortion = 0;
        for (int32_t child : nodes[n].child)
          if (child >= 0) {
            split_bits += bits[size_t(child)];
            split_distortion += distortion[size_t(child)];
          }
        if (split_distortion + lambda * split_bits < cost) {
          best_bits = split_bits;
          best_distortion = split_distortion;
        }
      }
      bits[n] = best_bits;
      distortion[n] = best_distortion;
    }
    out[j] = {bits[0], distortion[0]};
  }
  return out;
}

}  // namespace d3dmc::enc::rd
