// The encoder's GOM decision (Annex A.3): which meshes are coded intra. A GOM starts at the first
// mesh, where connectivity changes and where --gom forces one; with the intra switch, also at any
// mesh whose I-mesh costs less, by J = D + lambda R, than its P-mesh.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "canonical.h"
#include "contexts.h"
#include "encoder.h"
#include "intra_coder.h"
#include "lattice.h"
#include "mesh_lattice.h"
#include "neighbourhood.h"
#include "p_mesh_coder.h"
#include "trace_format.h"

namespace d3dmc::enc {

// 8.3.4 mirrored: the fine lattice coordinate of a coarse one.
int32_t intra_position(int32_t coarse, int shift, int position_bits);

// The i_mesh payload (7.3.4). shift: intra_lattice_shift, written in version 1.1 streams (-1: a
// version 1.0 stream). *order_bytes receives the bytes of the permutation or vertex map.
std::vector<uint8_t> i_mesh_payload(const IntraCoded& intra, uint32_t mesh_index, uint32_t mesh_time,
                                    uint32_t vertex_count, int shift, uint64_t bit_base, Tracer& trace,
                                    uint64_t* order_bytes);

// What every I-mesh of a sequence is coded with.
struct IMeshSettings {
  int max_shift = 0;      // intra_lattice_shift tried: 0 .. max_shift
  int position_bits = 14;
  double lambda = 0;      // of J, in the units of PMeshCoded::cost (lattice units, squared or not)
  bool squared_error = false;
  bool preserve_order = true;
  int draco_speed = 0;
  IntraOrderMode permutation_mode = IntraOrderMode::sequential;
  bool order_map = false;
  // The bits of the texcoord_data( ) that follows every I-mesh of a textured stream (version
  // 1.8): the last I-mesh's, which each I-mesh of the same connectivity repeats, counted in the
  // I-mesh's R (0 until the first I-mesh is coded, whose J is not weighed against a P-mesh).
  uint64_t texcoord_bits = 0;
};

// The I-mesh on the lattice 2^shift coarser whose J = D + lambda R is least: R its payload's
// bits and its texcoord_data( )'s, D its vertices' error against the points as the RDO measures
// it.
struct IMeshChoice {
  IntraCoded intra;
  int shift = 0;
  double cost = 0;
  uint64_t payload_bytes = 0;
  std::vector<LatticePoint> reconstruction;  // in output vertex order
};
IMeshChoice choose_i_mesh(const std::vector<LatticePoint>& points, const std::vector<Triangle>& faces,
                          uint32_t mesh_index, uint32_t mesh_time, const IMeshSettings& settings);

// What every P-mesh of a sequence is coded with, and how its targets are found.
struct PMeshSetup {
  PMeshParams base;  // the sequence's parameters; the per-mesh ones are set by prepare_p_mesh
  const Lattice* lattice = nullptr;
  bool lattice_forced = false;  // StreamOverrides::mesh_lattice
};

// One P-mesh to code: its targets in output vertex order and its parameters (the reference's
// neighbourhood, the mesh before the reference and the lambda grid are the caller's to set).
struct PMeshJob {
  std::vector<LatticePoint> current;
  std::optional<MeshLattice> mesh_lattice;
  PMeshParams params;
  PMeshJob() = default;
  PMeshJob(const PMeshJob&) = delete;  // params.lattice points into mesh_lattice
  PMeshJob& operator=(const PMeshJob&) = delete;
};
void prepare_p_mesh(const PMeshSetup& setup, const meshio::Mesh& input, const std::vector<LatticePoint>& points,
                    const std::vector<uint32_t>& source_vertex, uint32_t mesh_index, uint32_t time_delta, PMeshJob* job);

// What a mesh would be coded against as a P-mesh: the state the previous mesh left.
struct CodingState {
  const std::vector<LatticePoint>* reference = nullptr;
  const std::vector<LatticePoint>* before_reference = nullptr;  // temporal prediction, or null
  const ContextTable* contexts = nullptr;
  const Neighbourhood* neighbourhood = nullptr;  // with spatial prediction
  const std::vector<uint32_t>* source_vertex = nullptr;
};

// The next mesh, when it would be coded as a P-mesh after either choice (same connectivity, no
// GOM length reached): the decision then weighs both meshes.
struct NextMesh {
  const meshio::Mesh* input = nullptr;
  const std::vector<LatticePoint>* points = nullptr;
  uint32_t mesh_index = 0;
  uint32_t time_delta = 1;
};

// The intra switch: the I-mesh of a mesh against its P-mesh already coded. J of the I-mesh is its
// D against the P-mesh's targets plus lambda times its payload's bits. With a next mesh, each
// choice is charged what the next P-mesh then costs: after the I-mesh it starts from the initial
// contexts, the I-mesh's neighbourhood, no temporal extrapolation, and predicts from the I-mesh's
// reconstruction; after the P-mesh from the P-mesh's contexts and reconstruction.
struct IntraWeighing {
  IMeshChoice choice;
  double cost_intra = 0;  // J of the I-mesh (and of the next P-mesh after it)
  double cost_inter = 0;  // J of the P-mesh (and of the next P-mesh after it)
  bool intra = false;     // cost_intra < cost_inter
};
IntraWeighing weigh_intra(const PMeshSetup& setup, const IMeshSettings& settings, const meshio::Mesh& input,
                          const std::vector<LatticePoint>& points, uint32_t mesh_index, uint32_t mesh_time,
                          const PMeshJob& job, const PMeshCoded& coded, const ContextTable& contexts_after,
                          const CodingState& state, const NextMesh* next);

}  // namespace d3dmc::enc
