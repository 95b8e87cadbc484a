#include "affine_fit.h"

#include <algorithm>
#include <cstdlib>

#include "spatial_prediction.h"

namespace d3dmc::enc {

namespace {

// Sign( a ) * ( |a| >> s ).
int64_t shifted(int64_t a, int s) {
  const int64_t q = std::llabs(a) >> s;
  return a < 0 ? -q : q;
}

}  // namespace

AffineSystem::AffineSystem(const FitNeighbours& fit, const int32_t* reference_v, const int64_t mean[3]) : n_(fit.count) {
  const int n = n_;
  if (n < 2) return;
  int64_t centre[3];
  for (int c = 0; c < 3; ++c) {
    int64_t sum = 0;
    for (int i = 0; i < n; ++i) sum += fit.reference[i][c];
    centre[c] = rounded_mean(sum, n);
  }
  // The neighbourhood's offsets, scaled so that the largest stays below 2^kAffineOffsetBits.
  int64_t widest = 0;
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) widest = std::max<int64_t>(widest, std::llabs(fit.reference[i][c] - centre[c]));
  int shift = 0;
  while ((widest >> shift) >= (int64_t{1} << kAffineOffsetBits)) ++shift;
  int64_t offset[kAffineMaxNeighbours][3];
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) offset[i][c] = shifted(fit.reference[i][c] - centre[c], shift);
  for (int c = 0; c < 3; ++c)
    target_[c] = std::clamp<int64_t>(shifted(int64_t(reference_v[c]) - centre[c], shift), -kAffineTargetClip, kAffineTargetClip);
  // Normal equations of the fit: gram = sum of offset offset^T (+ ridge), cross = sum of the
  // motion deviations times offset^T.
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < 3; ++r) {
      const int64_t deviation = std::clamp<int64_t>(fit.motion[i][r] - mean[r], -kAffineMotionClip, kAffineMotionClip);
      for (int j = 0; j < 3; ++j) {
        gram_[r][j] += offset[i][r] * offset[i][j];
        cross_[r][j] += deviation * offset[i][j];
      }
    }
}

void AffineSystem::correction(int ridge, int64_t correction[3]) const {
  std::fill(correction, correction + 3, 0);
  if (n_ < 2) return;
  int64_t g[3][3];
  std::copy(&gram_[0][0], &gram_[0][0] + 9, &g[0][0]);
  const int64_t mu = std::max<int64_t>(1, (g[0][0] + g[1][1] + g[2][2]) * kAffineRidge[ridge] / (16 * int64_t(n_)));
  for (int j = 0; j < 3; ++j) g[j][j] += mu;
  // gram^-1 target by the cofactors of the symmetric gram.
  const int64_t cof[3][3] = {
      {g[1][1] * g[2][2] - g[1][2] * g[2][1], g[0][2] * g[2][1] - g[0][1] * g[2][2], g[0][1] * g[1][2] - g[0][2] * g[1][1]},
      {g[1][2] * g[2][0] - g[1][0] * g[2][2], g[0][0] * g[2][2] - g[0][2] * g[2][0], g[0][2] * g[1][0] - g[0][0] * g[1][2]},
      {g[1][0] * g[2][1] - g[1][1] * g[2][0], g[0][1] * g[2][0] - g[0][0] * g[2][1], g[0][0] * g[1][1] - g[0][1] * g[1][0]}};
  const int64_t det = g[0][0] * cof[0][0] + g[0][1] * cof[1][0] + g[0][2] * cof[2][0];
  int64_t solved[3];
  for (int j = 0; j < 3; ++j) {
    const int64_t t = cof[j][0] * target_[0] + cof[j][1] * target_[1] + cof[j][2] * target_[2];
    solved[j] = rounded_mean(t * (int64_t{1} << kAffineFractionBits), det);
  }
  for (int c = 0; c < 3; ++c)
    correction[c] = rounded_mean(cross_[c][0] * solved[0] + cross_[c][1] * solved[1] + cross_[c][2] * solved[2],
                                 int64_t{1} << kAffineFractionBits);
}

void affine_fit_correction(int ridge, const FitNeighbours& fit, const int32_t* reference_v, const int64_t mean[3],
                           int64_t correction[3]) {
  AffineSystem(fit, reference_v, mean).correction(ridge, correction);
}

}  // namespace d3dmc::enc
