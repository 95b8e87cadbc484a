// P-mesh coding (the encoder's side of clauses 7.3.5-7.3.7 and 8.4): the motion of a mesh
// against the reconstructed previous mesh, clustered in an octree.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "canonical.h"
#include "contexts.h"
#include "encoder.h"
#include "mesh_lattice.h"
#include "neighbourhood.h"
#include "octree_plan.h"
#include "rd_planner.h"

namespace d3dmc::enc {

struct PMeshParams {
  Mode mode = Mode::fixed;
  int mv_quant_bits = 0;         // 0: 8 for direct and fixed, a search over 5..11 for the RDO modes
  double threshold_lattice = 0;  // fixed mode: mean error allowed per trilinear cell, lattice units; <= 0: one step
  double lambda_lattice = 1;     // RDO: lattice units of distance per bit
  int threads = 1;
  int position_bits = 14;
  uint32_t time_delta = 1;       // ticks since the previous mesh, >= 1
  uint32_t mesh_index = 0;
  const StreamOverrides* overrides = nullptr;
  const Neighbourhood* neighbourhood = nullptr;  // spatial prediction enabled: the GOM's
  bool temporal_enabled = false;                 // temporal_prediction_enabled_flag
  int max_quant_bits = kMaxQuantBits;            // of the stream's version
  double quant_distortion_weight = 1;            // RDO: RdParams::quant_distortion_weight
  bool squared_error = false;                    // RDO distortion: squared rather than Euclidean error
  bool uniform_step = false;                     // one quantization step for x, y and z (Quantizer)
  // The mesh before the reference, when the reference is a P-mesh (temporal prediction).
  const std::vector<LatticePoint>* before_reference = nullptr;
  bool lattice_enabled = false;            // mesh_lattice_enabled_flag (version 1.2)
  bool residual_context = false;           // residual_context_enabled_flag (version 1.3)
  bool residual_prediction = false;        // residual_prediction_enabled_flag (version 1.3)
  bool affine_prediction = false;          // affine_prediction_enabled_flag (version 1.4)
  // affine_key_geometry_flag (version 1.7): the GOM's I-mesh as decoded (KeyPos), whose positions
  // the affine fit takes in place of the reference's; null: the reference's.
  const std::vector<LatticePoint>* key_positions = nullptr;
  bool lean_header = false;                // version 1.5 header: mv_range_shared_flag, octree_depth_reduction
  bool compact_header = false;             // version 1.6 header: p_header_inherit_flag, mv_range deltas
  // Version 1.6: what the previous P-mesh of the GOM left (8.4.1); null or not available at the
  // GOM's first P-mesh.
  const PHeaderHistory* header_history = nullptr;
  // The mesh's own grid, when its input lies on one (detect_mesh_lattice; current holds the grid
  // points): the P-mesh is coded both with and without mesh_lattice_flag, and the one of least
  // J = D + lambda R is kept.
  const MeshLattice* lattice = nullptr;
  bool lattice_forced = false;             // code with the lattice only (StreamOverrides::mesh_lattice)
  // RDO: lambdas in lattice units (as lambda_lattice) at which PMeshCoded::grid reports what
  // the RD search would choose (rate control); the stream does not depend on it.
  const std::vector<double>* lambda_grid = nullptr;
};

struct PMeshCoded {
  std::vector<uint8_t> payload;
  std::string trace;                         // the payload's trace lines, when tracing
  std::vector<LatticePoint> reconstruction;  // the encoder's own reconstruction, 8.4 mirrored
  int mv_quant_bits = 0;
  uint32_t leaf_cells = 0;
  uint32_t zero_cells = 0;
  uint32_t mode_cells[4] = {0, 0, 0, 0};  // by CellMode
  int temporal_weight = 0;                 // temporal_prediction_weight
  bool mesh_lattice = false;               // mesh_lattice_flag
  int residual_weight = 0;                 // residual_prediction_weight
  int affine_ridge = 0;                    // affine_prediction_ridge
  bool header_inherited = false;           // p_header_inherit_flag 1 (version 1.6)
  PHeaderHistory header_history;           // what this P-mesh leaves to the next of its GOM (version 1.6)
  double cost = 0;                         // J = D + lambda R of the reconstruction and the payload
  // The payload's bits by what they code: the CABAC part split in proportion to each bin's
  // cost at its context state when coded.
  double bits_header = 0;
  double bits_structure = 0;
  double bits_modes = 0;
  double bits_vectors = 0;
  std::vector<RdGridPoint> grid;  // by PMeshParams::lambda_grid, when asked for (RDO modes)
};

// contexts: the states left by the previous P-mesh of the GOM; updated as the decoder will.
PMeshCoded encode_p_mesh(const std::vector<LatticePoint>& reference, const std::vector<LatticePoint>& current,
                         const PMeshParams& params, ContextTable& contexts, uint64_t payload_bit_base, bool trace);

}  // namespace d3dmc::enc
