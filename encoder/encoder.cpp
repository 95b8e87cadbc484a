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
#include "mesh_lattice.h"
#include "neighbourhood.h"
#include "p_mesh_coder.h"
#include "stream_writer.h"
#include "trace_format.h"
#include "vertex_map_coder.h"

namespace d3dmc::enc {

const char* mode_name(Mode mode) {
  switch (mode) {
    case Mode::direct: return "direct";
    case Mode::fixed: return "fixed";
    case Mode::rdo_trilinear: return "rdo-ti";
    case Mode::rdo_trilinear_direct: return "rdo-ti-direct";
    case Mode::rdo: return "rdo";
  }
  return "?";
}

bool parse_mode(const std::string& name, Mode* mode) {
  for (Mode m : {Mode::direct, Mode::fixed, Mode::rdo_trilinear, Mode::rdo_trilinear_direct, Mode::rdo})
    if (name == mode_name(m)) {
      *mode = m;
      return true;
    }
  return false;
}

namespace {

void validate(const std::vector<meshio::Mesh>& frames, const EncoderConfig& config) {
  if (frames.empty()) throw EncodeError("the sequence has no frames");
  if (config.position_bits < 0 || config.position_bits > kMaxPositionBits)
    throw EncodeError("position bits must be 1 to " + std::to_string(kMaxPositionBits) + " (or 0: from lambda)");
  const int max_bits = max_quant_bits(config.tools.any() ? 1 : 0);
  if (config.mv_quant_bits != 0 && (config.mv_quant_bits < kMinQuantBits || config.mv_quant_bits > max_bits))
    throw EncodeError("motion vector quantization must be 5 to " + std::to_string(max_bits) +
                      " bits (or 0: chosen by the encoder)" + (config.tools.any() ? "" : "; up to 15 with coding tools on"));
  if (!(config.lambda >= 0) || !std::isfinite(config.lambda)) throw EncodeError("lambda must be a finite number >= 0");
  if (config.threads < 0) throw EncodeError("the thread count must not be negative");
  if (config.time_scale == 0) throw EncodeError("the time scale must be positive");
  if (config.draco_speed < 0 || config.draco_speed > 10) throw EncodeError("the Draco speed must be 0 to 10");
  if (config.gom_length < 0) throw EncodeError("the GOM length must not be negative");
  if (config.overrides && config.overrides->permutation_mode == IntraOrderMode::edgebreaker_mapped && !config.tools.order_map)
    throw EncodeError("intra_order_mode 4 (the vertex map) needs the order-map tool");
  if (frames.size() > uint64_t(info(SyntaxElement::frame_count).max)) throw EncodeError("too many frames");
  if (!config.mesh_times.empty()) {
    if (config.mesh_times.size() != frames.size())
      throw EncodeError("there are " + std::to_string(config.mesh_times.size()) + " mesh times for " +
                        std::to_string(frames.size()) + " frames");
    for (size_t i = 1; i < frames.size(); ++i)
      if (config.mesh_times[i] <= config.mesh_times[i - 1])
        throw EncodeError("mesh times must increase: frame " + std::to_string(i) + " has time " +
                          std::to_string(config.mesh_times[i]) + " after " + std::to_string(config.mesh_times[i - 1]));
  }
  for (size_t i = 0; i < frames.size(); ++i) {
    const meshio::Mesh& frame = frames[i];
    if (frame.positions.empty()) throw EncodeError("frame " + std::to_string(i) + " has no vertices");
    if (frame.positions.size() > kMaxVertexCount) throw EncodeError("frame " + std::to_string(i) + " has too many vertices");
    if (frame.faces.size() > uint64_t(info(SyntaxElement::face_count).max))
      throw EncodeError("frame " + std::to_string(i) + " has too many faces");
    for (const auto& x : frame.positions)
      for (double v : x)
        if (!std::isfinite(v)) throw EncodeError("frame " + std::to_string(i) + " has a coordinate that is not finite");
    for (const auto& f : frame.faces)
      for (uint32_t v : f)
        if (v >= frame.positions.size()) throw EncodeError("frame " + std::to_string(i) + " has a face index out of range");
  }
}

// A bounding box wider than a double holds (coordinates near -+1.7e308) has no lattice step.
void check_extent(const std::vector<meshio::Mesh>& frames, const Lattice& lattice) {
  if (std::isfinite(lattice.step)) return;
  static constexpr const char* axis_names[] = {"x", "y", "z"};
  for (int c = 0; c < 3; ++c) {
    double lo = frames[0].positions[0][c], hi = lo;
    for (const meshio::Mesh& frame : frames)
      for (const auto& x : frame.positions) {
        lo = std::min(lo, x[c]);
        hi = std::max(hi, x[c]);
      }
    if (!std::isfinite(hi - lo)) {
      char text[160];
      std::snprintf(text, sizeof text, "the %s coordinates run from %.6g to %.6g, a range wider than a double holds",
                    axis_names[c], lo, hi);
      throw EncodeError(text);
    }
  }
  throw EncodeError("the lattice step is not finite");
}

// 8.3.4 mirrored: the fine lattice coordinate of a coarse one.
int32_t intra_position(int32_t coarse, int shift, int position_bits) {
  const int64_t lattice_max = (int64_t{1} << position_bits) - 1;
  return int32_t(std::min<int64_t>((int64_t(coarse) << shift) + ((int64_t{1} << shift) >> 1), lattice_max));
}

// shift: intra_lattice_shift, written in version 1.1 streams (-1: a version 1.0 stream).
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

}  // namespace

int position_bits_for(const EncoderConfig& config) {
  if (config.position_bits > 0) return config.position_bits;
  if (config.mode == Mode::direct || config.mode == Mode::fixed || !(config.lambda > 0)) return 14;
  // Fitted to the RD curves of the shared sequences (horse, fox, faerie) under the KG error.
  // With the intra-shift tool the I-mesh need not pay for a finer lattice: one bit more is
  // measured better (horse-gallop 3-8 % less rate at equal KG, fox and faerie within 2 %).
  const double bits = (config.tools.intra_shift ? 16.0 : 15.0) - 0.73 * std::log2(config.lambda / 2e-5);
  return int(std::lround(std::clamp(bits, 6.0, 20.0)));
}

EncodeResult encode_sequence(const std::vector<meshio::Mesh>& frames, const EncoderConfig& config) {
  validate(frames, config);
  const int position_bits = position_bits_for(config);
  const OutlierReport outliers = config.outliers == OutlierPolicy::keep ? OutlierReport{} : find_outliers(frames);
  if (outliers.any() && config.outliers == OutlierPolicy::refuse)
    throw EncodeError(describe_outliers(outliers) +
                      "; a lattice over it would put the other vertices on a few lattice points");
  const Lattice lattice = Lattice::fit(frames, position_bits, config.outliers == OutlierPolicy::fit ? &outliers : nullptr);
  check_extent(frames, lattice);
  auto mesh_time = [&](size_t i) { return config.mesh_times.empty() ? uint32_t(i) : config.mesh_times[i]; };

  Tracer trace(config.trace);
  // The mesh lattice is enabled when the first frame lies on a grid of its own (so that a stream
  // is version 1.2 only where the tool can serve).
  std::vector<LatticePoint> grid_points;
  const bool lattice_forced = config.overrides && config.overrides->mesh_lattice;
  const bool lattice_enabled =
      config.tools.mesh_lattice && config.mode != Mode::fixed &&
      (lattice_forced || detect_mesh_lattice(frames[0], lattice, &grid_points).has_value());
  // The mesh lattice alone, unused, needs no tool of version 1.1 either.
  CodingTools tools_v1_1 = config.tools;
  tools_v1_1.mesh_lattice = false;
  tools_v1_1.residual_context = false;
  tools_v1_1.residual_prediction = false;
  // The residual tools serve only with spatial prediction (the residuals they code).
  const bool residual_context = config.tools.residual_context && config.tools.spatial_prediction;
  const bool residual_prediction = config.tools.residual_prediction && config.tools.spatial_prediction;
  const int version_minor = std::max(residual_context || residual_prediction ? 3 : lattice_enabled ? 2 : tools_v1_1.any() ? 1 : 0,
                                     config.overrides ? config.overrides->min_version_minor : 0);
  StreamWriter stream(trace, version_minor);
  {
    std::ostringstream text;
    Tracer payload_trace(trace.on() ? &text : nullptr);
    BitWriter writer(stream.next_payload_bit());
    auto element = [&](SyntaxElement se, uint64_t value) {
      payload_trace.element(writer.stream_position(), se, int64_t(value));
      writer.write_bits(value, info(se).bits);
    };
    element(SyntaxElement::frame_count, frames.size());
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
        element(SyntaxElement::reserved_zero_3bits, 0);
      } else if (version_minor >= 2) {
        element(SyntaxElement::mesh_lattice_enabled_flag, lattice_enabled);
        element(SyntaxElement::reserved_zero_5bits, 0);
      } else {
        element(SyntaxElement::reserved_zero_6bits, 0);
      }
    }
    stream.add_unit(UnitType::sequence_header, writer.bytes(), text.str());
  }

  EncodeResult result;
  for (int c = 0; c < 3; ++c) result.lattice_origin[c] = lattice.origin[c];
  result.lattice_step = lattice.step;
  result.position_bits = position_bits;

  const int threads = config.threads > 0 ? config.threads : std::max(1, int(std::thread::hardware_concurrency()));
  ContextTable contexts = initial_contexts();
  FrameHasher hasher;
  metrics::SequenceComparer comparer;
  bool measuring = config.measure_quality;
  std::vector<uint32_t> source_vertex;  // output vertex -> input vertex, for the current GOM
  const std::vector<Triangle>* gom_input_faces = nullptr;
  size_t gom_vertex_count = 0;
  int meshes_in_gom = 0;
  Neighbourhood neighbourhood;  // the GOM's, with spatial prediction
  std::vector<double> grid_lattice;  // rate control: the grid's lambdas in lattice units, for every P-mesh
  for (double lambda : config.lambda_grid) grid_lattice.push_back(lambda * double((int64_t{1} << position_bits) - 1));
  for (size_t i = 0; i < frames.size(); ++i) {
    const meshio::Mesh& input = frames[i];
    const uint64_t start = stream.bytes().size();
    MeshStats stats;
    stats.mesh_index = uint32_t(i);
    LatticeFrame recon;
    recon.mesh_index = uint32_t(i);
    recon.mesh_time = mesh_time(i);
    const bool new_gom = i == 0 || (config.gom_length > 0 && meshes_in_gom >= config.gom_length) ||
                         input.positions.size() != gom_vertex_count || input.faces != *gom_input_faces;
    std::vector<LatticePoint> points(input.positions.size());
    for (size_t v = 0; v < points.size(); ++v) points[v] = lattice.to_lattice(input.positions[v]);
    std::ostringstream text;
    Tracer payload_trace(trace.on() ? &text : nullptr);
    if (new_gom) {
      // The I-mesh on the lattice 2^shift coarser whose J = D + lambda R is least (shift 0 when the
      // intra-shift tool is off), R its payload's bits and D its vertices' error as the RDO measures it.
      const int max_shift = version_minor >= 1 && config.tools.intra_shift && config.mode != Mode::direct &&
                                    config.mode != Mode::fixed
                                ? std::min(3, position_bits - 1)
                                : 0;
      const double lambda_lattice = config.lambda * double((int64_t{1} << position_bits) - 1);
      const double lambda = config.squared_error ? 9.5 * lambda_lattice * lambda_lattice : lambda_lattice;
      IntraCoded intra;
      int shift = 0;
      double best_cost = 0;
      for (int s = 0; s <= max_shift; ++s) {
        std::vector<LatticePoint> coarse = points;
        double distortion = 0;
        for (LatticePoint& p : coarse)
          for (int c = 0; c < 3; ++c) p[c] >>= s;
        for (size_t v = 0; v < points.size(); ++v) {
          double e2 = 0;
          for (int c = 0; c < 3; ++c) {
            const double e = double(intra_position(coarse[v][c], s, position_bits) - points[v][c]);
            e2 += e * e;
          }
          distortion += config.squared_error ? e2 : std::sqrt(e2);
        }
        IntraCoded candidate =
            encode_intra(coarse, input.faces, config.preserve_order, config.draco_speed,
                         config.overrides ? config.overrides->permutation_mode : IntraOrderMode::sequential,
                         config.tools.order_map);
        Tracer silent(nullptr);
        uint64_t ignored = 0;
        const size_t bytes = i_mesh_payload(candidate, uint32_t(i), recon.mesh_time,
                                            uint32_t(candidate.source_vertex.size()), s, 0, silent, &ignored)
                                 .size();
        const double cost = distortion + lambda * 8.0 * double(bytes);
        if (s == 0 || cost < best_cost) {
          best_cost = cost;
          shift = s;
          intra = std::move(candidate);
        }
      }
      const std::vector<uint8_t> payload =
          i_mesh_payload(intra, uint32_t(i), recon.mesh_time, uint32_t(intra.source_vertex.size()),
                         version_minor >= 1 ? shift : -1, stream.next_payload_bit(), payload_trace, &stats.order_bytes);
      stream.add_unit(UnitType::i_mesh, payload, text.str());
      source_vertex = intra.source_vertex;
      recon.positions.resize(source_vertex.size());
      for (size_t v = 0; v < source_vertex.size(); ++v)
        for (int c = 0; c < 3; ++c)
          recon.positions[v][c] = intra_position(points[source_vertex[v]][c] >> shift, shift, position_bits);
      stats.intra_shift = shift;
      recon.faces = std::make_shared<const std::vector<Triangle>>(intra.faces);
      contexts = initial_contexts();  // 9.3.1.2
      hasher.set_connectivity(uint32_t(recon.positions.size()), recon.faces.get());
      if (config.tools.spatial_prediction)  // 8.4.7, once per GOM
        neighbourhood = build_neighbourhood(uint32_t(recon.positions.size()), *recon.faces);
      gom_input_faces = &input.faces;
      gom_vertex_count = input.positions.size();
      meshes_in_gom = 0;
      stats.intra = true;
      stats.order_mode = intra.mode;
      stats.bits_intra = 8.0 * double(intra.draco.size() + stats.order_bytes);
    } else {
      const LatticeFrame& reference = result.reconstruction.back();
      std::vector<LatticePoint> current(source_vertex.size());
      PMeshParams params;
      std::optional<MeshLattice> mesh_lattice;
      if (lattice_enabled) {
        params.lattice_enabled = true;
        MeshLattice forced;
        forced.lattice_max = (int64_t{1} << position_bits) - 1;
        if (lattice_forced) {
          if (config.overrides->mesh_lattice(uint32_t(i), forced.origin, forced.period)) {
            params.lattice_forced = true;
            params.lattice = &*(mesh_lattice = forced);
          }
        } else {
          mesh_lattice = detect_mesh_lattice(input, lattice, &grid_points);
          if (mesh_lattice) params.lattice = &*mesh_lattice;
        }
      }
      const std::vector<LatticePoint>& targets = mesh_lattice && !params.lattice_forced ? grid_points : points;
      for (size_t v = 0; v < source_vertex.size(); ++v) current[v] = targets[source_vertex[v]];
      params.mode = config.mode;
      params.mv_quant_bits = config.mv_quant_bits;
      params.threshold_lattice = config.fixed_threshold > 0 ? config.fixed_threshold / lattice.step : 0;
      params.position_bits = position_bits;
      params.lambda_lattice = config.lambda * double((int64_t{1} << position_bits) - 1);
      params.threads = threads;
      params.time_delta = recon.mesh_time - reference.mesh_time;
      params.mesh_index = uint32_t(i);
      params.overrides = config.overrides;
      if (config.tools.spatial_prediction) params.neighbourhood = &neighbourhood;
      params.temporal_enabled = config.tools.temporal_prediction;
      params.residual_context = residual_context;
      params.residual_prediction = residual_prediction;
      params.max_quant_bits = max_quant_bits(version_minor);
      params.squared_error = config.squared_error;
      if (meshes_in_gom >= 2) params.before_reference = &result.reconstruction[result.reconstruction.size() - 2].positions;
      if (!grid_lattice.empty()) params.lambda_grid = &grid_lattice;
      PMeshCoded coded = encode_p_mesh(reference.positions, current, params, contexts, stream.next_payload_bit(), trace.on());
      stream.add_unit(UnitType::p_mesh, coded.payload, coded.trace);
      recon.positions = std::move(coded.reconstruction);
      recon.faces = reference.faces;
      stats.mv_quant_bits = coded.mv_quant_bits;
      stats.bits_structure = coded.bits_structure;
      stats.bits_modes = coded.bits_modes;
      stats.bits_vectors = coded.bits_vectors;
      stats.bits_header = coded.bits_header;
      stats.leaf_cells = coded.leaf_cells;
      stats.zero_cells = coded.zero_cells;
      for (int m = 0; m < 4; ++m) stats.mode_cells[m] = coded.mode_cells[m];
      stats.temporal_weight = coded.temporal_weight;
      stats.mesh_lattice = coded.mesh_lattice;
      if (!coded.grid.empty()) {
        result.lambda_grid.resize(coded.grid.size());
        for (size_t j = 0; j < coded.grid.size(); ++j) {
          result.lambda_grid[j].bits += coded.grid[j].bits;
          result.lambda_grid[j].distortion += coded.grid[j].distortion;
        }
      }
    }
    ++meshes_in_gom;
    if (config.frame_hash) {
      const Md5Digest digest = hasher.frame_md5(recon);
      std::ostringstream hash_text;
      Tracer hash_trace(trace.on() ? &hash_text : nullptr);
      const uint64_t base = stream.next_payload_bit();
      for (int b = 0; b < kFrameMd5Bytes; ++b)
        hash_trace.element(base + 8 * uint64_t(b), SyntaxElement::frame_md5, digest[b], "[" + std::to_string(b) + "]");
      stream.add_unit(UnitType::frame_hash, std::vector<uint8_t>(digest.begin(), digest.end()), hash_text.str());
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
    if (measuring && original_out.size() != frames[0].positions.size()) measuring = false;
    if (measuring) comparer.add_frame(original_out, reconstructed_out, double(recon.mesh_time) / config.time_scale);
    stats.mean_error = sum / double(recon.positions.size());
    stats.max_error = worst;
    stats.bytes = stream.bytes().size() - start;
    // Everything the mesh's units hold that the categories above do not: framing, headers, hash.
    stats.bits_header = 8.0 * double(stats.bytes) - stats.bits_intra - stats.bits_structure - stats.bits_modes - stats.bits_vectors;
    result.meshes.push_back(stats);
    result.reconstruction.push_back(std::move(recon));
    if (config.progress) config.progress(i + 1, frames.size(), stream.bytes().size());
  }
  stream.add_unit(UnitType::end_of_stream, {}, "");
  result.stream = stream.take();
  result.quality_measured = measuring;
  if (measuring) result.quality = comparer.result();
  return result;
}

double result_bpvf(const EncodeResult& result) {
  double vertex_frames = 0;
  for (const LatticeFrame& f : result.reconstruction) vertex_frames += double(f.positions.size());
  return 8.0 * double(result.stream.size()) / vertex_frames;
}

double result_kbps(const EncodeResult& result, const EncoderConfig& config) {
  const size_t n = result.reconstruction.size();
  if (n < 2) return metrics::kbit_per_second(result.stream.size(), n, double(config.time_scale));
  std::vector<double> seconds(n);
  for (size_t i = 0; i < n; ++i) seconds[i] = double(result.reconstruction[i].mesh_time) / double(config.time_scale);
  return metrics::kbit_per_second(result.stream.size(), seconds);
}

double result_mean_error(const EncodeResult& result) {
  double sum = 0;
  for (const MeshStats& m : result.meshes) sum += m.mean_error;
  return sum / double(result.meshes.size());
}

}  // namespace d3dmc::enc
