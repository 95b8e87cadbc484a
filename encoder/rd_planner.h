// The RD-optimized octree search (the paper's section 2.2): bottom-up over every cell the
// normative octree allows, each cell's best of all-zero, direct, mean replacement, trilinear
// interpolation and the best combination of its children, by J = D + lambda R, for every
// motion vector quantization in a range.
#pragma once

#include <vector>

#include "contexts.h"
#include "neighbourhood.h"
#include "octree_plan.h"
#include "rate_model.h"

namespace d3dmc::enc {

enum class RdModes {
  direct_only,        // one direct (or all-zero) cell: AFX-IC, with the quantization chosen by J
  trilinear_only,     // RDO with trilinear interpolation only (and all-zero cells)
  trilinear_direct,   // RDO with trilinear interpolation and direct coding
  all,                // the full RDO: direct, mean replacement and trilinear interpolation
};

struct RdParams {
  RdModes modes = RdModes::all;
  double lambda = 1;   // lattice units of distance per bit
  int min_quant_bits = kMinQuantBits;
  int max_quant_bits = kMaxQuantBits;
  int threads = 1;     // the result does not depend on it
  bool squared_error = false;  // D sums squared errors (lambda in lattice units squared per bit)
  // The weight w of D when the quantizations tried are compared, w D + lambda R: above 1, the
  // error a mesh leaves in the reference of the next ones counts more than once (the cells'
  // modes are chosen with w = 1 whatever it is).
  double quant_distortion_weight = 1;
  bool uniform_step = false;   // the quantizers tried have one step for the three components
  int depth_reduction = 0;     // cells split no deeper than RootLog2 less this (a test stream's)
  // Spatial prediction enabled: each vertex's estimated residual (open_loop_residuals), and
  // predicted cells are considered (with RdModes::all).
  const std::vector<Motion>* predicted_residuals = nullptr;
  // Residual contexts (version 1.3): the GOM's neighbourhood, from which the residuals' context
  // classes are estimated (every neighbour earlier in the prediction order counted as predicted).
  const Neighbourhood* residual_classes = nullptr;
  // The one quantizer to use (mv_quant_bits of fixed_quant_bits), instead of the search over
  // quantizations; and the mesh lattice the decoder snaps to (8.4.8), which the distortion of
  // direct and predicted coding then sees.
  const Quantizer* fixed_quantizer = nullptr;
  int fixed_quant_bits = 0;
  const MeshLattice* snap = nullptr;
  // When set, the plan also reports what the search would choose at each of these lambdas
  // (same units as lambda): RdPlan::grid. The chosen plan does not depend on it.
  const std::vector<double>* lambda_grid = nullptr;
};

// The least-J plan at one lambda of RdParams::lambda_grid, over the quantizations tried: its
// estimated CABAC bits and its distortion D.
struct RdGridPoint {
  double bits = 0;
  double distortion = 0;
};

struct RdPlan {
  CellPlan plan;
  Quantizer quantizer;
  int mv_quant_bits = 0;
  int max_depth = 0;
  Binarization binarization;  // the one the rates were estimated with
  Binarization residual_binarization;  // likewise for mv_residual
  double cost = 0;            // J, lattice units
  double distortion = 0;      // D: the sum over vertices of the Euclidean error, lattice units
  std::vector<RdGridPoint> grid;  // by RdParams::lambda_grid, when asked for
};

// D is the sum over vertices of the Euclidean distance between the reconstructed and the
// current lattice positions (the mean vertex distance d_m times the vertex count). R is the
// CABAC rate estimated at the context states the mesh starts with (those the previous meshes
// left): for that estimate the search is exact.
RdPlan rd_plan(const std::vector<LatticePoint>& reference, const std::vector<Motion>& motion,
               const OctreeGeometry& geometry, const ContextTable& contexts, const RdParams& params);

}  // namespace d3dmc::enc
