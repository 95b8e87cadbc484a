// 8.4.7.1 Affine prediction (version 1.4): the correction that the affine fit of a predicted
// vertex's known neighbours adds to the rounded mean of their motion.
#pragma once

#include <cstdint>

namespace d3dmc::dec {

// The known neighbours of one predicted vertex, as 8.4.7.1 takes them: at most
// kAffineMaxNeighbours, in increasing vertex index.
struct AffineNeighbours {
  int count = 0;
  int64_t reference[8][3];  // RefPos[ u ]
  int64_t motion[8][3];     // Position[ u ] - RefPos[ u ]
};

// AffineCorrection( ) of 8.4.7.1 for ridge = affine_prediction_ridge 1..3: reference_v is
// RefPos[ v ] and mean the rounded mean motion of 8.4.7 (over every known neighbour); the three
// components of the correction go to correction. Every intermediate value fits in 64-bit
// signed arithmetic for positions below 2^24.
void affine_correction(int ridge, const AffineNeighbours& neighbours, const int64_t reference_v[3],
                       const int64_t mean[3], int64_t correction[3]);

}  // namespace d3dmc::dec
