#include "point_runner.h"

#include <cmath>
#include <ctime>
#include <stdexcept>

#include "baselines.h"
#include "connectivity_check.h"
#include "decoder.h"
#include "encoder.h"

namespace d3dmc::eval {

namespace {

// Encode and decode times are CPU time of the thread that runs the point (each point's encoder and
// decoder run single-threaded): what the other points, or other programs, take of the machine
// while it runs is not counted, as wall time would count it on a loaded machine.
struct Clock {
  using time_point = double;
  static double now() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
  }
};

double seconds_since(Clock::time_point start) { return Clock::now() - start; }

// A stream that decodes faster than this is decoded again until the decodes add up to it, and
// its decode time is their mean: a single decode of a few milliseconds is mostly timer and
// scheduling noise.
constexpr double kMinDecodeSeconds = 0.05;

// The mean time of decode() over the first decode (first_seconds) and as many more as needed.
template <class Decode>
double mean_decode_seconds(double first_seconds, Decode&& decode) {
  double total = first_seconds;
  int runs = 1;
  while (total < kMinDecodeSeconds && runs < 1000) {
    const Clock::time_point start = Clock::now();
    decode();
    total += seconds_since(start);
    ++runs;
  }
  return total / runs;
}

struct Coded {
  std::string tools;  // d3dmc: the coding tools used, as enc::tools_text writes them
  uint64_t bytes = 0;
  std::vector<metrics::Positions> reconstruction;
  double encode_s = 0, decode_s = 0;
};

[[noreturn]] void mismatch(const std::string& what, size_t frame) {
  throw std::runtime_error("the decoder's output differs from the encoder's reconstruction: " + what + " of frame " +
                           std::to_string(frame));
}

Coded run_d3dmc(const LoadedSequence& sequence, const CtcConfig& config, double knob_value, double fps) {
  enc::EncoderConfig ec;
  enc::parse_mode(config.mode, &ec.mode);
  ec.threads = 1;  // the sweep runs one point per core
  ec.measure_quality = false;
  ec.frame_hash = config.param("frame_hash", 0) != 0;
  ec.position_bits = int(config.param("position_bits", ec.position_bits));
  ec.mv_quant_bits = int(config.param("qbits", 0));
  ec.lambda = config.param("lambda", ec.lambda);
  ec.fixed_threshold = config.param("threshold", 0);
  ec.gom_length = int(config.param("gom", 0));
  // As d3dmc-enc codes by default: each I-mesh at the smaller of Draco's speeds 0 and 2.
  ec.draco_speed = int(config.param("draco_speed", enc::kDracoSpeedSmallest));
  ec.squared_error = config.param("squared_error", ec.squared_error ? 1 : 0) != 0;
  std::string tools_error;
  if (!config.tools.empty() && !enc::parse_tools(config.tools, &ec.tools, &tools_error))
    throw std::runtime_error("tools = " + config.tools + ": " + tools_error);
  if (config.knob == "lambda") ec.lambda = knob_value;
  else if (config.knob == "qbits") ec.mv_quant_bits = int(knob_value);
  else if (config.knob == "threshold") ec.fixed_threshold = knob_value;
  // Frame n at n / fps: ticks of a second, or of a millisecond for a fractional frame rate.
  const bool whole_fps = fps == std::floor(fps);
  ec.time_scale = uint32_t(whole_fps ? fps : std::round(fps * 1000));
  if (!whole_fps)
    for (size_t n = 0; n < sequence.frames.size(); ++n) ec.mesh_times.push_back(uint32_t(n * 1000));

  Coded out;
  out.tools = enc::tools_text(ec.tools);
  const Clock::time_point encode_start = Clock::now();
  const enc::EncodeResult result = enc::encode_sequence(sequence.frames, ec);
  out.encode_s = seconds_since(encode_start);
  out.bytes = result.stream.size();

  dec::DecoderOptions options;
  options.compute_md5 = false;
  options.verify = ec.frame_hash;
  std::vector<LatticeFrame> decoded;
  const Clock::time_point decode_start = Clock::now();
  const dec::SequenceHeader header = dec::decode_stream(result.stream.data(), result.stream.size(), options,
                                                        [&](const dec::DecodedFrame& f) { decoded.push_back(f.frame); });
  out.decode_s = mean_decode_seconds(seconds_since(decode_start), [&]() {
    dec::decode_stream(result.stream.data(), result.stream.size(), options, [](const dec::DecodedFrame&) {});
  });

  if (decoded.size() != result.reconstruction.size())
    throw std::runtime_error("the decoder output " + std::to_string(decoded.size()) + " frames, the encoder " +
                             std::to_string(result.reconstruction.size()));
  for (size_t n = 0; n < decoded.size(); ++n) {
    const LatticeFrame& d = decoded[n];
    const LatticeFrame& e = result.reconstruction[n];
    if (d.positions != e.positions) mismatch("the positions", n);
    if (!d.faces || !e.faces || *d.faces != *e.faces) mismatch("the triangles", n);
    if (d.mesh_index != e.mesh_index || d.mesh_time != e.mesh_time) mismatch("the index or time", n);
  }
  out.reconstruction.reserve(decoded.size());
  for (const LatticeFrame& f : decoded) {
    metrics::Positions positions(f.positions.size());
    for (size_t v = 0; v < positions.size(); ++v)
      for (int c = 0; c < 3; ++c)
        positions[v][c] = header.lattice_origin[c] + header.lattice_step * double(f.positions[v][c]);
    out.reconstruction.push_back(std::move(positions));
  }
  return out;
}

void require_fixed_connectivity(const LoadedSequence& sequence) {
  const meshio::Mesh& first = sequence.frames.at(0);
  for (size_t n = 1; n < sequence.frames.size(); ++n)
    if (sequence.frames[n].positions.size() != first.positions.size() || sequence.frames[n].faces != first.faces)
      throw std::runtime_error("the baselines need one connectivity for all frames; frame " + std::to_string(n) +
                               " has another");
}

Coded run_baseline(const LoadedSequence& sequence, const CtcConfig& config, double knob_value, double fps) {
  require_fixed_connectivity(sequence);
  const int qbits = int(knob_value);
  std::vector<uint8_t> stream;
  BaselineDecoded decoded;
  Coded out;
  const Clock::time_point encode_start = Clock::now();
  switch (config.codec) {
    case Codec::draco_static:
      stream = encode_draco_static(sequence.frames, qbits, int(config.param("speed", 5)));
      break;
    case Codec::draco_keyframe:
      stream = encode_draco_keyframe(sequence.frames, qbits, int(config.param("speed", 5)),
                                     int(config.param("group", 85)), fps);
      break;
    case Codec::meshopt:
      stream = encode_meshopt(sequence.frames, qbits, int(config.param("level", 9)));
      break;
    case Codec::zlib_delta:
      stream = encode_zlib_delta(sequence.frames, qbits, int(config.param("level", 9)));
      break;
    case Codec::d3dmc:
      throw std::logic_error("d3dmc is not a baseline");
  }
  out.encode_s = seconds_since(encode_start);
  out.bytes = stream.size();

  auto decode = [&]() {
    switch (config.codec) {
      case Codec::draco_static: return decode_draco_static(stream);
      case Codec::draco_keyframe: return decode_draco_keyframe(stream);
      case Codec::meshopt: return decode_meshopt(stream);
      case Codec::zlib_delta: return decode_zlib_delta(stream);
      case Codec::d3dmc: break;
    }
    throw std::logic_error("d3dmc is not a baseline");
  };
  const Clock::time_point decode_start = Clock::now();
  decoded = decode();
  out.decode_s = mean_decode_seconds(seconds_since(decode_start), decode);

  const size_t vertex_count = sequence.frames[0].positions.size();
  if (decoded.frames.size() != sequence.frames.size())
    throw std::runtime_error("the decoder output " + std::to_string(decoded.frames.size()) + " frames of " +
                             std::to_string(sequence.frames.size()));
  for (size_t n = 0; n < decoded.frames.size(); ++n)
    if (decoded.frames[n].size() != vertex_count)
      throw std::runtime_error("decoded frame " + std::to_string(n) + " has " + std::to_string(decoded.frames[n].size()) +
                               " vertices, not " + std::to_string(vertex_count));
  if (!same_triangles(decoded.faces, sequence.frames[0].faces))
    throw std::runtime_error("the decoded triangles are not the input's");
  out.reconstruction = std::move(decoded.frames);
  return out;
}

}  // namespace

LoadedSequence load_sequence(const CtcSequence& sequence, double fps) {
  std::vector<std::string> files = meshio::list_sequence(sequence.path);
  if (files.empty()) throw std::runtime_error("sequence " + sequence.name + ": no frames in " + sequence.path);
  if (sequence.max_frames > 0 && files.size() > sequence.max_frames) files.resize(sequence.max_frames);
  LoadedSequence out;
  out.name = sequence.name;
  for (const std::string& file : files) out.frames.push_back(meshio::read_mesh(file));
  for (const meshio::Mesh& m : out.frames) out.originals.push_back(m.positions);
  out.times = metrics::even_times(out.frames.size(), fps);
  return out;
}

double PointResult::value(const std::string& column) const {
  if (column == "d_m") return d_m;
  if (column == "D_A") return d_a;
  if (column == "hausdorff") return hausdorff;
  if (column == "kg") return kg;
  if (column == "rmse") return rmse;
  if (column == "bpvf") return bpvf;
  if (column == "kbps") return kbps;
  if (column == "bytes") return double(bytes);
  throw std::invalid_argument("no column " + column);
}

PointResult run_point(const LoadedSequence& sequence, const CtcConfig& config, size_t point_index, double fps) {
  const double knob_value = config.point_values.at(point_index);
  const Coded coded = config.codec == Codec::d3dmc ? run_d3dmc(sequence, config, knob_value, fps)
                                                   : run_baseline(sequence, config, knob_value, fps);
  if (coded.reconstruction.size() != sequence.originals.size())
    throw std::runtime_error("the reconstruction has another frame count than the input");
  const metrics::SequenceMetrics m = metrics::compare_sequences(sequence.originals, coded.reconstruction, sequence.times);
  PointResult r;
  r.sequence = sequence.name;
  r.config = config.name;
  r.tools = coded.tools;
  r.point = config.point_name(point_index);
  r.frames = sequence.frames.size();
  r.vertices = sequence.frames[0].positions.size();
  r.bytes = coded.bytes;
  r.bpvf = metrics::bits_per_vertex_per_frame(coded.bytes, r.vertices, r.frames);
  r.kbps = metrics::kbit_per_second(coded.bytes, r.frames, fps);
  r.d_m = m.mean_distance;
  r.d_a = m.area_normalized;
  r.hausdorff = m.hausdorff;
  r.kg = m.karni_gotsman;
  r.rmse = m.rmse;
  r.encode_s = coded.encode_s;
  r.decode_s = coded.decode_s;
  return r;
}

}  // namespace d3dmc::eval
