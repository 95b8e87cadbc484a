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
  int32_t motion[9][3];     // Position[ u ] - RefPos[ u ]
  uint32_t index[9];        // u, as the caller numbers vertices
};

// The correction is linear in the neighbours' deviations Dev[ u ]: with W[ u ] = A[ u ] . Y,
// Z[ c ] = sum over j of C[ c ][ j ] Y[ j ] = sum over u of K of W[ u ] Dev[ u ][ c ], the same
// integers summed in another order. The weights depend on the geometry, K and the ridge only.
struct AffineWeights {
  int count = 0;  // k; below 2 the weights are 0 (no correction)
  int64_t weight[kAffineMaxNeighbours];  // W[ u ] for the rows of K, |W| < 2^36
};

// The weights of AffineCorrection( ) of 8.4.7.1 for ridge = affine_prediction_ridge 1..3, from
// the geometry of the first neighbours.count rows of neighbours and reference_v, v's own position
// in that geometry. Every intermediate value fits in 64-bit signed arithmetic for positions below
// 2^24.
void affine_weights(int ridge, const AffineNeighbours& neighbours, const int64_t reference_v[3], AffineWeights* out);

// The correction from the weights and the neighbours' motion (the rows of neighbours.motion) and
// mean, the rounded mean motion of 8.4.7 (over every known neighbour): the three components of
// Correction go to correction.
inline void apply_affine_weights(const AffineWeights& w, const AffineNeighbours& neighbours, const int64_t mean[3],
                                 int64_t correction[3]) {
  for (int c = 0; c < 3; ++c) {
    // Z[ c ] = sum of W[ u ] Dev[ u ][ c ]: each term below 2^56, the sum below 2^59.
    int64_t z = 0;
    for (int i = 0; i < w.count; ++i) {
      const int64_t d = neighbours.motion[i][c] - mean[c];
      z += w.weight[i] * (d < -kAffineMotionClip ? -kAffineMotionClip : d > kAffineMotionClip ? kAffineMotionClip : d);
    }
    // The division by 2^FractionBits of a non-negative value is a shift.
    const int64_t q = ((z < 0 ? -z : z) + (int64_t{1} << (kAffineFractionBits - 1))) >> kAffineFractionBits;
    correction[c] = z < 0 ? -q : q;
  }
}

// AffineCorrection( ) of 8.4.7.1: the weights, then their correction.
void affine_correction(int ridge, const AffineNeighbours& neighbours, const int64_t reference_v[3],
                       const int64_t mean[3], int64_t correction[3]);

// Version 1.7, affine_key_geometry_flag equal to 1: the fit's geometry is the I-mesh's (KeyPos),
// the same for every P-mesh of the GOM, so that a vertex's weights change only when the set K of
// its known neighbours or the ridge does. The decoder keeps, per vertex, the weights of each ridge
// for the last K it met, and computes them again only when K differs or the ridge is new.
struct AffineKeyGeometry {
  // By rank i in PredictionOrder: KeyPos; the K of the weights kept (bit j: the j-th neighbour is
  // in K; ~0: none kept); which ridges' weights are kept for it (bit r - 1 for ridge r), and
  // those weights, ridge r's at weights[ 3 i + r - 1 ].
  std::vector<std::array<int32_t, 3>> key;
  std::vector<uint64_t> known;
  std::vector<uint8_t> ridges;
  std::vector<AffineWeights> weights;
};

struct PredictionTopology;

// At an I-mesh: KeyPos from its decoded positions (output order), nothing kept.
void set_affine_key_geometry(const PredictionTopology& topology, const std::vector<std::array<int32_t, 3>>& positions,
                             AffineKeyGeometry* key);

}  // namespace d3dmc::dec
