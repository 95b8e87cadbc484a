// Spatial prediction in the encoder (clause 8.4.7 mirrored): the motion of each vertex of a
// predicted cell is the rounded mean of the decoded motion of its already decoded neighbours
// plus a coded residual.
#pragma once

#include <cstdint>
#include <array>
#include <vector>

#include "affine_fit.h"
#include "neighbourhood.h"
#include "octree_plan.h"
#include "rate_model.h"

namespace d3dmc::enc {

// 8.4.7: Sign( sum ) * ( ( Abs( sum ) + ( n >> 1 ) ) / n ), 0 without neighbours.
inline int64_t rounded_mean(int64_t sum, int64_t n) {
  if (n == 0) return 0;
  const int64_t magnitude = ((sum < 0 ? -sum : sum) + (n >> 1)) / n;
  return sum < 0 ? -magnitude : magnitude;
}

// The RD search's estimate of each vertex's residual: its motion minus the rounded mean of the
// motion of its neighbours earlier in the prediction order (those a decoder always has).
std::vector<Motion> open_loop_residuals(const Neighbourhood& neighbourhood, const std::vector<Motion>& motion);

// The same with affine prediction (8.4.7.1, version 1.4) at affine_prediction_ridge ridge (0: none),
// the fit taken over those neighbours' motion and their positions in `reference`, the fit's
// geometry (the reference mesh, or with the key geometry of version 1.7 the GOM's I-mesh).
std::vector<Motion> open_loop_residuals(const Neighbourhood& neighbourhood, const std::vector<LatticePoint>& reference,
                                        const std::vector<Motion>& motion, int ridge);

// The same at every ridge 0 .. ridges - 1 at once, the neighbour sums and the fit's normal
// equations shared: element r is open_loop_residuals( neighbourhood, reference, motion, r ).
std::vector<std::vector<Motion>> open_loop_residuals_by_ridge(const Neighbourhood& neighbourhood,
                                                              const std::vector<LatticePoint>& reference,
                                                              const std::vector<Motion>& motion, int ridges);

// The geometric part of each vertex's affine fit (AffineGeometry), by vertex, for the ridges
// whose bits are set in `ridges` (bit r for ridge r).
using AffineFits = std::vector<AffineGeometry>;

// For the open-loop residuals: each vertex's neighbours earlier in the prediction order, their
// positions in `geometry` (the fit's geometry).
AffineFits open_loop_fits(const Neighbourhood& neighbourhood, const std::vector<LatticePoint>& geometry, unsigned ridges);

// open_loop_fits kept from one call to the next, set up again only where the neighbourhood, the
// geometry or the ridges differ from those it holds: with the key geometry, those of every P-mesh
// of a GOM are the same (its I-mesh's neighbourhood and positions).
class OpenLoopFitCache {
 public:
  const AffineFits& fits(const Neighbourhood& neighbourhood, const std::vector<LatticePoint>& geometry, unsigned ridges);

 private:
  bool held_ = false;
  std::vector<uint32_t> first_, neighbours_, rank_;
  std::vector<LatticePoint> geometry_;
  unsigned ridges_ = 0;
  AffineFits fits_;
};

// For code_predicted_vertices with these marks: each marked vertex's neighbours known when it is
// coded (those of no predicted cell, and the marked ones before it in the prediction order).
AffineFits predicted_fits(const Neighbourhood& neighbourhood, const std::vector<uint8_t>& predicted,
                          const std::vector<LatticePoint>& geometry, unsigned ridges);

// open_loop_residuals and open_loop_residuals_by_ridge from fits set up by open_loop_fits on
// the fit's geometry (every ridge asked for among those set up).
std::vector<Motion> open_loop_residuals(const Neighbourhood& neighbourhood, const AffineFits& fits,
                                        const std::vector<Motion>& motion, int ridge);
std::vector<std::vector<Motion>> open_loop_residuals_by_ridge(const Neighbourhood& neighbourhood, const AffineFits& fits,
                                                              const std::vector<Motion>& motion, int ridges);

// The open-loop residuals with residual prediction (8.4.7, version 1.3): each minus weight / 4 of
// the rounded mean of the residuals of its neighbours earlier in the prediction order.
std::vector<Motion> weighted_residuals(const Neighbourhood& neighbourhood, const std::vector<Motion>& residuals, int weight);

struct PredictedVertices {
  std::vector<uint32_t> vertices;  // in prediction order
  std::vector<Values> residuals;   // mv_residual, as coded
  // With residual contexts (version 1.3): the context class of each component (9.3.2).
  std::vector<std::array<uint8_t, 3>> classes;
  double cost = 0;  // their summed distortion + lambda * rate, as estimated
};

// Codes the vertices marked in predicted, in prediction order, against recon, which holds the
// decoder's reconstruction of every other vertex and receives theirs. Each residual is the
// rounded quantization or one step nearer zero per component, whichever has the least
// distortion + lambda * rate (rates: at the states the mesh starts with). snap: the P-mesh's
// mesh lattice (8.4.8), or null; then the rounded value is the one whose snapped position lands
// nearest (snapped_value). class_rates: with residual contexts, the rates of each context class
// (9.3.2), which then replace rates and give PredictedVertices::classes. residual_weight:
// residual_prediction_weight (8.4.7). affine_ridge: affine_prediction_ridge (8.4.7.1);
// key_positions: the I-mesh's positions the fit takes its offsets from (version 1.7), or null for
// the reference's. fits: where given, predicted_fits of these marks on the fit's geometry, for
// affine_ridge among its ridges; the same coding, the geometric part of each fit not redone.
PredictedVertices code_predicted_vertices(const Neighbourhood& neighbourhood, const std::vector<uint8_t>& predicted,
                                          const std::vector<LatticePoint>& reference,
                                          const std::vector<Motion>& motion, const Quantizer& quantizer,
                                          const ValueRates& rates, double lambda, bool squared_error,
                                          int position_bits,
                                          std::vector<LatticePoint>* recon, const MeshLattice* snap = nullptr,
                                          const std::vector<ValueRates>* class_rates = nullptr,
                                          int residual_weight = 0, int affine_ridge = 0,
                                          const std::vector<LatticePoint>* key_positions = nullptr,
                                          const AffineFits* fits = nullptr);

}  // namespace d3dmc::enc
