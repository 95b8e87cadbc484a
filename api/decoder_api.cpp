// The public decoder API (include/d3dmc/decoder.h) over the normative decoder's unit-by-unit
// decoding.
#include "d3dmc/decoder.h"

#include <deque>
#include <utility>

#include "decoder.h"
#include "levels.h"
#include "md5.h"

namespace d3dmc {
inline namespace api_v1 {

namespace {

// The internal decoder reads a StreamSource; the public API gives a ByteSource.
class SourceAdapter : public dec::StreamSource {
 public:
  explicit SourceAdapter(std::unique_ptr<ByteSource> source) : source_(std::move(source)) {}
  size_t read(uint8_t* buffer, size_t size) override { return source_->read(buffer, size); }
  int64_t bytes_left() const override { return source_->bytes_left(); }

 private:
  std::unique_ptr<ByteSource> source_;
};

Error to_error(const dec::DecodeError& error) {
  return Error(error.what(), dec::error_class_name(error.error_class()), error.unit_index(), error.byte_offset());
}

}  // namespace

Error::Error(const std::string& message, std::string kind, int64_t unit_index, uint64_t byte_offset)
    : std::runtime_error(message), kind_(std::move(kind)), unit_index_(unit_index), byte_offset_(byte_offset) {}

std::string Frame::md5_hex() const {
  Md5Digest digest;
  for (size_t i = 0; i < digest.size(); ++i) digest[i] = md5[i];
  return to_hex(digest);
}

const char* library_version() { return D3DMC_VERSION_STRING; }

struct Decoder::State {
  std::unique_ptr<dec::StreamSource> source;
  dec::DecoderOptions options;
  std::deque<dec::DecodedFrame> ready;
  std::unique_ptr<dec::IncrementalDecoder> decoder;
  StreamInfo info;
  const void* last_faces = nullptr;
  size_t delivered = 0;
  bool ended = false;
  std::unique_ptr<Error> failure;  // after an error, every call repeats it

  // Runs the decoder until `done` holds or the stream ends; errors become Error.
  template <typename Done>
  void run_until(Done done) {
    if (failure) throw *failure;
    try {
      while (!done() && !ended)
        if (!decoder->step()) ended = true;
    } catch (const dec::DecodeError& error) {
      failure.reset(new Error(to_error(error)));
      throw *failure;
    } catch (const Error& error) {
      failure.reset(new Error(error));
      throw;
    } catch (const std::exception& error) {
      failure.reset(new Error(error.what(), "io"));
      throw *failure;
    }
  }
};

Decoder::Decoder(std::unique_ptr<State> state) : state_(std::move(state)) {}
Decoder::Decoder(Decoder&&) noexcept = default;
Decoder& Decoder::operator=(Decoder&&) noexcept = default;
Decoder::~Decoder() = default;

// Builds a Decoder from an internal source (a friend of Decoder).
struct DecoderFactory {
  static Decoder make(std::unique_ptr<dec::StreamSource> source, const DecoderOptions& options);
};

Decoder DecoderFactory::make(std::unique_ptr<dec::StreamSource> source, const DecoderOptions& options) {
  const DecoderLimits* limits = level_limits(options.level);
  if (!limits)
    throw Error("level " + std::to_string(options.level) + " is not a level of clause 10.4 (1 to " +
                    std::to_string(kLevelCount) + ")",
                "settings");
  auto state = std::make_unique<Decoder::State>();
  state->source = std::move(source);
  state->options.check_hashes = options.check_hashes || options.require_hashes;
  state->options.verify = options.require_hashes;
  state->options.compute_md5 = options.compute_md5;
  state->options.start_mesh_index = options.start_mesh_index;
  state->options.limits = *limits;
  Decoder::State* s = state.get();
  state->decoder = std::make_unique<dec::IncrementalDecoder>(
      *state->source, state->options, [s](const dec::DecodedFrame& frame) { s->ready.push_back(frame); });
  state->run_until([s] { return s->decoder->header() != nullptr; });
  const dec::SequenceHeader* header = state->decoder->header();
  if (!header) throw Error("the stream has no sequence_header", "unit_order");
  StreamInfo& info = state->info;
  info.version_minor = header->version_minor;
  info.frame_count = header->frame_count;
  info.position_bits = header->position_bits;
  for (int c = 0; c < 3; ++c) info.lattice_origin[c] = header->lattice_origin[c];
  info.lattice_step = header->lattice_step;
  info.time_scale = header->time_scale;
  info.spatial_prediction = header->spatial_prediction_enabled;
  info.temporal_prediction = header->temporal_prediction_enabled;
  info.mesh_lattice = header->mesh_lattice_enabled;
  return Decoder(std::move(state));
}

Decoder Decoder::open_file(const std::string& path, const DecoderOptions& options) {
  std::unique_ptr<dec::StreamSource> source;
  try {
    source = std::make_unique<dec::FileSource>(path);
  } catch (const std::exception& error) {
    throw Error(error.what(), "io");
  }
  return DecoderFactory::make(std::move(source), options);
}

Decoder Decoder::open_memory(const void* data, size_t size, const DecoderOptions& options) {
  return DecoderFactory::make(std::make_unique<dec::MemorySource>(static_cast<const uint8_t*>(data), size), options);
}

Decoder Decoder::open(std::unique_ptr<ByteSource> source, const DecoderOptions& options) {
  if (!source) throw Error("no byte source given", "settings");
  return DecoderFactory::make(std::make_unique<SourceAdapter>(std::move(source)), options);
}

const StreamInfo& Decoder::info() const { return state_->info; }

size_t Decoder::frames_decoded() const { return state_->delivered; }

bool Decoder::next(Frame* frame) {
  State& s = *state_;
  s.run_until([&s] { return !s.ready.empty(); });
  if (s.ready.empty()) return false;
  dec::DecodedFrame decoded = std::move(s.ready.front());
  s.ready.pop_front();
  frame->index = decoded.frame.mesh_index;
  frame->time = decoded.frame.mesh_time;
  frame->intra = s.delivered == 0 || decoded.frame.faces.get() != s.last_faces;
  s.last_faces = decoded.frame.faces.get();
  frame->lattice = std::move(decoded.frame.positions);
  frame->faces = std::move(decoded.frame.faces);
  frame->hash_checked = decoded.hash == dec::HashCheck::match;
  const bool have_md5 = decoded.hash == dec::HashCheck::match || s.options.compute_md5;
  for (size_t i = 0; i < frame->md5.size(); ++i) frame->md5[i] = have_md5 ? decoded.md5[i] : 0;
  ++s.delivered;
  return true;
}

std::vector<float> Decoder::positions_float(const Frame& frame) const {
  const StreamInfo& info = state_->info;
  std::vector<float> xyz(frame.lattice.size() * 3);
  for (size_t i = 0; i < frame.lattice.size(); ++i)
    for (int c = 0; c < 3; ++c)
      xyz[3 * i + c] = float(info.lattice_origin[c] + info.lattice_step * frame.lattice[i][c]);
  return xyz;
}

std::vector<double> Decoder::positions_double(const Frame& frame) const {
  const StreamInfo& info = state_->info;
  std::vector<double> xyz(frame.lattice.size() * 3);
  for (size_t i = 0; i < frame.lattice.size(); ++i)
    for (int c = 0; c < 3; ++c) xyz[3 * i + c] = info.lattice_origin[c] + info.lattice_step * frame.lattice[i][c];
  return xyz;
}

}  // namespace api_v1
}  // namespace d3dmc
