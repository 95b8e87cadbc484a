// 8.4.7.1 Affine prediction (version 1.4): the correction that the affine fit of a predicted
// vertex's known neighbours adds to the rounded mean of their motion.
#pragma once

#include <cstdint>

namespace d3dmc::dec {

// The known neighbours of one predicted vertex, as 8.4.7.1 takes them: at most
// kAffineMaxNeighbours, in increasing vertex index. Positions are below 2^24, so both fit 32
// bits. The ninth row is scratch: a neighbour is written there before it is known whether it
// counts, so that gathering them needs no branch.
struct AffineNeighbours {
  int count = 0;
  int32_t reference[9][3];  // RefPos[ u ]
  int32_t motion[9][3];     // Position[ u ] - RefPos[ u ]
};

// AffineCorrection( ) of 8.4.7.1 for ridge = affine_prediction_ridge 1..3: reference_v is
// RefPos[ v ] and mean the rounded mean motion of 8.4.7 (over every known neighbour); the three
// components of the correction go to correction. Every intermediate value fits in 64-bit
// signed arithmetic for positions below 2^24.
void affine_correction(int ridge, const AffineNeighbours& neighbours, const int64_t reference_v[3],
                       const int64_t mean[3], int64_t correction[3]);

}  // namespace d3dmc::dec
