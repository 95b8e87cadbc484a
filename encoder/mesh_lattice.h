// The mesh lattice tool (version 1.2, clause 8.4.8 mirrored): many animation formats store each
// frame on a grid of its own (Quake's MD2 keeps every coordinate as a byte of a per-frame scale
// and offset). Where a P-mesh's input lies on such a grid, the encoder signals it and codes the
// motion with the grid's period as the step: the decoder snaps every position to the grid, so
// the frame is reproduced exactly at the cost of coding grid indices.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "canonical.h"
#include "lattice.h"
#include "mesh_io.h"
#include "octree_plan.h"

namespace d3dmc::enc {

// A mesh lattice in lattice units: per component, origin + Round( k * period / 256 ), k >= 0.
struct MeshLattice {
  int64_t origin[3] = {0, 0, 0};
  int64_t period[3] = {0, 0, 0};  // mesh_lattice_period: 1/256 lattice units
  int64_t lattice_max = 0;        // 2^position_bits - 1

  // 8.4.8 mirrored: the nearest mesh-lattice coordinate of x (halves of k rounded up), clipped.
  int32_t snap(int64_t x, int c) const;
  // The grid point of index k.
  int32_t point(int64_t k, int c) const;
};

// The grid of one input frame, when every coordinate of each axis is origin + k * period to
// within a thousandth of the period (at least 3 distinct values and at most 65,536 grid steps per
// axis), the period is at least 4 lattice units and the grid, expressed in lattice units, puts
// every vertex within two lattice units of its quantized position. *targets receives the grid
// points of the frame's vertices, in input order.
std::optional<MeshLattice> detect_mesh_lattice(const meshio::Mesh& frame, const Lattice& lattice,
                                               std::vector<LatticePoint>* targets);

// Of q - 1, q and q + 1, the coded value of component c whose reconstruction
// snap( clip( base + Dequant( value ) ) ) is nearest target (q on ties), within the quantizer's
// coded range.
int32_t snapped_value(const MeshLattice& lattice, const Quantizer& quantizer, int c, int32_t q, int64_t base,
                      int64_t target);

// Every direct cell's values of plan moved, by snapped_value, to land nearest the current
// positions (the RD search quantizes before snapping, so a rounding may miss by one step).
void snap_direct_values(const MeshLattice& lattice, const Quantizer& quantizer, const std::vector<LatticePoint>& reference,
                        const std::vector<LatticePoint>& current, CellPlan* plan);

}  // namespace d3dmc::enc
