#include "octree_plan.h"

#include "mesh_lattice.h"

#include <algorithm>
#include <cmath>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace d3dmc::enc {

Quantizer::Quantizer(const std::vector<Motion>& motion, int mv_quant_bits, int range_scale, bool uniform_step)
    : levels(quant_levels(mv_quant_bits)), max_coded(max_coded_mv(mv_quant_bits)) {
  for (const Motion& d : motion)
    for (int c = 0; c < 3; ++c) range[c] = std::max<int64_t>(range[c], d[c] < 0 ? -d[c] : d[c]);
  if (uniform_step) {
    // A component without motion stays uncoded (mv_range 0); the others share the widest range.
    const int64_t widest = std::max({range[0], range[1], range[2]});
    for (int c = 0; c < 3; ++c)
      if (range[c] > 0) range[c] = widest;
  }
  if (range_scale != 256)
    for (int c = 0; c < 3; ++c) range[c] = (range[c] * range_scale + 255) / 256;
}

OctreeGeometry::OctreeGeometry(const std::vector<LatticePoint>& reference) {
  LatticePoint lo = reference[0], hi = reference[0];
  for (const LatticePoint& p : reference)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], p[c]);
      hi[c] = std::max(hi[c], p[c]);
    }
  int32_t extent = 0;
  for (int c = 0; c < 3; ++c) extent = std::max(extent, hi[c] - lo[c]);
  root_origin = lo;
  while ((int64_t{1} << root_log2) <= extent) ++root_log2;
}

namespace {
// Solves the 8 x 8 system a x = b in place (partial pivoting); a is well conditioned by construction.
void solve8(double a[8][8], double b[8][3]) {
  for (int col = 0; col < 8; ++col) {
    int pivot = col;
    for (int r = col + 1; r < 8; ++r)
      if (std::fabs(a[r][col]) > std::fabs(a[pivot][col])) pivot = r;
    std::swap(a[col], a[pivot]);
    std::swap(b[col], b[pivot]);
    for (int r = col + 1; r < 8; ++r) {
      const double f = a[r][col] / a[col][col];
      for (int k = col; k < 8; ++k) a[r][k] -= f * a[col][k];
      for (int c = 0; c < 3; ++c) b[r][c] -= f * b[col][c];
    }
  }
  for (int row = 7; row >= 0; --row)
    for (int c = 0; c < 3; ++c) {
      double sum = b[row][c];
      for (int k = row + 1; k < 8; ++k) sum -= a[row][k] * b[k][c];
      b[row][c] = sum / a[row][row];
    }
}

#if defined(__x86_64__) && defined(__GNUC__)
// fit_trilinear's sums four elements at a time: each element summed in the same order of the
// same products (w[ r ] w[ k ], w[ r ] dm[ c ]) as one at a time, and so to the bit. Row r of a
// from the quad holding a[ r ][ r ] on (what it adds below the diagonal is left out); the
// corners summed by component.
__attribute__((target("avx2"))) void fit_sums_avx2(const std::vector<LatticePoint>& reference,
                                                   const std::vector<Motion>& motion, const uint32_t* vertices,
                                                   size_t count, const LatticePoint& origin, double inverse_size,
                                                   const double mean[3], double a[8][8], double corners[8][3]) {
  alignas(32) double upper[8][8] = {};
  alignas(32) double cross[3][8] = {};
  for (size_t i = 0; i < count; ++i) {
    const uint32_t v = vertices[i];
    double t[3];
    alignas(32) double w[8];
    for (int c = 0; c < 3; ++c) t[c] = double(reference[v][c] - origin[c]) * inverse_size;
    const double wx[2] = {1 - t[0], t[0]}, wy[2] = {1 - t[1], t[1]}, wz[2] = {1 - t[2], t[2]};
    for (int k = 0; k < 8; ++k) w[k] = wx[k & 1] * wy[(k >> 1) & 1] * wz[k >> 2];
    const __m256d low = _mm256_load_pd(w), high = _mm256_load_pd(w + 4);
    for (int r = 0; r < 8; ++r) {
      const __m256d wr = _mm256_set1_pd(w[r]);
      if (r < 4) _mm256_store_pd(upper[r], _mm256_add_pd(_mm256_load_pd(upper[r]), _mm256_mul_pd(wr, low)));
      _mm256_store_pd(upper[r] + 4, _mm256_add_pd(_mm256_load_pd(upper[r] + 4), _mm256_mul_pd(wr, high)));
    }
    for (int c = 0; c < 3; ++c) {
      const __m256d dm = _mm256_set1_pd(double(motion[v][c]) - mean[c]);
      _mm256_store_pd(cross[c], _mm256_add_pd(_mm256_load_pd(cross[c]), _mm256_mul_pd(low, dm)));
      _mm256_store_pd(cross[c] + 4, _mm256_add_pd(_mm256_load_pd(cross[c] + 4), _mm256_mul_pd(high, dm)));
    }
  }
  for (int r = 0; r < 8; ++r) {
    for (int k = r; k < 8; ++k) a[r][k] = upper[r][k];
    for (int c = 0; c < 3; ++c) corners[r][c] = cross[c][r];
  }
}

bool fit_avx2() {
  static const bool available = __builtin_cpu_supports("avx2");
  return available;
}
#endif

}  // namespace

void fit_trilinear(const std::vector<LatticePoint>& reference, const std::vector<Motion>& motion,
                   const uint32_t* vertices, size_t count, const LatticePoint& origin, int s, double corners[8][3],
                   bool vectorized) {
  const double size = double(int64_t{1} << s);
  const double inverse_size = 1 / size;  // exact: size is a power of two, and so x / size == x * inverse_size
  double mean[3] = {0, 0, 0};
  for (size_t i = 0; i < count; ++i)
    for (int c = 0; c < 3; ++c) mean[c] += double(motion[vertices[i]][c]);
  for (double& m : mean) m /= double(count);
  double a[8][8] = {};
  for (int r = 0; r < 8; ++r)
    for (int c = 0; c < 3; ++c) corners[r][c] = 0;
  bool summed = false;
  (void)vectorized;
#if defined(__x86_64__) && defined(__GNUC__)
  if (vectorized && fit_avx2()) {
    fit_sums_avx2(reference, motion, vertices, count, origin, inverse_size, mean, a, corners);
    summed = true;
  }
#endif
  for (size_t i = 0; !summed && i < count; ++i) {
    const uint32_t v = vertices[i];
    double t[3], w[8];
    for (int c = 0; c < 3; ++c) t[c] = double(reference[v][c] - origin[c]) * inverse_size;
    const double wx[2] = {1 - t[0], t[0]}, wy[2] = {1 - t[1], t[1]}, wz[2] = {1 - t[2], t[2]};
    for (int k = 0; k < 8; ++k) w[k] = wx[k & 1] * wy[(k >> 1) & 1] * wz[k >> 2];
    const double dm[3] = {double(motion[v][0]) - mean[0], double(motion[v][1]) - mean[1], double(motion[v][2]) - mean[2]};
    for (int r = 0; r < 8; ++r) {
      for (int k = r; k < 8; ++k) a[r][k] += w[r] * w[k];
      for (int c = 0; c < 3; ++c) corners[r][c] += w[r] * dm[c];
    }
  }
  double trace = 0;
  for (int r = 0; r < 8; ++r) {
    for (int k = 0; k < r; ++k) a[r][k] = a[k][r];
    trace += a[r][r];
  }
  const double ridge = 1e-6 * trace / 8 + 1e-12;
  for (int r = 0; r < 8; ++r) a[r][r] += ridge;
  solve8(a, corners);
  for (int k = 0; k < 8; ++k)
    for (int c = 0; c < 3; ++c) corners[k][c] += mean[c];
}

void reconstruct_plan(const CellPlan& plan, int depth, const LatticePoint& origin, const OctreeGeometry& geometry,
                      const Quantizer& quantizer, const std::vector<LatticePoint>& reference, int position_bits,
                      std::vector<LatticePoint>* out, const MeshLattice* snap) {
  if (plan.vertices.empty()) return;
  if (!plan.nonzero) {
    for (uint32_t v : plan.vertices) {
      (*out)[v] = reference[v];
      if (snap)
        for (int c = 0; c < 3; ++c) (*out)[v][c] = snap->snap(reference[v][c], c);
    }
    return;
  }
  if (plan.split) {
    for (int k = 0; k < 8; ++k)
      reconstruct_plan(plan.children[k], depth + 1, geometry.child_origin(origin, depth, k), geometry, quantizer,
                       reference, position_bits, out, snap);
    return;
  }
  if (plan.mode == CellMode::predicted) return;  // after the octree (8.4.7)
  const int64_t lattice_max = (int64_t{1} << position_bits) - 1;
  const int s = geometry.root_log2 - depth;
  Motion corner[8];
  if (plan.mode == CellMode::trilinear)
    for (int k = 0; k < 8; ++k) corner[k] = quantizer.dequantize(plan.values[k]);
  const Motion mean = plan.mode == CellMode::mean ? quantizer.dequantize(plan.values[0]) : Motion{0, 0, 0};
  for (size_t i = 0; i < plan.vertices.size(); ++i) {
    const uint32_t v = plan.vertices[i];
    Motion d;
    if (plan.mode == CellMode::direct) {
      d = quantizer.dequantize(plan.values[i]);
    } else if (plan.mode == CellMode::mean) {
      d = mean;
    } else {
      const int64_t u[3] = {reference[v][0] - origin[0], reference[v][1] - origin[1], reference[v][2] - origin[2]};
      d = trilinear_motion(corner, u, s);
    }
    for (int c = 0; c < 3; ++c) {
      const int64_t x = std::clamp<int64_t>(reference[v][c] + d[c], 0, lattice_max);
      (*out)[v][c] = snap ? snap->snap(x, c) : int32_t(x);
    }
  }
}

void mark_predicted(const CellPlan& plan, std::vector<uint8_t>* predicted) {
  if (!plan.nonzero) return;
  if (plan.split) {
    for (const CellPlan& child : plan.children) mark_predicted(child, predicted);
    return;
  }
  if (plan.mode == CellMode::predicted)
    for (uint32_t v : plan.vertices) (*predicted)[v] = 1;
}

}  // namespace d3dmc::enc
