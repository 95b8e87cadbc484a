// The encoder's mirror of clause 8.4.7.1 (version 1.4): the correction an affine fit of a
// predicted vertex's known neighbours adds to the rounded mean of their motion.
#pragma once

#include <cstdint>

#include "syntax.h"

namespace d3dmc::enc {

// Up to kAffineMaxNeighbours known neighbours, in increasing vertex index, as they are added.
struct FitNeighbours {
  int count = 0;
  int64_t reference[kAffineMaxNeighbours][3];  // reference position
  int64_t motion[kAffineMaxNeighbours][3];     // decoded position minus reference position
  void add(const int32_t* reference_point, const int64_t* decoded_motion) {
    if (count == kAffineMaxNeighbours) return;
    for (int c = 0; c < 3; ++c) {
      reference[count][c] = reference_point[c];
      motion[count][c] = decoded_motion[c];
    }
    ++count;
  }
};

// The normal equations of one vertex's fit, which do not depend on the ridge: set up once,
// they give the correction at every ridge (the encoder weighs all of them).
class AffineSystem {
 public:
  // reference_v: the vertex's reference position; mean: the rounded mean motion of 8.4.7.
  AffineSystem(const FitNeighbours& neighbours, const int32_t* reference_v, const int64_t mean[3]);
  // ridge: affine_prediction_ridge 1..3. Writes the three components of the correction.
  void correction(int ridge, int64_t out[3]) const;

 private:
  int n_;  // neighbours fitted; below 2 no correction
  int64_t target_[3] = {0, 0, 0};
  int64_t gram_[3][3] = {}, cross_[3][3] = {};
};

// The same for one ridge.
void affine_fit_correction(int ridge, const FitNeighbours& neighbours, const int32_t* reference_v,
                           const int64_t mean[3], int64_t correction[3]);

}  // namespace d3dmc::enc
