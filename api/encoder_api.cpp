// The public encoder API (include/d3dmc/encoder.h) over the informative encoder.
#include "d3dmc/encoder.h"

#include <cmath>
#include <utility>

#include "encoder.h"

namespace d3dmc {
inline namespace api_v1 {

struct Encoder::State {
  enc::EncoderConfig config;
  std::vector<meshio::Mesh> frames;
  std::vector<uint32_t> times;
  bool timed = false;
  // Frame by frame (begin): the encoder, and the bytes it has completed that were not taken.
  std::unique_ptr<enc::SequenceEncoder> streaming;
  std::vector<uint8_t> output;
  size_t streamed = 0;

  size_t count() const { return streaming ? streamed : frames.size(); }

  template <typename Real>
  void add(const Real* xyz, size_t vertex_count, const uint32_t* triangles, size_t triangle_count) {
    const std::string where = "frame " + std::to_string(count());
    if (vertex_count == 0) throw Error(where + " has no vertices", "input");
    if (!xyz || (triangle_count > 0 && !triangles)) throw Error(where + ": a null array", "input");
    meshio::Mesh mesh;
    mesh.positions.resize(vertex_count);
    for (size_t i = 0; i < vertex_count; ++i)
      for (int c = 0; c < 3; ++c) {
        const double v = double(xyz[3 * i + c]);
        if (!std::isfinite(v))
          throw Error(where + ": vertex " + std::to_string(i) + " has a coordinate that is not finite", "input");
        mesh.positions[i][c] = v;
      }
    mesh.faces.resize(triangle_count);
    for (size_t f = 0; f < triangle_count; ++f)
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = triangles[3 * f + k];
        if (v >= vertex_count)
          throw Error(where + ": triangle " + std::to_string(f) + " has vertex index " + std::to_string(v) + " of " +
                          std::to_string(vertex_count) + " vertices",
                      "input");
        mesh.faces[f][k] = v;
      }
    if (!streaming) {
      frames.push_back(std::move(mesh));
      return;
    }
    try {
      if (timed) streaming->push(std::move(mesh), times.back());
      else streaming->push(std::move(mesh));
    } catch (const enc::EncodeError& error) {
      throw Error(error.what(), "input");
    }
    ++streamed;
  }

  template <typename Real>
  void add_timed(const Real* xyz, size_t vertex_count, const uint32_t* triangles, size_t triangle_count, uint32_t time) {
    check_timing(true);
    if (!times.empty() && time <= times.back())
      throw Error("frame " + std::to_string(count()) + " has time " + std::to_string(time) +
                      ", not after the previous frame's " + std::to_string(times.back()),
                  "input");
    times.push_back(time);
    try {
      add(xyz, vertex_count, triangles, triangle_count);
    } catch (...) {
      times.pop_back();
      throw;
    }
  }

  void check_timing(bool with_time) {
    if (count() > 0 && with_time != timed)
      throw Error("frame " + std::to_string(count()) + (with_time ? " has a time" : " has no time") +
                      ": give every frame a time, or none",
                  "input");
    timed = with_time;
  }

  void take(std::vector<uint8_t>* out) {
    if (out->empty()) out->swap(output);
    else out->insert(out->end(), output.begin(), output.end());
    output.clear();
  }
};

Encoder::Encoder(const EncoderSettings& settings) : state_(std::make_unique<State>()) {
  enc::EncoderConfig& config = state_->config;
  if (!enc::parse_mode(settings.mode, &config.mode))
    throw Error("mode is rdo, rdo-ti, rdo-ti-direct, fixed or direct, not '" + settings.mode + "'", "settings");
  std::string error;
  if (!enc::parse_tools(settings.tools, &config.tools, &error)) throw Error("tools: " + error, "settings");
  if (!(settings.lambda >= 0) || !std::isfinite(settings.lambda))
    throw Error("lambda must be a finite number >= 0", "settings");
  if (settings.position_bits < 0 || settings.position_bits > kMaxPositionBits)
    throw Error("position_bits must be 1 to " + std::to_string(kMaxPositionBits) + ", or 0 (from lambda)", "settings");
  const int max_bits = config.tools.any() ? kMaxQuantBitsV1_1 : kMaxQuantBits;
  if (settings.motion_bits != 0 && (settings.motion_bits < kMinQuantBits || settings.motion_bits > max_bits))
    throw Error("motion_bits must be " + std::to_string(kMinQuantBits) + " to " + std::to_string(max_bits) +
                    " with these tools, or 0 (searched)",
                "settings");
  if (settings.gom_length < 0) throw Error("gom_length must not be negative", "settings");
  if (settings.time_scale == 0) throw Error("time_scale must be positive", "settings");
  if (settings.threads < 0) throw Error("threads must not be negative", "settings");
  config.lambda = settings.lambda;
  config.position_bits = settings.position_bits;
  config.mv_quant_bits = settings.motion_bits;
  config.gom_length = settings.gom_length;
  config.intra_switch = settings.intra_switch;
  config.preserve_order = settings.preserve_order;
  config.time_scale = settings.time_scale;
  config.frame_hash = settings.frame_hash;
  config.threads = settings.threads;
  config.measure_quality = false;
}

Encoder::Encoder(Encoder&&) noexcept = default;
Encoder& Encoder::operator=(Encoder&&) noexcept = default;
Encoder::~Encoder() = default;

void Encoder::add_frame(const double* xyz, size_t vertex_count, const uint32_t* triangles, size_t triangle_count) {
  state_->check_timing(false);
  state_->add(xyz, vertex_count, triangles, triangle_count);
}

void Encoder::add_frame(const float* xyz, size_t vertex_count, const uint32_t* triangles, size_t triangle_count) {
  state_->check_timing(false);
  state_->add(xyz, vertex_count, triangles, triangle_count);
}

void Encoder::add_frame(const double* xyz, size_t vertex_count, const uint32_t* triangles, size_t triangle_count,
                        uint32_t time) {
  state_->add_timed(xyz, vertex_count, triangles, triangle_count, time);
}

void Encoder::add_frame(const float* xyz, size_t vertex_count, const uint32_t* triangles, size_t triangle_count,
                        uint32_t time) {
  state_->add_timed(xyz, vertex_count, triangles, triangle_count, time);
}

size_t Encoder::frame_count() const { return state_->count(); }

void Encoder::begin(size_t frame_count, const double box_min[3], const double box_max[3]) {
  State& s = *state_;
  if (s.count() > 0 || s.streaming) throw Error("begin() comes before the first frame", "settings");
  if (!box_min || !box_max) throw Error("begin(): a null box", "settings");
  try {
    const enc::SequenceLayout layout = enc::declared_layout(frame_count, box_min, box_max, s.config);
    enc::EncodeOutput output;
    output.bytes = [&s](const std::vector<uint8_t>& bytes) { s.output.insert(s.output.end(), bytes.begin(), bytes.end()); };
    output.reconstruction = [](const LatticeFrame&) {};  // not kept
    s.streaming = std::make_unique<enc::SequenceEncoder>(s.config, layout, std::move(output));
  } catch (const enc::EncodeError& error) {
    throw Error(std::string("begin(): ") + error.what(), "settings");
  }
  s.streamed = 0;
}

std::vector<uint8_t> Encoder::take_output() {
  std::vector<uint8_t> out;
  state_->take(&out);
  return out;
}

std::vector<uint8_t> Encoder::finish(EncodeSummary* summary) {
  State& s = *state_;
  if (s.count() == 0) throw Error("no frames were added", "input");
  enc::EncoderConfig config = s.config;
  config.mesh_times = s.times;
  enc::EncodeResult result;
  try {
    if (s.streaming) {
      result = s.streaming->finish();
      s.take(&result.stream);
      s.streaming.reset();
      s.streamed = 0;
    } else {
      result = enc::encode_sequence(s.frames, config);
    }
  } catch (const enc::EncodeError& error) {
    throw Error(error.what(), "input");
  }
  if (summary) {
    summary->bytes = result.stream_bytes;
    summary->bits_per_vertex_frame = enc::result_bpvf(result);
    summary->position_bits = result.position_bits;
    for (int c = 0; c < 3; ++c) summary->lattice_origin[c] = result.lattice_origin[c];
    summary->lattice_step = result.lattice_step;
  }
  s.frames.clear();
  s.times.clear();
  s.timed = false;
  return std::move(result.stream);
}

}  // namespace api_v1
}  // namespace d3dmc
