// Parts of the RD octree search (rd_planner.cpp): its tree of cells, the exact arithmetic its
// sweeps share, the coding plan of a searched tree and the search at a grid of lambdas.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "octree_plan.h"
#include "rd_planner.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace d3dmc::enc::rd {

enum Choice : uint8_t { kZero, kDirect, kMean, kTrilinear, kPredicted, kSplit };

struct Node {
  uint32_t begin, end;  // range of the vertex order
  int depth;
  LatticePoint origin;
  int32_t child[8];     // -1: no vertices there
  bool splittable;
  bool single_child;    // one child holds all the vertices
  int32_t fit;          // index into the corner fits, -1 when trilinear is not considered
  double mean[3];
};

inline double euclidean(double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); }

// Quantizer::dequantize by table: the search dequantizes every vertex and every cell's mean and
// corners at each quantization it tries, and the table costs a division per coded magnitude
// (at most 2^11 per component) where the quantizer costs one per value.
class Dequantizer {
 public:
  explicit Dequantizer(const Quantizer& quantizer) : quantizer_(quantizer) {
    for (int c = 0; c < 3; ++c) {
      table_[c].resize(size_t(quantizer.max_coded) + 1);
      for (int64_t m = 0; m <= quantizer.max_coded; ++m) table_[c][size_t(m)] = quantizer.dequantize(m, c);
    }
  }
  int64_t operator()(int64_t q, int c) const {
    const uint64_t m = uint64_t(q < 0 ? -q : q);
    if (m >= table_[c].size()) return quantizer_.dequantize(q, c);
    return q < 0 ? -table_[c][m] : table_[c][m];
  }
  Motion operator()(const Values& q) const { return {(*this)(q[0], 0), (*this)(q[1], 1), (*this)(q[2], 2)}; }

 private:
  const Quantizer& quantizer_;
  std::vector<int64_t> table_[3];
};

// Least-squares corner vectors of a cell (fit_trilinear).
struct Fit {
  double data[8][3];
};

// A leaf choice of a node: its distortion and bits, for the lambda grid.
struct LeafOption {
  double distortion, bits;
};
static constexpr int kMaxLeafOptions = 5;  // zero, direct, predicted, mean, trilinear
struct NodeOptions {
  LeafOption option[kMaxLeafOptions];
  int count = 0;
  double split_bits = -1;  // < 0: not splittable
  void add(double distortion, double bits) { option[count++] = {distortion, bits}; }
};

// The bottom-up search again at every lambda of the grid, from the options the search recorded
// for each node: one sweep per lambda over arrays the size of the tree.
std::vector<RdGridPoint> grid_search(const std::vector<Node>& nodes, const std::vector<NodeOptions>& options,
                                     const std::vector<double>& lambdas);

// The searched tree: cells in pre-order, the vertex order they index, their corner fits, and
// the motion.
struct PlanTree {
  const std::vector<Node>& nodes;
  const std::vector<uint32_t>& order;
  const std::vector<Fit>& fits;
  const std::vector<Motion>& motion;
};

// The plan of cell n and those below it by the choice of every cell.
CellPlan build_cell_plan(const PlanTree& tree, size_t n, const std::vector<uint8_t>& choice, const Quantizer& quantizer);

// The sweeps' block of vertices: their errors are computed together, then summed in order.
inline constexpr uint32_t kBlock = 16;

// error[ k ] = the squared distance of (rx, ry, rz) from (mx[ k ], my[ k ], mz[ k ]), k < count,
// x x + y y + z z in that order, and for the Euclidean distance its square root (as euclidean
// computes it): two at a time where SSE2 is there (sqrt is exact IEEE either way).
template <bool kSquared>
inline void distances(double rx, double ry, double rz, const double* mx, const double* my, const double* mz,
                      uint32_t count, double* error) {
  uint32_t k = 0;
#if defined(__SSE2__)
  const __m128d x0 = _mm_set1_pd(rx), y0 = _mm_set1_pd(ry), z0 = _mm_set1_pd(rz);
  for (; k + 2 <= count; k += 2) {
    const __m128d x = _mm_sub_pd(x0, _mm_loadu_pd(mx + k));
    const __m128d y = _mm_sub_pd(y0, _mm_loadu_pd(my + k));
    const __m128d z = _mm_sub_pd(z0, _mm_loadu_pd(mz + k));
    const __m128d squared = _mm_add_pd(_mm_add_pd(_mm_mul_pd(x, x), _mm_mul_pd(y, y)), _mm_mul_pd(z, z));
    _mm_storeu_pd(error + k, kSquared ? squared : _mm_sqrt_pd(squared));
  }
#endif
  for (; k < count; ++k) {
    const double x = rx - mx[k], y = ry - my[k], z = rz - mz[k];
    error[k] = kSquared ? x * x + y * y + z * z : euclidean(x, y, z);
  }
}

// A trilinear cell's dequantized corners and origin as doubles, and its size 2^s; squared: the
// errors are squared distances (RdParams::squared_error).
struct TrilinearCell {
  double corner[8][3];
  double origin[3];
  int s;
  bool squared;
};

// Whether trilinear_motion's integer steps with these corners are exact in doubles (every value
// an integer of magnitude below 2^52), so that trilinear_errors gives what it gives.
bool trilinear_exact_in_doubles(const Motion corner[8], int s);

// error[ k ] = the Euclidean distance (or its square) of the cell's trilinear motion at the
// reference position (px[ k ], py[ k ], pz[ k ]) from the motion (mx[ k ], my[ k ], mz[ k ]), as
// the search computes it from trilinear_motion, for k below the count returned (a multiple of 4, at most count;
// 0 where the processor has no 4-wide doubles). Only where trilinear_exact_in_doubles holds and
// every motion component is below 2^50.
uint32_t trilinear_errors(const TrilinearCell& cell, const double* px, const double* py, const double* pz,
                          const double* mx, const double* my, const double* mz, uint32_t count, double* error);

}  // namespace d3dmc::enc::rd
