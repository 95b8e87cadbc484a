// 7.3.6-7.3.10 p_mesh_data( ) and its decoding process, 8.4.1-8.4.8: the octree of a P-mesh,
// its cells' motion and the predicted vertices, decoded against a reference.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bit_reader.h"
#include "contexts.h"
#include "decoder.h"
#include "affine_prediction.h"
#include "prediction_topology.h"
#include "tracer.h"

namespace d3dmc::dec {

// 7.3.5 p_mesh_header( ), as far as the octree decoding uses it.
struct PMeshHeader {
  uint64_t mesh_time_delta_minus1 = 0;
  int temporal_prediction_weight = 0;
  int mv_quant_bits = 0;
  int64_t mv_range[3] = {0, 0, 0};
  int octree_max_depth = 0;        // coded (versions 1.0 to 1.4)
  int octree_depth_reduction = -1;  // version 1.5: octree_max_depth = RootLog2 - this; -1: not coded
  int mv_unary_cutoff = 0;
  int mv_eg_order = 0;
  bool spatial_prediction = false;  // spatial_prediction_enabled_flag of the sequence
  bool residual_context = false;    // residual_context_enabled_flag of the sequence (9.3.2)
  int residual_prediction_weight = 0;  // 8.4.7: quarters of the neighbours' mean residual added
  int affine_prediction_ridge = 0;     // 8.4.7.1: 0, or the ridge of the neighbours' affine fit
  int residual_unary_cutoff = 0;
  int residual_eg_order = 0;
  bool mesh_lattice_flag = false;   // 8.4.8: positions snapped to the mesh lattice
  int64_t mesh_lattice_origin[3] = {0, 0, 0};
  int64_t mesh_lattice_period[3] = {0, 0, 0};  // 1/256 lattice units
};

// What the octree of one P-mesh is decoded with.
struct OctreeInput {
  const PMeshHeader& header;
  int position_bits;
  const std::vector<LatticePoint>& reference;  // the prediction reference (8.4.1)
  const PredictionTopology* topology;           // with spatial prediction
  AffineKeyGeometry* affine_key;                // version 1.7 key geometry (8.4.7.1), else null
  const OctreeLeafSink* leaves;                 // when set, told of every leaf
  uint32_t mesh_index;
};

// Decodes p_mesh_data( ) from the reader's (byte-aligned) position through end_of_mesh_flag and
// the trailing zero bits, into output (resized to the reference's vertex count). contexts carry
// over between P-meshes (9.3.1.3). Returns the CABAC bins decoded. Throws SyntaxFailure.
uint64_t decode_octree(BitReader& reader, const OctreeInput& input, ContextTable& contexts, Tracer& trace,
                       std::vector<LatticePoint>* output);

[[noreturn]] inline void fail(ErrorClass error_class, const std::string& message) {
  throw SyntaxFailure{error_class, message};
}

inline std::string range_message(const char* name, int64_t value, int64_t min, int64_t max) {
  return std::string(name) + " = " + std::to_string(value) + " is outside [" + std::to_string(min) + ", " +
         std::to_string(max) + "]";
}

}  // namespace d3dmc::dec
