#include "affine_prediction.h"

#include "coverage.h"
#include "rounded_division.h"
#include "syntax.h"

namespace d3dmc::dec {

namespace {

int64_t magnitude(int64_t x) { return x < 0 ? -x : x; }

// Sign( a ) * ( Abs( a ) >> s ).
int64_t signed_shift(int64_t a, int s) {
  const int64_t q = magnitude(a) >> s;
  return a < 0 ? -q : q;
}

int64_t clip3(int64_t lo, int64_t hi, int64_t x) { return x < lo ? lo : x > hi ? hi : x; }

}  // namespace

void affine_correction(int ridge, const AffineNeighbours& k, const int64_t reference_v[3], const int64_t mean[3],
                       int64_t correction[3]) {
  correction[0] = correction[1] = correction[2] = 0;
  const int n = k.count;
  if (n < 2) return;
  // The centre of the neighbours' reference positions and their offsets from it.
  int64_t centre[3];
  for (int c = 0; c < 3; ++c) {
    int64_t sum = 0;
    for (int i = 0; i < n; ++i) sum += k.reference[i][c];
    centre[c] = signed_quotient(sum, n >> 1, n);
  }
  int64_t largest = 0;
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const int64_t r = magnitude(k.reference[i][c] - centre[c]);
      if (r > largest) largest = r;
    }
  int s = 0;
  while ((largest >> s) >= (int64_t{1} << kAffineOffsetBits)) ++s;
  if (s > 0) D3DMC_COVER("affine_prediction:offsets_scaled");
  int64_t a[8][3], target[3];
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) a[i][c] = signed_shift(k.reference[i][c] - centre[c], s);
  for (int c = 0; c < 3; ++c) {
    target[c] = clip3(-kAffineTargetClip, kAffineTargetClip, signed_shift(reference_v[c] - centre[c], s));
    if (magnitude(target[c]) == kAffineTargetClip) D3DMC_COVER("affine_prediction:target_clipped");
  }
  // M = sum of a a^T plus the ridge on its diagonal; C = sum of the motion deviations times a^T.
  int64_t m[3][3] = {}, cross[3][3] = {};
  for (int i = 0; i < n; ++i) {
    int64_t d[3];
    for (int c = 0; c < 3; ++c) d[c] = clip3(-kAffineMotionClip, kAffineMotionClip, k.motion[i][c] - mean[c]);
    for (int r = 0; r < 3; ++r)
      for (int j = 0; j < 3; ++j) {
        m[r][j] += a[i][r] * a[i][j];
        cross[r][j] += d[r] * a[i][j];
      }
  }
  const int64_t trace = m[0][0] + m[1][1] + m[2][2];
  int64_t mu = trace * kAffineRidge[ridge] / (16 * int64_t(n));
  if (mu < 1) mu = 1;
  for (int j = 0; j < 3; ++j) m[j][j] += mu;
  // Y = 2^20 M^-1 target, by the adjugate; Det > 0 as M is positive definite.
  const int64_t adj[3][3] = {
      {m[1][1] * m[2][2] - m[1][2] * m[2][1], m[0][2] * m[2][1] - m[0][1] * m[2][2], m[0][1] * m[1][2] - m[0][2] * m[1][1]},
      {m[1][2] * m[2][0] - m[1][0] * m[2][2], m[0][0] * m[2][2] - m[0][2] * m[2][0], m[0][2] * m[1][0] - m[0][0] * m[1][2]},
      {m[1][0] * m[2][1] - m[1][1] * m[2][0], m[0][1] * m[2][0] - m[0][0] * m[2][1], m[0][0] * m[1][1] - m[0][1] * m[1][0]}};
  const int64_t det = m[0][0] * adj[0][0] + m[0][1] * adj[1][0] + m[0][2] * adj[2][0];
  int64_t y[3];
  for (int j = 0; j < 3; ++j) {
    const int64_t t = adj[j][0] * target[0] + adj[j][1] * target[1] + adj[j][2] * target[2];
    y[j] = signed_quotient(t * (int64_t{1} << kAffineFractionBits), det >> 1, det);
  }
  for (int c = 0; c < 3; ++c) {
    const int64_t z = cross[c][0] * y[0] + cross[c][1] * y[1] + cross[c][2] * y[2];
    correction[c] = signed_quotient(z, int64_t{1} << (kAffineFractionBits - 1), int64_t{1} << kAffineFractionBits);
  }
}

}  // namespace d3dmc::dec
