// The encoder's model of a P-mesh octree (clauses 8.4.1-8.4.5 mirrored): the quantizer, the
// coding plan of each cell, and the reconstruction a conforming decoder makes of a plan.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "canonical.h"
#include "syntax.h"

namespace d3dmc::enc {

struct MeshLattice;  // mesh_lattice.h

using Motion = std::array<int64_t, 3>;  // lattice units
using Values = std::array<int32_t, 3>;  // quantized, as coded

struct Quantizer {
  int64_t range[3] = {0, 0, 0};  // mv_range[ c ]
  int64_t levels = 1;            // L = 2^(b-1) - 1
  int64_t max_coded = 1;         // 2^b - 1

  Quantizer() = default;
  // range_scale: mv_range[ c ] is the largest motion magnitude times range_scale / 256, rounded
  // up; a scale below 256 gives a finer step, the motions above mv_range using the levels up
  // to MaxCodedMv (at least 128: every motion stays codable).
  // uniform_step: every coded component's mv_range is the largest of the three, so that one
  // quantization step serves x, y and z (the squared error weighs the components alike).
  Quantizer(const std::vector<Motion>& motion, int mv_quant_bits, int range_scale = 256, bool uniform_step = false);

  int32_t quantize(double d, int c) const {
    if (range[c] == 0) return 0;
    const int64_t q = round_half_away(d * double(levels) / double(range[c]));
    return int32_t(q < -max_coded ? -max_coded : q > max_coded ? max_coded : q);
  }
  // std::llround, inline: the RD search quantizes every cell's mean and corners at every
  // quantization tried, and the library call is a large part of that.
  static int64_t round_half_away(double x) {
    if (!(std::fabs(x) < 0x1p62)) return std::llround(x);
    const int64_t t = int64_t(x);       // toward zero
    const double fraction = x - double(t);  // exact
    return t + int64_t(fraction >= 0.5) - int64_t(fraction <= -0.5);  // no branch: the data decide
  }
  int64_t dequantize(int64_t q, int c) const {
    const int64_t magnitude = ((q < 0 ? -q : q) * range[c] + (levels >> 1)) / levels;
    return q < 0 ? -magnitude : magnitude;
  }
  Motion dequantize(const Values& q) const { return {dequantize(q[0], 0), dequantize(q[1], 1), dequantize(q[2], 2)}; }
  Values quantize(const double d[3]) const { return {quantize(d[0], 0), quantize(d[1], 1), quantize(d[2], 2)}; }
};

// One cell's coding decision, in the order the bitstream codes it.
struct CellPlan {
  std::vector<uint32_t> vertices;  // in the order the decoder lists them
  bool nonzero = false;
  bool split = false;
  CellMode mode = CellMode::direct;
  std::vector<Values> values;      // per vertex (direct), one (mean), eight (trilinear), none (predicted)
  std::vector<CellPlan> children;  // eight when split
};

// The octree over the reference positions: root cell and partition rule.
struct OctreeGeometry {
  LatticePoint root_origin{};
  int root_log2 = 0;

  explicit OctreeGeometry(const std::vector<LatticePoint>& reference);
  int child_index(const LatticePoint& p, int depth) const {
    const int bit = root_log2 - depth - 1;
    int k = 0;
    for (int c = 0; c < 3; ++c) k |= (((p[c] - root_origin[c]) >> bit) & 1) << c;
    return k;
  }
  LatticePoint child_origin(const LatticePoint& origin, int depth, int k) const {
    LatticePoint child = origin;
    for (int c = 0; c < 3; ++c) child[c] += ((k >> c) & 1) << (root_log2 - depth - 1);
    return child;
  }
};

// 8.4.5 mirrored: the interpolated motion at offset u inside a cell of size 2^s. Inline: the RD
// search interpolates every vertex of every cell at every quantization it tries.
// ( a ( 2^s - u ) + b u + 2^(s-1) ) >> s, as 8.4.5 writes it, is a + ( ( ( b - a ) u + 2^(s-1) ) >> s ):
// a 2^s leaves the floor of the quotient by 2^s as a whole, and one product is left.
inline int64_t trilinear_lerp(int64_t a, int64_t b, int64_t u, int s) {
  return a + (((b - a) * u + ((int64_t{1} << s) >> 1)) >> s);
}
inline Motion trilinear_motion(const Motion corner[8], const int64_t u[3], int s) {
  Motion d;
  for (int c = 0; c < 3; ++c) {
    int64_t along_x[4];
    for (int j = 0; j < 4; ++j) along_x[j] = trilinear_lerp(corner[2 * j][c], corner[2 * j + 1][c], u[0], s);
    d[c] = trilinear_lerp(trilinear_lerp(along_x[0], along_x[1], u[1], s), trilinear_lerp(along_x[2], along_x[3], u[1], s),
                          u[2], s);
  }
  return d;
}

// Least-squares corner vectors (the paper's o = (W^T W)^-1 W^T d), regularized towards the
// cell's mean so that corners no vertex weighs stay near the data. vectorized: the sums four
// elements at a time where the processor has AVX2, the same to the bit as one at a time (false:
// one at a time, which the tests compare them with).
void fit_trilinear(const std::vector<LatticePoint>& reference, const std::vector<Motion>& motion,
                   const uint32_t* vertices, size_t count, const LatticePoint& origin, int s, double corners[8][3],
                   bool vectorized = true);

// The reconstruction a conforming decoder makes of a plan (8.4.4-8.4.6 mirrored); the vertices
// of predicted cells are left for code_predicted_vertices (8.4.7). snap: the P-mesh's mesh
// lattice (8.4.8), or null.
void reconstruct_plan(const CellPlan& plan, int depth, const LatticePoint& origin, const OctreeGeometry& geometry,
                      const Quantizer& quantizer, const std::vector<LatticePoint>& reference, int position_bits,
                      std::vector<LatticePoint>* out, const MeshLattice* snap = nullptr);

// Sets predicted[ v ] for every vertex of a predicted cell of the plan.
void mark_predicted(const CellPlan& plan, std::vector<uint8_t>* predicted);

// What a P-mesh plan is made from, for plan overrides.
struct PlanInputs {
  uint32_t mesh_index;
  const std::vector<LatticePoint>& reference;
  const std::vector<Motion>& motion;
  const Quantizer& quantizer;
  const OctreeGeometry& geometry;
  int max_depth;  // octree_max_depth: RootLog2
};

// Replacements for the encoder's own choices, for conformance streams that the coders would not
// make (a test-stream generator's tools). Each, where set, decides for a P-mesh; they never make
// a stream that is not conforming.
struct StreamOverrides {
  std::function<int(uint32_t mesh_index)> mv_quant_bits;  // 5..11, or 0 for the encoder's choice
  std::function<bool(uint32_t mesh_index, int* unary_cutoff, int* eg_order)> binarization;  // true: use these
  std::function<CellPlan(const PlanInputs& inputs)> plan;  // vertices of each cell in increasing order
  // The permutation code of order-preserving edgebreaker I-meshes (edgebreaker_permuted,
  // edgebreaker_delta_permuted, or edgebreaker_mapped with the order-map tool on); sequential:
  // the shortest.
  IntraOrderMode permutation_mode = IntraOrderMode::sequential;
  // Where set, the stream enables the mesh lattice (version 1.2); a P-mesh for which it returns
  // true is coded with mesh_lattice_flag 1 and this lattice (origin in lattice units, period in
  // 1/256 lattice units), whatever its input.
  std::function<bool(uint32_t mesh_index, int64_t origin[3], int64_t period[3])> mesh_lattice;
  int min_version_minor = 0;  // the stream's version_minor is at least this (1.2 without the lattice)
  // Version 1.5 P-mesh headers: where set, the P-mesh is coded with octree_max_depth this far
  // below RootLog2 (at most RootLog2), the planner splitting no deeper; -1: the encoder's depth.
  std::function<int(uint32_t mesh_index)> depth_reduction;
  // Where set and true, the P-mesh is quantized with a step per component (as without the
  // uniform-step tool), so that its mv_range values may differ.
  std::function<bool(uint32_t mesh_index)> per_component_range;
  // With the residual-prediction tool: residual_prediction_weight of each P-mesh (0..3), or -1
  // for the encoder's choice.
  std::function<int(uint32_t mesh_index)> residual_weight;
  // With the affine-prediction tool: affine_prediction_ridge of each P-mesh (0..3), or -1 for the
  // encoder's choice.
  std::function<int(uint32_t mesh_index)> affine_ridge;
  // Version 1.6 P-mesh headers: p_header_inherit_flag of each P-mesh after the first of its GOM: 0
  // never, 1 wherever mv_quant_bits and the depth allow it (the previous binarization then kept
  // whatever it costs), or -1 for the encoder's choice.
  std::function<int(uint32_t mesh_index)> header_inherit;
};

}  // namespace d3dmc::enc
