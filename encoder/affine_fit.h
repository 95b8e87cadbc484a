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
  // gram^-1 target with gram's diagonal raised by the ridge (8.4.7.1), for n neighbours.
  static void solve(const int64_t gram[3][3], int n, const int64_t target[3], int ridge, int64_t solved[3]);

  // reference_v: the vertex's reference position; mean: the rounded mean motion of 8.4.7.
  AffineSystem(const FitNeighbours& neighbours, const int32_t* reference_v, const int64_t mean[3]);
  // ridge: affine_prediction_ridge 1..3. Writes the three components of the correction.
  void correction(int ridge, int64_t out[3]) const;

 private:
  int n_;  // neighbours fitted; below 2 no correction
  int64_t target_[3] = {0, 0, 0};
  int64_t gram_[3][3] = {}, cross_[3][3] = {};
};

// The part of a vertex's fit that the neighbours' positions alone decide (which neighbours are
// known, where they lie, the vertex's own position): their scaled offsets and, for each ridge,
// gram^-1 target. Where only the motion changes (the candidates of one P-mesh, the references
// of its temporal weights with the key geometry) it is set up once, and each correction is
// then one product with the motion deviations: what AffineSystem gives, to the bit.
struct AffineGeometry {
  int count = 0;                              // neighbours fitted; below 2 no correction
  uint32_t neighbour[kAffineMaxNeighbours];   // the fitted neighbours' vertex indices, in order
  int32_t offset[kAffineMaxNeighbours][3];    // their offsets, scaled below 2^kAffineOffsetBits
  int64_t solved[3][3];                       // gram^-1 target at ridge 1 + r, for the ridges asked for

  // neighbours: the FitNeighbours whose reference positions are fitted (motion unused), with
  // their vertex indices; ridges: bit r set for affine_prediction_ridge r (1..3) to be solved.
  void set(const FitNeighbours& neighbours, const uint32_t* indices, const int32_t* reference_v, unsigned ridges);
  // The motion part of the normal equations: motion[ i ], neighbour i's motion (decoded position
  // minus reference position); mean, the rounded mean motion of 8.4.7. Zero below 2 neighbours.
  void cross(const int64_t (*motion)[3], const int64_t mean[3], int64_t out[3][3]) const;
  // The correction at ridge 1..3 (one of those set up) from cross's normal equations.
  void correction(int ridge, const int64_t cross[3][3], int64_t out[3]) const;
};

// The same for one ridge.
void affine_fit_correction(int ridge, const FitNeighbours& neighbours, const int32_t* reference_v,
                           const int64_t mean[3], int64_t correction[3]);

}  // namespace d3dmc::enc
