#include "affine_prediction.h"

#include <algorithm>

#include "coverage.h"
#include "prediction_topology.h"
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

// Floor( a / d ) for 0 <= a < 2^62 + 2^50 and 1 <= d < 2^51 (the bounds below Table 8-2), where
// d's reciprocal is at hand: the floating-point product only guesses the quotient, and the
// remainder, in integers, corrects the guess until 0 <= a - q d < d, which only Floor( a / d )
// satisfies. The quotients of Y are below 2^28 (8.4.7.1), where the guess is off by at most 1, so
// that q d stays within d of a and below 2^63, and the loops make the result exact whatever the
// guess's rounding.
int64_t divide(int64_t a, int64_t d, double reciprocal) {
  int64_t q = int64_t(double(a) * reciprocal);
  if (q < 0) q = 0;
  if (q > a) q = a;
  int64_t r = a - q * d;
  while (r < 0) {
    --q;
    r += d;
  }
  while (r >= d) {
    ++q;
    r -= d;
  }
  return q;
}

}  // namespace

void affine_shape(const AffineNeighbours& k, const int64_t reference_v[3], AffineShape* out) {
  const int n = k.count;
  out->count = uint8_t(n);
  if (n < 2) return;
  // The centre of the neighbours' positions and their offsets from it. From here to M every
  // value fits 32 bits (the bounds below Table 8-2).
  int32_t centre[3];
  for (int c = 0; c < 3; ++c) {
    int64_t sum = 0;
    for (int i = 0; i < n; ++i) sum += k.reference[i][c];
    centre[c] = int32_t(signed_quotient(sum, n >> 1, n));
  }
  int32_t largest = 0;
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const int32_t r = k.reference[i][c] - centre[c];
      largest = std::max(largest, r < 0 ? -r : r);
    }
  int s = 0;
  while ((largest >> s) >= (1 << kAffineOffsetBits)) ++s;
  if (s > 0) D3DMC_COVER("affine_prediction:offsets_scaled");
  for (int c = 0; c < 3; ++c) {
    const int64_t t = clip3(-kAffineTargetClip, kAffineTargetClip, signed_shift(reference_v[c] - centre[c], s));
    if (magnitude(t) == kAffineTargetClip) D3DMC_COVER("affine_prediction:target_clipped");
    out->target[c] = int8_t(t);
  }
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const int32_t r = k.reference[i][c] - centre[c];
      const int32_t q = (r < 0 ? -r : r) >> s;
      out->a[i][c] = int8_t(r < 0 ? -q : q);
    }
}

void affine_solve(int ridge, const AffineShape& shape, int32_t y[3]) {
  const int n = shape.count;
  y[0] = y[1] = y[2] = 0;
  if (n < 2) return;
  // M = sum of a a^T plus the ridge on its diagonal (symmetric: its upper triangle, mirrored).
  int32_t m6[6] = {};
  for (int i = 0; i < n; ++i) {
    const int32_t a0 = shape.a[i][0], a1 = shape.a[i][1], a2 = shape.a[i][2];
    m6[0] += a0 * a0;
    m6[1] += a0 * a1;
    m6[2] += a0 * a2;
    m6[3] += a1 * a1;
    m6[4] += a1 * a2;
    m6[5] += a2 * a2;
  }
  int64_t m[3][3] = {{m6[0], m6[1], m6[2]}, {m6[1], m6[3], m6[4]}, {m6[2], m6[4], m6[5]}};
  const int64_t trace = m[0][0] + m[1][1] + m[2][2];
  // Floor( x / ( 16 k ) ) = Floor( Floor( x / 16 ) / k ), with x below 2^21 (Abs( A ) <= 63).
  int64_t mu = quotient((trace * kAffineRidge[ridge]) >> 4, n);
  if (mu < 1) mu = 1;
  for (int j = 0; j < 3; ++j) m[j][j] += mu;
  // Y = 2^20 M^-1 target, by the adjugate; Det > 0 as M is positive definite.
  const int64_t adj[3][3] = {
      {m[1][1] * m[2][2] - m[1][2] * m[2][1], m[0][2] * m[2][1] - m[0][1] * m[2][2], m[0][1] * m[1][2] - m[0][2] * m[1][1]},
      {m[1][2] * m[2][0] - m[1][0] * m[2][2], m[0][0] * m[2][2] - m[0][2] * m[2][0], m[0][2] * m[1][0] - m[0][0] * m[1][2]},
      {m[1][0] * m[2][1] - m[1][1] * m[2][0], m[0][1] * m[2][0] - m[0][0] * m[2][1], m[0][0] * m[1][1] - m[0][1] * m[1][0]}};
  const int64_t det = m[0][0] * adj[0][0] + m[0][1] * adj[1][0] + m[0][2] * adj[2][0];
  const double reciprocal = 1.0 / double(det);
  for (int j = 0; j < 3; ++j) {
    const int64_t t = adj[j][0] * shape.target[0] + adj[j][1] * shape.target[1] + adj[j][2] * shape.target[2];
    const int64_t q = divide(magnitude(t) * (int64_t{1} << kAffineFractionBits) + (det >> 1), det, reciprocal);
    y[j] = int32_t(t < 0 ? -q : q);
  }
}

void set_affine_key_geometry(const PredictionTopology& topology, const std::vector<std::array<int32_t, 3>>& positions,
                             AffineKeyGeometry* key) {
  key->key.resize(positions.size());
  for (size_t i = 0; i < topology.order.size(); ++i) key->key[i] = positions[topology.order[i]];
  key->kept.assign(positions.size(), KeptAffineFit{});
  key->earlier.assign(positions.size(), KeptAffineFit{});
}

void affine_correction(int ridge, const AffineNeighbours& k, const int64_t reference_v[3], const int64_t mean[3],
                       int64_t correction[3]) {
  AffineShape shape;
  affine_shape(k, reference_v, &shape);
  int32_t y[3];
  affine_solve(ridge, shape, y);
  int64_t w[kAffineMaxNeighbours];
  apply_affine_fit(affine_weights(shape, y, w), w, k, mean, correction);
}

}  // namespace d3dmc::dec
