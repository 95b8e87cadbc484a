// 7.3.5-7.3.7 p_mesh( ) and its decoding process, 8.4.
#pragma once

#include "bit_reader.h"
#include "contexts.h"
#include "decoder.h"
#include "affine_prediction.h"
#include "prediction_topology.h"
#include "tracer.h"

namespace d3dmc::dec {

// What a P-mesh is decoded from besides its payload.
struct PMeshReferences {
  const LatticeFrame& reference;  // the previous decoded frame of the GOM
  // The frame decoded before the reference when the reference is a P-mesh, else null
  // (temporal prediction, 8.4.1).
  const std::vector<LatticePoint>* before_reference = nullptr;
  const PredictionTopology* topology = nullptr;  // the GOM's, when spatial prediction is enabled
  // Version 1.7, affine_key_geometry_flag equal to 1: the GOM's KeyPos and the fits kept from
  // its previous P-meshes (8.4.7.1), else null.
  AffineKeyGeometry* affine_key = nullptr;
  uint64_t* bin_count = nullptr;  // when set, the bins decoded are added to it
  const OctreeLeafSink* octree_leaves = nullptr;  // when set, told of every leaf of the octree
  // Version 1.6: what the previous P-mesh of the GOM left (8.4.1), updated with this one's header;
  // null: no P-mesh header inherits (a P-mesh decoded alone).
  PHeaderHistory* header_history = nullptr;
};

// Parses one P-mesh payload and reconstructs frame. contexts carry from the previous P-mesh
// (9.3.1.3). Throws SyntaxFailure.
void decode_p_mesh(BitReader& reader, const SequenceHeader& sequence, ContextTable& contexts, Tracer& trace,
                   const PMeshReferences& references, LatticeFrame* frame);

}  // namespace d3dmc::dec
