#include "gom_decision.h"

#include <cmath>

#include "bit_writer.h"
#include "vertex_map_coder.h"

namespace d3dmc::enc {

namespace {

double vertex_error(const LatticePoint& a, const LatticePoint& b, bool squared) {
  double e2 = 0;
  for (int c = 0; c < 3; ++c) {
    const double e = double(a[c]) - double(b[c]);
    e2 += e * e;
  }
  return squared ? e2 : std::sqrt(e2);
}

}  // namespace

const char* intra_reason_name(IntraReason reason) {
  switch (reason) {
    case IntraReason::none: return "";
    case IntraReason::first: return "first";
    case IntraReason::connectivity: return "connectivity";
    case IntraReason::gom_length: return "gom";
    case IntraReason::cost: return "cost";
  }
  return "?";
}

int32_t intra_position(int32_t coarse, int shift, int position_bits) {
  const int64_t lattice_max = (int64_t{1} << position_bits) - 1;
  return int32_t(std::min<int64_t>((int64_t(coarse) << shift) + ((int64_t{1} << shift) >> 1), lattice_max));
}

std::vector<uint8_t> i_mesh_payload(const IntraCoded& intra, uint32_t mesh_index, uint32_t mesh_time,
                                    uint32_t vertex_count, int shift, uint64_t bit_base, Tracer& trace,
                                    uint64_t* order_bytes) {
  BitWriter writer(bit_base);
  auto element = [&](SyntaxElement se, uint64_t value) {
    trace.element(writer.stream_position(), se, int64_t(value));
    writer.write_bits(value, info(se).bits);
  };
  element(SyntaxElement::mesh_index, mesh_index);
  element(SyntaxElement::mesh_time, mesh_time);
  element(SyntaxElement::vertex_count, vertex_count);
  element(SyntaxElement::face_count, intra.faces.size());
  if (shift >= 0) element(SyntaxElement::intra_lattice_shift, uint64_t(shift));
  element(SyntaxElement::intra_order_mode, uint64_t(intra.mode));
  element(SyntaxElement::draco_size, intra.draco.size());
  trace.element(writer.stream_position(), SyntaxElement::draco_data, int64_t(intra.draco.size()),
                "[0.." + std::to_string(intra.draco.size()) + ")");
  writer.write_bytes(intra.draco.data(), intra.draco.size());
  const uint64_t permutation_start = writer.position();
  if (intra.mode == IntraOrderMode::edgebreaker_permuted) {
    const int bits = permutation_bits(vertex_count);
    for (size_t j = 0; j < intra.permutation.size(); ++j) {
      if (trace.on())
        trace.element(writer.stream_position(), SyntaxElement::vertex_permutation, intra.permutation[j],
                      "[" + std::to_string(j) + "]");
      writer.write_bits(intra.permutation[j], bits);
    }
  } else if (intra.mode == IntraOrderMode::edgebreaker_delta_permuted) {
    int64_t previous = 0;
    for (size_t j = 0; j < intra.permutation.size(); ++j) {
      const int64_t delta = int64_t(intra.permutation[j]) - previous;
      if (trace.on())
        trace.element(writer.stream_position(), SyntaxElement::vertex_permutation_delta, delta, "[" + std::to_string(j) + "]");
      writer.write_se(delta);
      previous = intra.permutation[j];
    }
  } else if (intra.mode == IntraOrderMode::edgebreaker_mapped) {
    write_vertex_map(writer, trace, intra.draco_points, intra.draco_faces, vertex_count, intra.map);
  }
  while (!writer.byte_aligned()) element(SyntaxElement::alignment_zero_bit, 0);
  *order_bytes = (writer.position() - permutation_start) / 8;
  return writer.bytes();
}

IMeshChoice choose_i_mesh(const std::vector<LatticePoint>& points, const std::vector<Triangle>& faces,
                          uint32_t mesh_index, uint32_t mesh_time, const IMeshSettings& settings) {
  IMeshChoice best;
  for (int s = 0; s <= settings.max_shift; ++s) {
    std::vector<LatticePoint> coarse = points;
    for (LatticePoint& p : coarse)
      for (int c = 0; c < 3; ++c) p[c] >>= s;
    double distortion = 0;
    for (size_t v = 0; v < points.size(); ++v) {
      LatticePoint fine;
      for (int c = 0; c < 3; ++c) fine[c] = intra_position(coarse[v][c], s, settings.position_bits);
      distortion += vertex_error(fine, points[v], settings.squared_error);
    }
    IntraCoded candidate = encode_intra(coarse, faces, settings.preserve_order, settings.draco_speed,
                                        settings.permutation_mode, settings.order_map);
    Tracer silent(nullptr);
    uint64_t ignored = 0;
    const size_t bytes = i_mesh_payload(candidate, mesh_index, mesh_time, uint32_t(candidate.source_vertex.size()), s,
                                        0, silent, &ignored)
                             .size();
    const double cost = distortion + settings.lambda * (8.0 * double(bytes) + double(settings.texcoord_bits));
    if (s == 0 || cost < best.cost) {
      best.cost = cost;
      best.shift = s;
      best.payload_bytes = bytes;
      best.intra = std::move(candidate);
    }
  }
  const std::vector<uint32_t>& source = best.intra.source_vertex;
  best.reconstruction.resize(source.size());
  for (size_t v = 0; v < source.size(); ++v)
    for (int c = 0; c < 3; ++c)
      best.reconstruction[v][c] = intra_position(points[source[v]][c] >> best.shift, best.shift, settings.position_bits);
  return best;
}

void prepare_p_mesh(const PMeshSetup& setup, const meshio::Mesh& input, const std::vector<LatticePoint>& points,
                    const std::vector<uint32_t>& source_vertex, uint32_t mesh_index, uint32_t time_delta, PMeshJob* job) {
  job->params = setup.base;
  job->params.mesh_index = mesh_index;
  job->params.time_delta = time_delta;
  std::vector<LatticePoint> grid_points;
  if (setup.base.lattice_enabled) {
    MeshLattice forced;
    forced.lattice_max = (int64_t{1} << setup.base.position_bits) - 1;
    if (setup.lattice_forced) {
      if (setup.base.overrides->mesh_lattice(mesh_index, forced.origin, forced.period)) {
        job->params.lattice_forced = true;
        job->mesh_lattice = forced;
        job->params.lattice = &*job->mesh_lattice;
      }
    } else {
      job->mesh_lattice = detect_mesh_lattice(input, *setup.lattice, &grid_points);
      if (job->mesh_lattice) job->params.lattice = &*job->mesh_lattice;
    }
  }
  const std::vector<LatticePoint>& targets = job->mesh_lattice && !job->params.lattice_forced ? grid_points : points;
  job->current.resize(source_vertex.size());
  for (size_t v = 0; v < source_vertex.size(); ++v) job->current[v] = targets[source_vertex[v]];
}

IntraWeighing weigh_intra(const PMeshSetup& setup, const IMeshSettings& settings, const meshio::Mesh& input,
                          const std::vector<LatticePoint>& points, uint32_t mesh_index, uint32_t mesh_time,
                          const PMeshJob& job, const PMeshCoded& coded, const ContextTable& contexts_after,
                          const CodingState& state, const NextMesh* next) {
  IntraWeighing out;
  out.choice = choose_i_mesh(points, input.faces, mesh_index, mesh_time, settings);
  // The I-mesh's D against the P-mesh's targets (the input's own grid points, where the mesh
  // lattice found a grid), by input vertex.
  std::vector<LatticePoint> target = points;
  for (size_t v = 0; v < state.source_vertex->size(); ++v) target[(*state.source_vertex)[v]] = job.current[v];
  const std::vector<uint32_t>& source = out.choice.intra.source_vertex;
  double distortion = 0;
  for (size_t v = 0; v < source.size(); ++v)
    distortion += vertex_error(out.choice.reconstruction[v], target[source[v]], settings.squared_error);
  out.cost_intra = distortion + settings.lambda * (8.0 * double(out.choice.payload_bytes) + double(settings.texcoord_bits));
  out.cost_inter = coded.cost;
  if (next) {
    PMeshJob after_inter;
    prepare_p_mesh(setup, *next->input, *next->points, *state.source_vertex, next->mesh_index, next->time_delta,
                   &after_inter);
    after_inter.params.neighbourhood = state.neighbourhood;
    after_inter.params.key_positions = job.params.key_positions;
    after_inter.params.before_reference = state.reference;
    after_inter.params.header_history = &coded.header_history;
    ContextTable inter_contexts = contexts_after;
    out.cost_inter +=
        encode_p_mesh(coded.reconstruction, after_inter.current, after_inter.params, inter_contexts, 0, false).cost;

    PMeshJob after_intra;
    prepare_p_mesh(setup, *next->input, *next->points, source, next->mesh_index, next->time_delta, &after_intra);
    Neighbourhood neighbourhood;
    if (state.neighbourhood) {
      neighbourhood = build_neighbourhood(uint32_t(source.size()), out.choice.intra.faces);
      after_intra.params.neighbourhood = &neighbourhood;
    }
    // With the affine key geometry, the fit of the GOM this I-mesh would start is on its positions.
    if (job.params.key_positions) after_intra.params.key_positions = &out.choice.reconstruction;
    ContextTable intra_contexts = initial_contexts();
    out.cost_intra +=
        encode_p_mesh(out.choice.reconstruction, after_intra.current, after_intra.params, intra_contexts, 0, false).cost;
  }
  out.intra = out.cost_intra < out.cost_inter;
  return out;
}

}  // namespace d3dmc::enc
