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

// The fit in two parts. Its shape (AffineShape): Centre, s, the scaled offsets A[ u ] of K and
// v's Target, which depend on the geometry and K only; and, for a ridge, Y = 2^FractionBits
// M^-1 Target (M from A and the ridge). The correction is linear in the deviations Dev[ u ]: with
// W[ u ] = A[ u ] . Y, Z[ c ] = sum over j of C[ c ][ j ] Y[ j ] = sum over u of K of
// W[ u ] Dev[ u ][ c ], the same integers summed in another order. Abs( A ) <= 63 and
// Abs( Target ) <= 127 fit 8 bits, Abs( Y ) < 2^28 fits 32 (the bounds below Table 8-2).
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

// Correction from the shape, Y, the neighbours' motion (the rows of neighbours.motion, in the
// shape's order) and mean, the rounded mean motion of 8.4.7 (over every known neighbour).
inline void apply_affine_fit(const AffineShape& shape, const int32_t y[3], const AffineNeighbours& neighbours,
                             const int64_t mean[3], int64_t correction[3]) {
  int64_t z[3] = {0, 0, 0};
  for (int i = 0; i < shape.count; ++i) {
    // W[ u ] below 2^36; each term W[ u ] Dev[ u ][ c ] below 2^56, the sum below 2^59.
    const int64_t w = int64_t(shape.a[i][0]) * y[0] + int64_t(shape.a[i][1]) * y[1] + int64_t(shape.a[i][2]) * y[2];
    for (int c = 0; c < 3; ++c) {
      const int64_t d = neighbours.motion[i][c] - mean[c];
      z[c] += w * (d < -kAffineMotionClip ? -kAffineMotionClip : d > kAffineMotionClip ? kAffineMotionClip : d);
    }
  }
  for (int c = 0; c < 3; ++c) {
    // The division by 2^FractionBits of a non-negative value is a shift.
    const int64_t q = ((z[c] < 0 ? -z[c] : z[c]) + (int64_t{1} << (kAffineFractionBits - 1))) >> kAffineFractionBits;
    correction[c] = z[c] < 0 ? -q : q;
  }
}

// AffineCorrection( ) of 8.4.7.1: the shape, Y, then the correction.
void affine_correction(int ridge, const AffineNeighbours& neighbours, const int64_t reference_v[3],
                       const int64_t mean[3], int64_t correction[3]);

// Version 1.7, affine_key_geometry_flag equal to 1: the fit's geometry is the I-mesh's (KeyPos),
// the same for every P-mesh of the GOM, so that a vertex's shape changes only when the set K of
// its known neighbours does, and its Y only when K or the ridge does. The decoder keeps, per
// vertex, the shape for the last K it met and the Y of each ridge met with it, and computes them
// again only when K differs or the ridge is new.
struct KeptAffineFit {
  AffineShape shape;
  uint8_t ridges = 0;  // bit r - 1: y[ r - 1 ] holds ridge r's Y
  int32_t y[3][3];
};

struct AffineKeyGeometry {
  // By rank i in PredictionOrder: KeyPos; the K of the fit kept (bit j: the j-th neighbour is in
  // K; ~0: none kept), and that fit.
  std::vector<std::array<int32_t, 3>> key;
  std::vector<uint64_t> known;
  std::vector<KeptAffineFit> kept;
};

struct PredictionTopology;

// At an I-mesh: KeyPos from its decoded positions (output order), nothing kept.
void set_affine_key_geometry(const PredictionTopology& topology, const std::vector<std::array<int32_t, 3>>& positions,
                             AffineKeyGeometry* key);

}  // namespace d3dmc::dec
