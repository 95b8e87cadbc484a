// 8.4.7.1 Affine prediction (version 1.4): the correction that the affine fit of a predicted
// vertex's known neighbours adds to the rounded mean of their motion.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "syntax.h"

namespace d3dmc::dec {

// The known neighbours of one predicted vertex, as 8.4.7.1 takes them: at most
// kAffineMaxNeighbours, in increasing vertex index. Positions are below 2^24, so both fit 32
// bits. The ninth row is scratch: a neighbour is written there before it is known whether it
// counts, so that gathering them needs no branch.
struct AffineNeighbours {
  int count = 0;
  int32_t reference[9][3];  // the fit's geometry: RefPos[ u ], or KeyPos[ u ] (version 1.7)
  int32_t motion[9][4];     // Position[ u ] - RefPos[ u ], and a fourth lane the gather fills (unused)
  uint32_t index[9];        // u, as the caller numbers vertices
};

// The fit in three parts. Its shape (AffineShape): Centre, s, the scaled offsets A[ u ] of K and
// v's Target, which depend on the geometry and K only; for a ridge, Y = 2^FractionBits M^-1
// Target (M from A and the ridge); and the weights W[ u ] = A[ u ] . Y. The correction is linear
// in the deviations Dev[ u ]: Z[ c ] = sum over j of C[ c ][ j ] Y[ j ] = sum over u of K of
// W[ u ] Dev[ u ][ c ], the same integers summed in another order. Abs( A ) <= 63 and
// Abs( Target ) <= 127 fit 8 bits, Abs( Y ) < 2^28 fits 32, Abs( W ) < 2^36 (the bounds below
// Table 8-2).
struct AffineShape {
  uint8_t count = 0;  // k; below 2 no correction
  int8_t a[kAffineMaxNeighbours][3];
  int8_t target[3];
};

// The shape of the fit over the first neighbours.count rows of neighbours (their positions in the
// fit's geometry) for v at reference_v in that geometry. Positions are below 2^24.
void affine_shape(const AffineNeighbours& neighbours, const int64_t reference_v[3], AffineShape* shape);

// Y for ridge = affine_prediction_ridge 1..3 (zeros when the shape has fewer than 2 rows).
void affine_solve(int ridge, const AffineShape& shape, int32_t y[3]);

// The weights of the shape's rows for Y, and their number: the shape's k, or 0 below 2 rows (no
// correction).
inline int affine_weights(const AffineShape& shape, const int32_t y[3], int64_t w[kAffineMaxNeighbours]) {
  if (shape.count < 2) return 0;
  for (int i = 0; i < shape.count; ++i)
    w[i] = int64_t(shape.a[i][0]) * y[0] + int64_t(shape.a[i][1]) * y[1] + int64_t(shape.a[i][2]) * y[2];
  return shape.count;
}

// Correction[ c ] from Z[ c ]: the division by 2^FractionBits of a non-negative value is a shift.
inline void affine_round(const int64_t z[3], int64_t correction[3]) {
  for (int c = 0; c < 3; ++c) {
    const int64_t q = ((z[c] < 0 ? -z[c] : z[c]) + (int64_t{1} << (kAffineFractionBits - 1))) >> kAffineFractionBits;
    correction[c] = z[c] < 0 ? -q : q;
  }
}

// Correction from the count weights w, the neighbours' motion (the rows of neighbours.motion, in
// the shape's order) and mean, the rounded mean motion of 8.4.7 (over every known neighbour).
inline void apply_affine_fit(int count, const int64_t w[], const AffineNeighbours& neighbours, const int64_t mean[3],
                             int64_t correction[3]) {
  int64_t z[3] = {0, 0, 0};
  for (int i = 0; i < count; ++i)
    for (int c = 0; c < 3; ++c) {
      // Each term W[ u ] Dev[ u ][ c ] below 2^56, the sum below 2^59.
      const int64_t d = neighbours.motion[i][c] - mean[c];
      z[c] += w[i] * (d < -kAffineMotionClip ? -kAffineMotionClip : d > kAffineMotionClip ? kAffineMotionClip : d);
    }
  affine_round(z, correction);
}

// The same where the motions and mean are below 2^19 in magnitude, so that no deviation reaches
// MotionClip and none is clipped: Z[ c ] is the sum of W[ u ] Motion[ u ][ c ] less mean[ c ]
// times the sum of W[ u ], the same integer, and its first part does not wait for the mean. Each
// part stays below 2^58.
inline void apply_affine_fit_unclipped(int count, const int64_t w[], const AffineNeighbours& neighbours,
                                       const int64_t mean[3], int64_t correction[3]) {
  int64_t z[3] = {0, 0, 0}, weight_sum = 0;
  for (int i = 0; i < count; ++i) {
    weight_sum += w[i];
    for (int c = 0; c < 3; ++c) z[c] += w[i] * neighbours.motion[i][c];
  }
  for (int c = 0; c < 3; ++c) z[c] -= mean[c] * weight_sum;
  affine_round(z, correction);
}

// AffineCorrection( ) of 8.4.7.1: the shape, Y, the weights, then the correction.
void affine_correction(int ridge, const AffineNeighbours& neighbours, const int64_t reference_v[3],
                       const int64_t mean[3], int64_t correction[3]);

// Version 1.7, affine_key_geometry_flag equal to 1: the fit's geometry is the I-mesh's (KeyPos),
// the same for every P-mesh of the GOM, so that a vertex's weights change only when the set K of
// its known neighbours or the ridge does. The decoder keeps, per vertex, the weights for the last
// two K and ridge it met (a vertex's K often goes back to the one before), and computes them
// again only when both differ.
struct KeptAffineFit {
  uint64_t known = ~uint64_t{0};  // K (bit j: the j-th neighbour is in it); ~0: nothing kept
  int64_t w[kAffineMaxNeighbours];
  uint8_t count = 0;  // rows of w; 0 below 2 neighbours (no correction)
  uint8_t ridge = 0;  // the ridge they are for
};

struct AffineKeyGeometry {
  // By rank i in PredictionOrder: KeyPos, the last fit kept and the one before it.
  std::vector<std::array<int32_t, 3>> key;
  std::vector<KeptAffineFit> kept;
  std::vector<KeptAffineFit> earlier;
};

struct PredictionTopology;

// At an I-mesh: KeyPos from its decoded positions (output order), nothing kept.
void set_affine_key_geometry(const PredictionTopology& topology, const std::vector<std::array<int32_t, 3>>& positions,
                             AffineKeyGeometry* key);

}  // namespace d3dmc::dec
