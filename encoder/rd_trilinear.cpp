// The trilinear cells' errors four vertices at a time (rd_search_parts.h).
#include <cmath>

#include "rd_search_parts.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define D3DMC_TRILINEAR_AVX2 1
#endif

namespace d3dmc::enc::rd {

bool trilinear_exact_in_doubles(const Motion corner[8], int s) {
  if (s < 0 || s > 40) return false;
  int64_t widest = 0;
  for (int k = 0; k < 8; ++k)
    for (int c = 0; c < 3; ++c) widest = std::max<int64_t>(widest, corner[k][c] < 0 ? -corner[k][c] : corner[k][c]);
  // Every interpolated value lies between the corners' (the rounded quotient stays between a and
  // b), so every difference is below 2 widest and every product below 2 widest 2^s.
  return widest < (int64_t{1} << 40) && (2 * widest + 1) < (int64_t{1} << (51 - s));
}

#if D3DMC_TRILINEAR_AVX2

namespace {

// a + floor( ( ( b - a ) u + h ) / 2^s ): every operand and result an integer below 2^52, so
// that each step is exact, as the integer steps of trilinear_lerp are.
__attribute__((target("avx2"))) inline __m256d lerp4(__m256d a, __m256d b, __m256d u, __m256d h, __m256d inverse) {
  return _mm256_add_pd(a, _mm256_floor_pd(_mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(b, a), u), h), inverse)));
}

__attribute__((target("avx2"))) uint32_t errors_avx2(const TrilinearCell& cell, const double* px, const double* py,
                                                     const double* pz, const double* mx, const double* my,
                                                     const double* mz, uint32_t count, double* error) {
  const __m256d h = _mm256_set1_pd(double((int64_t{1} << cell.s) >> 1));
  const __m256d inverse = _mm256_set1_pd(std::ldexp(1.0, -cell.s));
  const __m256d ox = _mm256_set1_pd(cell.origin[0]), oy = _mm256_set1_pd(cell.origin[1]), oz = _mm256_set1_pd(cell.origin[2]);
  uint32_t k = 0;
  for (; k + 4 <= count; k += 4) {
    const __m256d u0 = _mm256_sub_pd(_mm256_loadu_pd(px + k), ox);
    const __m256d u1 = _mm256_sub_pd(_mm256_loadu_pd(py + k), oy);
    const __m256d u2 = _mm256_sub_pd(_mm256_loadu_pd(pz + k), oz);
    __m256d d[3];
    for (int c = 0; c < 3; ++c) {
      __m256d along_x[4];
      for (int j = 0; j < 4; ++j)
        along_x[j] = lerp4(_mm256_set1_pd(cell.corner[2 * j][c]), _mm256_set1_pd(cell.corner[2 * j + 1][c]), u0, h, inverse);
      d[c] = lerp4(lerp4(along_x[0], along_x[1], u1, h, inverse), lerp4(along_x[2], along_x[3], u1, h, inverse), u2, h,
                   inverse);
    }
    // ( x x + y y ) + z z, each step rounded as the search's, and its square root (euclidean).
    const __m256d x = _mm256_sub_pd(d[0], _mm256_loadu_pd(mx + k));
    const __m256d y = _mm256_sub_pd(d[1], _mm256_loadu_pd(my + k));
    const __m256d z = _mm256_sub_pd(d[2], _mm256_loadu_pd(mz + k));
    const __m256d xx = _mm256_mul_pd(x, x), yy = _mm256_mul_pd(y, y), zz = _mm256_mul_pd(z, z);
    const __m256d sum = _mm256_add_pd(_mm256_add_pd(xx, yy), zz);
    _mm256_storeu_pd(error + k, cell.squared ? sum : _mm256_sqrt_pd(sum));
  }
  return k;
}

bool avx2_available() {
  static const bool available = __builtin_cpu_supports("avx2");
  return available;
}

}  // namespace

uint32_t trilinear_errors(const TrilinearCell& cell, const double* px, const double* py, const double* pz,
                          const double* mx, const double* my, const double* mz, uint32_t count, double* error) {
  if (!avx2_available()) return 0;
  return errors_avx2(cell, px, py, pz, mx, my, mz, count, error);
}

#else

uint32_t trilinear_errors(const TrilinearCell&, const double*, const double*, const double*, const double*,
                          const double*, const double*, uint32_t, double*) {
  return 0;
}

#endif

}  // namespace d3dmc::enc::rd
