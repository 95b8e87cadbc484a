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

namespace {

// The centre of the neighbours' positions, the shift that keeps their offsets below
// 2^kAffineOffsetBits, and the vertex's own offset, clipped (8.4.7.1).
int offsets_of(const FitNeighbours& fit, const int32_t* reference_v, int64_t offset[kAffineMaxNeighbours][3],
               int64_t target[3]) {
  const int n = fit.count;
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
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) offset[i][c] = shifted(fit.reference[i][c] - centre[c], shift);
  for (int c = 0; c < 3; ++c)
    target[c] = std::clamp<int64_t>(shifted(int64_t(reference_v[c]) - centre[c], shift), -kAffineTargetClip, kAffineTargetClip);
  return shift;
}

}  // namespace

AffineSystem::AffineSystem(const FitNeighbours& fit, const int32_t* reference_v, const int64_t mean[3]) : n_(fit.count) {
  const int n = n_;
  if (n < 2) return;
  int64_t offset[kAffineMaxNeighbours][3];
  offsets_of(fit, reference_v, offset, target_);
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

void AffineSystem::solve(const int64_t gram[3][3], int n, const int64_t target[3], int ridge, int64_t solved[3]) {
  int64_t g[3][3];
  std::copy(&gram[0][0], &gram[0][0] + 9, &g[0][0]);
  const int64_t mu = std::max<int64_t>(1, (g[0][0] + g[1][1] + g[2][2]) * kAffineRidge[ridge] / (16 * int64_t(n)));
  for (int j = 0; j < 3; ++j) g[j][j] += mu;
  // gram^-1 target by the cofactors of the symmetric gram.
  const int64_t cof[3][3] = {
      {g[1][1] * g[2][2] - g[1][2] * g[2][1], g[0][2] * g[2][1] - g[0][1] * g[2][2], g[0][1] * g[1][2] - g[0][2] * g[1][1]},
      {g[1][2] * g[2][0] - g[1][0] * g[2][2], g[0][0] * g[2][2] - g[0][2] * g[2][0], g[0][2] * g[1][0] - g[0][0] * g[1][2]},
      {g[1][0] * g[2][1] - g[1][1] * g[2][0], g[0][1] * g[2][0] - g[0][0] * g[2][1], g[0][0] * g[1][1] - g[0][1] * g[1][0]}};
  const int64_t det = g[0][0] * cof[0][0] + g[0][1] * cof[1][0] + g[0][2] * cof[2][0];
  for (int j = 0; j < 3; ++j) {
    const int64_t t = cof[j][0] * target[0] + cof[j][1] * target[1] + cof[j][2] * target[2];
    solved[j] = rounded_mean(t * (int64_t{1} << kAffineFractionBits), det);
  }
}

void AffineSystem::correction(int ridge, int64_t correction[3]) const {
  std::fill(correction, correction + 3, 0);
  if (n_ < 2) return;
  int64_t solved[3];
  solve(gram_, n_, target_, ridge, solved);
  for (int c = 0; c < 3; ++c)
    correction[c] = rounded_mean(cross_[c][0] * solved[0] + cross_[c][1] * solved[1] + cross_[c][2] * solved[2],
                                 int64_t{1} << kAffineFractionBits);
}

void AffineGeometry::set(const FitNeighbours& fit, const uint32_t* indices, const int32_t* reference_v, unsigned ridges) {
  count = fit.count;
  std::copy(indices, indices + count, neighbour);
  if (count < 2) return;
  int64_t offsets[kAffineMaxNeighbours][3], target[3], gram[3][3] = {};
  offsets_of(fit, reference_v, offsets, target);
  for (int i = 0; i < count; ++i)
    for (int r = 0; r < 3; ++r) {
      offset[i][r] = int32_t(offsets[i][r]);
      for (int j = 0; j < 3; ++j) gram[r][j] += offsets[i][r] * offsets[i][j];
    }
  for (int ridge = 1; ridge < 4; ++ridge)
    if (ridges & (1u << ridge)) AffineSystem::solve(gram, count, target, ridge, solved[ridge - 1]);
}

void AffineGeometry::cross(const int64_t (*motion)[3], const int64_t mean[3], int64_t out[3][3]) const {
  std::fill(&out[0][0], &out[0][0] + 9, 0);
  if (count < 2) return;
  for (int i = 0; i < count; ++i)
    for (int r = 0; r < 3; ++r) {
      const int64_t deviation = std::clamp<int64_t>(motion[i][r] - mean[r], -kAffineMotionClip, kAffineMotionClip);
      for (int j = 0; j < 3; ++j) out[r][j] += deviation * offset[i][j];
    }
}

void AffineGeometry::correction(int ridge, const int64_t cross[3][3], int64_t out[3]) const {
  std::fill(out, out + 3, 0);
  if (count < 2) return;
  const int64_t* s = solved[ridge - 1];
  for (int c = 0; c < 3; ++c)
    out[c] = rounded_mean(cross[c][0] * s[0] + cross[c][1] * s[1] + cross[c][2] * s[2], int64_t{1} << kAffineFractionBits);
}

void affine_fit_correction(int ridge, const FitNeighbours& fit, const int32_t* reference_v, const int64_t mean[3],
                           int64_t correction[3]) {
  AffineSystem(fit, reference_v, mean).correction(ridge, correction);
}

}  // namespace d3dmc::enc
