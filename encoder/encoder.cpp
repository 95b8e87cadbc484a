#include "encoder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <sstream>
#include <thread>

#include "bit_writer.h"
#include "contexts.h"
#include "intra_coder.h"
#include "lattice.h"
#include "gom_decision.h"
#include "mesh_lattice.h"
#include "neighbourhood.h"
#include "p_mesh_coder.h"
#include "sequence_checks.h"
#include "stream_writer.h"
#include "texcoord_coder.h"
#include "trace_format.h"
#include "vertex_map_coder.h"

namespace d3dmc::enc {

struct SequenceEncoder::State {
  EncoderConfig config;
  SequenceLayout layout;
  EncodeOutput output;
  Lattice lattice;
  Tracer trace;
  std::unique_ptr<StreamWriter> stream;
  EncodeResult result;
  // Set once the first frame is pushed (the mesh lattice is detected on it).
  int version_minor = 0;
  bool lattice_forced = false, lattice_enabled = false;
  bool residual_context = false, residual_prediction = false, affine_prediction = false;
  bool affine_key_geometry = false;    // version 1.7: the fit on the GOM's I-mesh (KeyPos)
  std::vector<LatticePoint> key_positions;  // the GOM's I-mesh as decoded, with affine_key_geometry
  bool texcoords = false;  // version 1.8: texcoord_data( ) after every I-mesh with faces
  IMeshSettings intra_settings;
  PMeshSetup p_setup;
  bool intra_switch = false;
  bool rdo = false;  // a mode with a lambda
  // With EncoderConfig::steering: the steerable bits the P-meshes took, and were expected to take.
  double steered_taken = 0, steered_expected = 0;
  double least_intra_cost = 0;  // of the I-meshes of the current connectivity
  double least_intra_lambda = 0;  // the lambda it was weighed at (J grows with lambda, when steered)
  ContextTable contexts = initial_contexts();
  PHeaderHistory header_history;  // 8.4.1 (version 1.6): the previous P-mesh header of the GOM
  FrameHasher hasher;
  metrics::SequenceComparer comparer;
  bool measuring = false;
  size_t first_vertex_count = 0;
  std::vector<uint32_t> source_vertex;  // output vertex -> input vertex, for the current GOM
  std::vector<Triangle> gom_input_faces;
  size_t gom_vertex_count = 0;
  int meshes_in_gom = 0;
  Neighbourhood neighbourhood;  // the GOM's, with spatial prediction
  std::vector<double> grid_lattice;  // rate control: the grid's lambdas in lattice units, for every P-mesh
  std::vector<LatticePoint> next_points;
  // The reconstructions predicted from: the last mesh coded and the one before it.
  LatticeFrame reference, before_reference;
  bool have_reference = false;
  std::optional<meshio::Mesh> pending;  // pushed, not yet coded
  size_t pushed = 0, coded = 0;
  bool finished = false;

  State(const EncoderConfig& c, const SequenceLayout& l, EncodeOutput o)
      : config(c), layout(l), output(std::move(o)), lattice(l.lattice), trace(c.trace) {}

  std::vector<uint32_t> pushed_times;  // when the times come with the frames
  uint32_t mesh_time(size_t i) const {
    return !config.mesh_times.empty() ? config.mesh_times[i] : !pushed_times.empty() ? pushed_times[i] : uint32_t(i);
  }

  bool same_connectivity(const meshio::Mesh& frame) const {
    return frame.positions.size() == gom_vertex_count && frame.faces == gom_input_faces;
  }

  void flush() {
    if (!output.bytes) return;
    const std::vector<uint8_t> bytes = stream->take();
    if (!bytes.empty()) output.bytes(bytes);
  }

  void start(const meshio::Mesh& first);
  void code(const meshio::Mesh& input, const meshio::Mesh* following);
  void set_lambda(double lambda);
};

// The stream header and the sequence's coding parameters.
void SequenceEncoder::State::start(const meshio::Mesh& first) {
  const int position_bits = layout.position_bits;
  // The mesh lattice is enabled when the first frame lies on a grid of its own (so that a stream
  // is version 1.2 only where the tool can serve).
  std::vector<LatticePoint> grid_points;
  lattice_forced = config.overrides && config.overrides->mesh_lattice;
  lattice_enabled = config.tools.mesh_lattice && config.mode != Mode::fixed &&
                    (lattice_forced || detect_mesh_lattice(first, lattice, &grid_points).has_value());
  // The mesh lattice alone, unused, needs no tool of version 1.1 either.
  CodingTools tools_v1_1 = config.tools;
  tools_v1_1.mesh_lattice = false;
  tools_v1_1.residual_context = false;
  tools_v1_1.residual_prediction = false;
  tools_v1_1.affine_prediction = false;
  // The residual tools serve only with spatial prediction (the residuals they code).
  residual_context = config.tools.residual_context && config.tools.spatial_prediction;
  residual_prediction = config.tools.residual_prediction && config.tools.spatial_prediction;
  affine_prediction = config.tools.affine_prediction && config.tools.spatial_prediction;
  // Version 1.7 keeps the P-mesh header of 1.5 and 1.6: with either header off, the key geometry
  // is left out as well (as the compact header is without the lean one).
  affine_key_geometry = affine_prediction && config.tools.affine_key_geometry && config.tools.lean_header &&
                        config.tools.compact_header;
  version_minor = std::max(affine_prediction                           ? 4
                           : residual_context || residual_prediction ? 3
                           : lattice_enabled                         ? 2
                           : tools_v1_1.any()                        ? 1
                                                                     : 0,
                           config.overrides ? config.overrides->min_version_minor : 0);
  // The lean P-mesh header (version 1.5) goes with any stream of version 1.1 or later.
  if (config.tools.lean_header && version_minor >= 1) version_minor = std::max(version_minor, kLeanHeaderVersionMinor);
  // The compact P-mesh header (version 1.6) builds on the lean one, whose elements it keeps.
  if (config.tools.compact_header && config.tools.lean_header && version_minor >= 1)
    version_minor = std::max(version_minor, kCompactHeaderVersionMinor);
  if (affine_key_geometry) version_minor = std::max(version_minor, kAffineKeyGeometryVersionMinor);
  texcoords = config.texcoords && !first.faces.empty() && first.face_texcoords.size() == first.faces.size();
  if (texcoords) version_minor = std::max(version_minor, kTexCoordVersionMinor);
  stream = std::make_unique<StreamWriter>(trace, version_minor);
  {
    std::ostringstream text;
    Tracer payload_trace(trace.on() ? &text : nullptr);
    BitWriter writer(stream->next_payload_bit());
    auto element = [&](SyntaxElement se, uint64_t value) {
      payload_trace.element(writer.stream_position(), se, int64_t(value));
      writer.write_bits(value, info(se).bits);
    };
    element(SyntaxElement::frame_count, layout.frame_count);
    element(SyntaxElement::position_bits, uint64_t(position_bits));
    auto f64 = [&](SyntaxElement se, double value, const std::string& indices) {
      uint64_t bits;
      std::memcpy(&bits, &value, sizeof bits);
      payload_trace.element(writer.stream_position(), se, int64_t(bits), indices);
      writer.write_f64(value);
    };
    for (int c = 0; c < 3; ++c) f64(SyntaxElement::lattice_origin, lattice.origin[c], "[" + std::to_string(c) + "]");
    f64(SyntaxElement::lattice_step, lattice.step, "");
    element(SyntaxElement::time_scale, config.time_scale);
    if (version_minor >= 1) {
      element(SyntaxElement::spatial_prediction_enabled_flag, config.tools.spatial_prediction);
      element(SyntaxElement::temporal_prediction_enabled_flag, config.tools.temporal_prediction);
      if (version_minor >= 3) {
        element(SyntaxElement::mesh_lattice_enabled_flag, lattice_enabled);
        element(SyntaxElement::residual_context_enabled_flag, residual_context);
        element(SyntaxElement::residual_prediction_enabled_flag, residual_prediction);
        if (version_minor >= 4) {
          element(SyntaxElement::affine_prediction_enabled_flag, affine_prediction);
          if (version_minor >= kAffineKeyGeometryVersionMinor) {
            element(SyntaxElement::affine_key_geometry_flag, affine_key_geometry);
            if (version_minor >= kTexCoordVersionMinor) element(SyntaxElement::texcoord_enabled_flag, texcoords);
            else element(SyntaxElement::reserved_zero_1bit, 0);
          } else {
            element(SyntaxElement::reserved_zero_2bits, 0);
          }
        } else {
          element(SyntaxElement::reserved_zero_3bits, 0);
        }
      } else if (version_minor >= 2) {
        element(SyntaxElement::mesh_lattice_enabled_flag, lattice_enabled);
        element(SyntaxElement::reserved_zero_5bits, 0);
      } else {
        element(SyntaxElement::reserved_zero_6bits, 0);
      }
    }
    stream->add_unit(UnitType::sequence_header, writer.bytes(), text.str());
  }

  for (int c = 0; c < 3; ++c) result.lattice_origin[c] = lattice.origin[c];
  result.lattice_step = lattice.step;
  result.position_bits = position_bits;

  const int threads = config.threads > 0 ? config.threads : std::max(1, int(std::thread::hardware_concurrency()));
  rdo = config.mode != Mode::direct && config.mode != Mode::fixed;
  // The I-mesh on the lattice 2^shift coarser whose J = D + lambda R is least (shift 0 when the
  // intra-shift tool is off), R its payload's bits and D its vertices' error as the RDO measures it.
  intra_settings.max_shift = version_minor >= 1 && config.tools.intra_shift && rdo ? std::min(3, position_bits - 1) : 0;
  intra_settings.position_bits = position_bits;
  intra_settings.squared_error = config.squared_error;
  intra_settings.preserve_order = config.preserve_order;
  intra_settings.draco_speed = config.draco_speed;
  intra_settings.permutation_mode = config.overrides ? config.overrides->permutation_mode : IntraOrderMode::sequential;
  intra_settings.order_map = config.tools.order_map;
  p_setup.lattice = &lattice;
  p_setup.lattice_forced = lattice_forced;
  {
    PMeshParams& params = p_setup.base;
    params.lattice_enabled = lattice_enabled;
    params.mode = config.mode;
    params.mv_quant_bits = config.mv_quant_bits;
    params.threshold_lattice = config.fixed_threshold > 0 ? config.fixed_threshold / lattice.step : 0;
    params.position_bits = position_bits;
    params.threads = threads;
    params.overrides = config.overrides;
    params.temporal_enabled = config.tools.temporal_prediction;
    params.residual_context = residual_context;
    params.residual_prediction = residual_prediction;
    params.affine_prediction = affine_prediction;
    params.max_quant_bits = max_quant_bits(version_minor);
    params.squared_error = config.squared_error;
    // With the paper's Euclidean error the quantizations are compared as the paper does.
    params.quant_distortion_weight = config.squared_error ? config.quant_distortion_weight : 1.0;
    params.uniform_step = config.tools.uniform_step;
    params.lean_header = lean_p_mesh_header(version_minor);
    params.compact_header = compact_p_mesh_header(version_minor);
  }
  // The intra switch serves the RDO modes, which have a J to compare (and not test streams).
  intra_switch = config.intra_switch && rdo && !config.overrides;
  measuring = config.measure_quality;
  first_vertex_count = first.positions.size();
  if (!output.mesh_stats) result.meshes.reserve(layout.frame_count);
  for (double lambda : config.lambda_grid) grid_lattice.push_back(lambda * double((int64_t{1} << position_bits) - 1));
  set_lambda(config.lambda);
  flush();
}

// The RD trade-off of the meshes coded next, for the I-mesh and the P-mesh alike.
void SequenceEncoder::State::set_lambda(double lambda) {
  const double lambda_lattice = lambda * double((int64_t{1} << p_setup.base.position_bits) - 1);
  p_setup.base.lambda_lattice = lambda_lattice;
  // dD/dR of the squared error is about 9.5 lambda^2 when that of the Euclidean error is lambda (as the P-meshes).
  intra_settings.lambda = config.squared_error ? 9.5 * lambda_lattice * lambda_lattice : lambda_lattice;
}

// Codes mesh `coded` from its input; `following` is the next frame, when there is one.
void SequenceEncoder::State::code(const meshio::Mesh& input, const meshio::Mesh* following) {
  const size_t i = coded;
  const uint64_t start = stream->size();
  MeshStats stats;
  stats.mesh_index = uint32_t(i);
  if (rdo) {
    stats.lambda = config.lambda;
    if (config.steering) {
      stats.lambda *= steering_factor(*config.steering, i, 8.0 * double(stream->size()), steered_taken, steered_expected);
      set_lambda(stats.lambda);
    }
  }
  LatticeFrame recon;
  recon.mesh_index = uint32_t(i);
  recon.mesh_time = mesh_time(i);
  IntraReason reason = i == 0                      ? IntraReason::first
                       : !same_connectivity(input) ? IntraReason::connectivity
                       : config.gom_length > 0 && meshes_in_gom >= config.gom_length ? IntraReason::gom_length
                                                                                    : IntraReason::none;
  std::vector<LatticePoint> points(input.positions.size());
  for (size_t v = 0; v < points.size(); ++v) points[v] = lattice.to_lattice(input.positions[v]);
  std::ostringstream text;
  Tracer payload_trace(trace.on() ? &text : nullptr);
  std::optional<IMeshChoice> intra_choice;
  PMeshCoded p_coded;
  ContextTable p_contexts;
  if (reason == IntraReason::none) {
    PMeshJob job;
    prepare_p_mesh(p_setup, input, points, source_vertex, uint32_t(i), recon.mesh_time - reference.mesh_time, &job);
    if (config.tools.spatial_prediction) job.params.neighbourhood = &neighbourhood;
    if (affine_key_geometry) job.params.key_positions = &key_positions;
    const std::vector<LatticePoint>* before = meshes_in_gom >= 2 ? &before_reference.positions : nullptr;
    job.params.before_reference = before;
    if (!grid_lattice.empty()) job.params.lambda_grid = &grid_lattice;
    job.params.header_history = &header_history;
    p_contexts = contexts;
    p_coded = encode_p_mesh(reference.positions, job.current, job.params, p_contexts, stream->next_payload_bit(), trace.on());
    // The least I-mesh J so far, at this mesh's lambda (the same where lambda does not move).
    const double least_here = least_intra_lambda > 0 ? least_intra_cost * (stats.lambda / least_intra_lambda) : least_intra_cost;
    if (intra_switch && p_coded.cost > config.intra_screen * least_here) {
      // The next mesh is weighed with this one where it is a P-mesh after either choice.
      NextMesh next;
      const bool look_ahead = following && same_connectivity(*following) &&
                              (config.gom_length == 0 || meshes_in_gom + 1 < config.gom_length);
      if (look_ahead) {
        next_points.resize(following->positions.size());
        for (size_t v = 0; v < next_points.size(); ++v) next_points[v] = lattice.to_lattice(following->positions[v]);
        next.input = following;
        next.points = &next_points;
        next.mesh_index = uint32_t(i + 1);
        next.time_delta = mesh_time(i + 1) - recon.mesh_time;
      }
      CodingState state;
      state.reference = &reference.positions;
      state.before_reference = before;
      state.contexts = &contexts;
      state.neighbourhood = job.params.neighbourhood;
      state.source_vertex = &source_vertex;
      IntraWeighing weighed = weigh_intra(p_setup, intra_settings, input, points, uint32_t(i), recon.mesh_time, job,
                                          p_coded, p_contexts, state, look_ahead ? &next : nullptr);
      stats.intra_weighed = true;
      stats.cost_intra = weighed.cost_intra;
      stats.cost_inter = weighed.cost_inter;
      if (weighed.choice.cost < least_here) {
        least_intra_cost = weighed.choice.cost;
        least_intra_lambda = stats.lambda;
      }
      if (weighed.intra) {
        reason = IntraReason::cost;
        intra_choice = std::move(weighed.choice);
      }
    }
  }
  if (reason != IntraReason::none) {
    if (!intra_choice) intra_choice = choose_i_mesh(points, input.faces, uint32_t(i), recon.mesh_time, intra_settings);
    if (reason != IntraReason::cost) {
      least_intra_cost = intra_choice->cost;
      least_intra_lambda = stats.lambda;
    }
    const IntraCoded& intra = intra_choice->intra;
    const int shift = intra_choice->shift;
    std::vector<uint8_t> payload =
        i_mesh_payload(intra, uint32_t(i), recon.mesh_time, uint32_t(intra.source_vertex.size()),
                       version_minor >= 1 ? shift : -1, stream->next_payload_bit(), payload_trace, &stats.order_bytes);
    std::shared_ptr<const TexCoordSet> texcoord_set;
    if (texcoords && !intra.faces.empty()) {  // 7.3.4.2: after the I-mesh syntax, byte aligned
      const size_t before = payload.size();
      texcoord_set = append_texcoord_data(&payload, stream->next_payload_bit(), payload_trace, input, config.texcoord_bits,
                                          intra.faces, intra.source_vertex);
      stats.texcoord_bytes = payload.size() - before;
      // What the next I-meshes of this connectivity are charged for their texcoord_data( ); the
      // least I-mesh J so far with it.
      const uint64_t bits = 8 * stats.texcoord_bytes;
      if (reason != IntraReason::cost)
        least_intra_cost += intra_settings.lambda * (double(bits) - double(intra_settings.texcoord_bits));
      intra_settings.texcoord_bits = bits;
    } else {
      intra_settings.texcoord_bits = 0;
    }
    stream->add_unit(UnitType::i_mesh, payload, text.str());
    source_vertex = intra.source_vertex;
    recon.positions = std::move(intra_choice->reconstruction);
    stats.intra_shift = shift;
    recon.faces = std::make_shared<const std::vector<Triangle>>(intra.faces);
    recon.texcoords = std::move(texcoord_set);
    contexts = initial_contexts();  // 9.3.1.2
    header_history = PHeaderHistory{};
    hasher.set_connectivity(uint32_t(recon.positions.size()), recon.faces.get(), recon.texcoords.get());
    if (config.tools.spatial_prediction)  // 8.4.7, once per GOM
      neighbourhood = build_neighbourhood(uint32_t(recon.positions.size()), *recon.faces);
    if (affine_key_geometry) key_positions = recon.positions;  // 8.4.7.1: KeyPos
    gom_input_faces = input.faces;
    gom_vertex_count = input.positions.size();
    meshes_in_gom = 0;
    stats.intra = true;
    stats.intra_reason = reason;
    stats.order_mode = intra.mode;
    stats.bits_intra = 8.0 * double(intra.draco.size() + stats.order_bytes + stats.texcoord_bytes);
  } else {
    contexts = p_contexts;
    header_history = p_coded.header_history;
    stream->add_unit(UnitType::p_mesh, p_coded.payload, p_coded.trace);
    recon.positions = std::move(p_coded.reconstruction);
    recon.faces = reference.faces;
    recon.texcoords = reference.texcoords;
    stats.mv_quant_bits = p_coded.mv_quant_bits;
    stats.bits_structure = p_coded.bits_structure;
    stats.bits_modes = p_coded.bits_modes;
    stats.bits_vectors = p_coded.bits_vectors;
    stats.bits_header = p_coded.bits_header;
    stats.leaf_cells = p_coded.leaf_cells;
    stats.zero_cells = p_coded.zero_cells;
    for (int m = 0; m < 4; ++m) stats.mode_cells[m] = p_coded.mode_cells[m];
    stats.temporal_weight = p_coded.temporal_weight;
    if (config.steering) {
      steered_taken += stats.bits_structure + stats.bits_modes + stats.bits_vectors;
      steered_expected += steering_expected(*config.steering, i, stats.lambda / config.lambda);
    }
    stats.mesh_lattice = p_coded.mesh_lattice;
    if (!p_coded.grid.empty()) {
      stats.lambda_grid = p_coded.grid;
      result.lambda_grid.resize(p_coded.grid.size());
      for (size_t j = 0; j < p_coded.grid.size(); ++j) {
        result.lambda_grid[j].bits += p_coded.grid[j].bits;
        result.lambda_grid[j].distortion += p_coded.grid[j].distortion;
      }
    }
  }
  ++meshes_in_gom;
  if (config.frame_hash) {
    const Md5Digest digest = hasher.frame_md5(recon);
    std::ostringstream hash_text;
    Tracer hash_trace(trace.on() ? &hash_text : nullptr);
    const uint64_t base = stream->next_payload_bit();
    for (int b = 0; b < kFrameMd5Bytes; ++b)
      hash_trace.element(base + 8 * uint64_t(b), SyntaxElement::frame_md5, digest[b], "[" + std::to_string(b) + "]");
    stream->add_unit(UnitType::frame_hash, std::vector<uint8_t>(digest.begin(), digest.end()), hash_text.str());
  }
  double sum = 0, worst = 0;
  metrics::Positions original_out, reconstructed_out;
  if (config.measure_quality) {
    original_out.reserve(recon.positions.size());
    reconstructed_out.reserve(recon.positions.size());
  }
  for (size_t v = 0; v < recon.positions.size(); ++v) {
    const std::array<double, 3> x = lattice.to_input(recon.positions[v]);
    const auto& original = input.positions[source_vertex[v]];
    if (config.measure_quality) {
      original_out.push_back(original);
      reconstructed_out.push_back(x);
    }
    const double distance = std::sqrt((x[0] - original[0]) * (x[0] - original[0]) +
                                      (x[1] - original[1]) * (x[1] - original[1]) +
                                      (x[2] - original[2]) * (x[2] - original[2]));
    sum += distance;
    worst = std::max(worst, distance);
  }
  // The measures compare vertex to vertex: a sequence whose vertex count changes has none.
  if (measuring && original_out.size() != first_vertex_count) measuring = false;
  if (measuring) comparer.add_frame(original_out, reconstructed_out, double(recon.mesh_time) / config.time_scale);
  stats.mean_error = sum / double(recon.positions.size());
  stats.max_error = worst;
  stats.mesh_time = recon.mesh_time;
  stats.vertex_count = uint32_t(recon.positions.size());
  stats.bytes = stream->size() - start;
  // Everything the mesh's units hold that the categories above do not: framing, headers, hash.
  stats.bits_header = 8.0 * double(stats.bytes) - stats.bits_intra - stats.bits_structure - stats.bits_modes - stats.bits_vectors;
  if (output.mesh_stats) output.mesh_stats(stats);
  else result.meshes.push_back(stats);
  ++coded;
  flush();
  if (output.reconstruction) output.reconstruction(recon);
  else result.reconstruction.push_back(recon);
  // The frames predicted from: this one and the one before it (temporal prediction).
  std::swap(before_reference, reference);
  reference = std::move(recon);
  have_reference = true;
  if (config.progress) config.progress(coded, layout.frame_count, stream->size());
}

SequenceEncoder::SequenceEncoder(const EncoderConfig& config, const SequenceLayout& layout, EncodeOutput output) {
  validate_options(config);
  validate_length(layout.frame_count, config);
  state_ = std::make_unique<State>(config, layout, std::move(output));
}

SequenceEncoder::~SequenceEncoder() = default;

size_t SequenceEncoder::pushed() const { return state_->pushed; }

void SequenceEncoder::push(meshio::Mesh frame, uint32_t mesh_time) {
  State& s = *state_;
  const size_t i = s.pushed;
  if (!s.config.mesh_times.empty()) throw EncodeError("the mesh times were given with the options");
  if (i > 0 && s.pushed_times.empty()) throw EncodeError("frame " + std::to_string(i) + " has a time: give every frame a time, or none");
  if (i > 0 && mesh_time <= s.pushed_times.back())
    throw EncodeError("mesh times must increase: frame " + std::to_string(i) + " has time " + std::to_string(mesh_time) +
                      " after " + std::to_string(s.pushed_times.back()));
  if (i < s.layout.frame_count && !s.finished) {
    s.pushed_times.reserve(s.layout.frame_count);
    s.pushed_times.push_back(mesh_time);
  }
  try {
    push(std::move(frame));
  } catch (...) {
    if (s.pushed == i && s.pushed_times.size() > i) s.pushed_times.pop_back();
    throw;
  }
}

void SequenceEncoder::push(meshio::Mesh frame) {
  State& s = *state_;
  if (s.finished) throw EncodeError("the encode has finished");
  const size_t i = s.pushed;
  if (i > 0 && s.pushed_times.size() == i) throw EncodeError("frame " + std::to_string(i) + " has no time: give every frame a time, or none");
  if (i >= s.layout.frame_count)
    throw EncodeError("frame " + std::to_string(i) + " is one more than the " + std::to_string(s.layout.frame_count) +
                      " frames of the sequence");
  validate_frame(frame, i);
  if (s.layout.declared)
    for (size_t v = 0; v < frame.positions.size(); ++v)
      for (int c = 0; c < 3; ++c) {
        const double x = frame.positions[v][c];
        if (x < s.layout.box_lo[c] || x > s.layout.box_hi[c]) {
          char text[200];
          std::snprintf(text, sizeof text, "frame %zu vertex %zu: %c = %.17g lies outside the bounding box given, %.17g to %.17g",
                        i, v, "xyz"[c], x, s.layout.box_lo[c], s.layout.box_hi[c]);
          throw EncodeError(text);
        }
      }
  if (i == 0) s.start(frame);
  ++s.pushed;
  if (s.pending) {
    const meshio::Mesh current = std::move(*s.pending);
    s.pending = std::move(frame);
    s.code(current, &*s.pending);
  } else {
    s.pending = std::move(frame);
  }
}

EncodeResult SequenceEncoder::finish() {
  State& s = *state_;
  if (s.finished) throw EncodeError("the encode has finished");
  if (s.pushed != s.layout.frame_count)
    throw EncodeError(std::to_string(s.pushed) + " frames were given of the " + std::to_string(s.layout.frame_count) +
                      " the sequence has");
  s.finished = true;
  const meshio::Mesh last = std::move(*s.pending);
  s.pending.reset();
  s.code(last, nullptr);
  s.stream->add_unit(UnitType::end_of_stream, {}, "");
  s.result.stream_bytes = s.stream->size();
  if (s.output.bytes) s.flush();
  else s.result.stream = s.stream->take();
  s.result.quality_measured = s.measuring;
  if (s.measuring) s.result.quality = s.comparer.result();
  return std::move(s.result);
}

EncodeResult encode_frames(FrameSource& frames, const EncoderConfig& config, const EncodeOutput& output) {
  const SequenceLayout layout = analyse_sequence(frames, config);
  SequenceEncoder encoder(config, layout, output);
  for (size_t i = 0; i < layout.frame_count; ++i) encoder.push(frames.read(i));
  return encoder.finish();
}

EncodeResult encode_sequence(const std::vector<meshio::Mesh>& frames, const EncoderConfig& config) {
  VectorFrameSource source(frames);
  return encode_frames(source, config);
}

double result_bpvf(const EncodeResult& result) {
  double vertex_frames = 0;
  for (const MeshStats& m : result.meshes) vertex_frames += double(m.vertex_count);
  return 8.0 * double(result.stream_bytes) / vertex_frames;
}

double result_kbps(const EncodeResult& result, const EncoderConfig& config) {
  const size_t n = result.meshes.size();
  if (n < 2) return metrics::kbit_per_second(result.stream_bytes, n, double(config.time_scale));
  std::vector<double> seconds(n);
  for (size_t i = 0; i < n; ++i) seconds[i] = double(result.meshes[i].mesh_time) / double(config.time_scale);
  return metrics::kbit_per_second(result.stream_bytes, seconds);
}

double result_mean_error(const EncodeResult& result) {
  double sum = 0;
  for (const MeshStats& m : result.meshes) sum += m.mean_error;
  return sum / double(result.meshes.size());
}

}  // namespace d3dmc::enc
