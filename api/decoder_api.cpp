// The public decoder API (include/d3dmc/decoder.h) over the normative decoder's unit-by-unit
// decoding.
#include "d3dmc/decoder.h"

#include <algorithm>
#include <cstring>
#include <deque>
#include <utility>

#include "decoder.h"
#include "levels.h"
#include "md5.h"
#include "syntax.h"

static_assert(D3DMC_STREAM_VERSION_MAJOR == d3dmc::kVersionMajor && D3DMC_STREAM_VERSION_MINOR_MAX == d3dmc::kVersionMinor,
              "d3dmc/version.h names the stream versions the codec reads and writes");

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

dec::DecoderOptions internal_options(const DecoderOptions& options) {
  const DecoderLimits* limits = level_limits(options.level);
  if (!limits)
    throw Error("level " + std::to_string(options.level) + " is not a level of clause 10.4 (1 to " +
                    std::to_string(kLevelCount) + ")",
                "settings");
  dec::DecoderOptions out;
  out.check_hashes = options.check_hashes || options.require_hashes;
  out.verify = options.require_hashes;
  out.compute_md5 = options.compute_md5;
  out.start_mesh_index = options.start_mesh_index;
  out.limits = *limits;
  return out;
}

StreamInfo info_of(const dec::SequenceHeader& header) {
  StreamInfo info;
  info.version_minor = header.version_minor;
  info.frame_count = header.frame_count;
  info.position_bits = header.position_bits;
  for (int c = 0; c < 3; ++c) info.lattice_origin[c] = header.lattice_origin[c];
  info.lattice_step = header.lattice_step;
  info.time_scale = header.time_scale;
  info.spatial_prediction = header.spatial_prediction_enabled;
  info.temporal_prediction = header.temporal_prediction_enabled;
  info.mesh_lattice = header.mesh_lattice_enabled;
  info.residual_contexts = header.residual_context_enabled;
  info.residual_prediction = header.residual_prediction_enabled;
  info.affine_prediction = header.affine_prediction_enabled;
  info.affine_key_geometry = header.affine_key_geometry;
  info.texcoords = header.texcoord_enabled;
  return info;
}

// A decoded frame as the API gives it; *last_faces and *delivered follow the frames delivered.
void to_frame(dec::DecodedFrame&& decoded, const dec::DecoderOptions& options, const void** last_faces,
              size_t* delivered, Frame* frame) {
  frame->index = decoded.frame.mesh_index;
  frame->time = decoded.frame.mesh_time;
  frame->intra = *delivered == 0 || decoded.frame.faces.get() != *last_faces;
  *last_faces = decoded.frame.faces.get();
  if (!decoded.frame.texcoords) {
    frame->texcoords = nullptr;
  } else if (!frame->texcoords || frame->intra) {  // once per GOM: the frames share them
    auto t = std::make_shared<TexCoords>();
    const TexCoordSet& set = *decoded.frame.texcoords;
    t->bits = set.bits;
    t->origin[0] = set.origin[0];
    t->origin[1] = set.origin[1];
    t->step = set.step;
    t->values = set.values;
    t->corners = set.corners;
    t->uv.resize(set.values.size());
    for (size_t i = 0; i < set.values.size(); ++i)
      for (int c = 0; c < 2; ++c) t->uv[i][c] = set.origin[c] + set.step * set.values[i][c];
    frame->texcoords = std::move(t);
  }
  frame->lattice = std::move(decoded.frame.positions);
  frame->faces = std::move(decoded.frame.faces);
  frame->hash_checked = decoded.hash == dec::HashCheck::match;
  const bool have_md5 = decoded.hash == dec::HashCheck::match || options.compute_md5;
  for (size_t i = 0; i < frame->md5.size(); ++i) frame->md5[i] = have_md5 ? decoded.md5[i] : 0;
  ++*delivered;
}

template <typename Real>
std::vector<Real> positions_of(const StreamInfo& info, const Frame& frame) {
  std::vector<Real> xyz(frame.lattice.size() * 3);
  for (size_t i = 0; i < frame.lattice.size(); ++i)
    for (int c = 0; c < 3; ++c) xyz[3 * i + c] = Real(info.lattice_origin[c] + info.lattice_step * frame.lattice[i][c]);
  return xyz;
}

// The bytes fed to a PushDecoder, read by the decoder only once a whole unit is there.
class PushBuffer : public dec::StreamSource {
 public:
  size_t read(uint8_t* buffer, size_t size) override {
    const size_t n = std::min(size, available());
    std::memcpy(buffer, data_.data() + at_, n);
    at_ += n;
    if (at_ == data_.size()) {
      data_.clear();
      at_ = 0;
    } else if (at_ > (size_t(1) << 16) && at_ > data_.size() / 2) {
      data_.erase(data_.begin(), data_.begin() + std::ptrdiff_t(at_));
      at_ = 0;
    }
    return n;
  }
  int64_t bytes_left() const override { return ended ? int64_t(available()) : -1; }
  void append(const void* data, size_t size) {
    const uint8_t* p = static_cast<const uint8_t*>(data);
    data_.insert(data_.end(), p, p + size);
  }
  size_t available() const { return data_.size() - at_; }
  const uint8_t* peek() const { return data_.data() + at_; }
  bool ended = false;

 private:
  std::vector<uint8_t> data_;
  size_t at_ = 0;
};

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
  auto state = std::make_unique<Decoder::State>();
  state->options = internal_options(options);
  state->source = std::move(source);
  Decoder::State* s = state.get();
  state->decoder = std::make_unique<dec::IncrementalDecoder>(
      *state->source, state->options, [s](const dec::DecodedFrame& frame) { s->ready.push_back(frame); });
  state->run_until([s] { return s->decoder->header() != nullptr; });
  const dec::SequenceHeader* header = state->decoder->header();
  if (!header) throw Error("the stream has no sequence_header", "unit_order");
  state->info = info_of(*header);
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
  to_frame(std::move(decoded), s.options, &s.last_faces, &s.delivered, frame);
  return true;
}

std::vector<float> Decoder::positions_float(const Frame& frame) const { return positions_of<float>(state_->info, frame); }

std::vector<double> Decoder::positions_double(const Frame& frame) const {
  return positions_of<double>(state_->info, frame);
}

struct PushDecoder::State {
  PushBuffer buffer;
  dec::DecoderOptions options;
  std::deque<dec::DecodedFrame> ready;
  std::unique_ptr<dec::IncrementalDecoder> decoder;
  StreamInfo info;
  bool have_info = false;
  bool started = false;  // the stream header (magic, version) is read
  int version_minor = 0;  // the stream's, once started
  bool ended = false;    // the decoder has passed the end-of-stream checks
  const void* last_faces = nullptr;
  size_t delivered = 0;
  std::unique_ptr<Error> failure;

  // Whether the decoder's next step has every byte it reads (or the input has ended, or the
  // bytes there already show an error).
  bool can_step() const {
    const size_t n = buffer.available();
    if (buffer.ended) return true;
    if (!started) {
      if (n >= 4 && (buffer.peek()[0] != 'D' || buffer.peek()[1] != '3' || buffer.peek()[2] != 'M' || buffer.peek()[3] != 'C'))
        return true;  // not a stream: said at once
      return n >= 6;
    }
    if (n < 2) return false;
    const uint8_t* h = buffer.peek();
    uint64_t unit_size = 0;
    int size_bytes = 0;
    const UnitSizeCode code = parse_unit_size(h + 1, n - 1, version_minor, &unit_size, &size_bytes);
    if (code == UnitSizeCode::incomplete) return false;
    if (code != UnitSizeCode::ok) return true;  // refused as soon as it is read
    if (unit_size > uint64_t(::d3dmc::info(SyntaxElement::unit_size).max) || unit_size > options.limits.max_unit_bytes)
      return true;  // refused before its payload is read
    return n >= size_t(1 + size_bytes) + size_t(unit_size) + size_t(kUnitTrailerBytes);
  }

  // One step of the decoder, when it can take one; false when it cannot.
  bool step() {
    if (failure) throw *failure;
    if (ended || !can_step()) return false;
    if (!started && buffer.available() >= 6) version_minor = buffer.peek()[5];
    try {
      if (!decoder->step()) ended = true;
      started = true;
    } catch (const dec::DecodeError& error) {
      failure.reset(new Error(to_error(error)));
      throw *failure;
    } catch (const std::exception& error) {
      failure.reset(new Error(error.what(), "io"));
      throw *failure;
    }
    if (!have_info && decoder->header()) {
      info = info_of(*decoder->header());
      have_info = true;
    }
    return true;
  }
};

PushDecoder::PushDecoder(const DecoderOptions& options) : state_(std::make_unique<State>()) {
  State* s = state_.get();
  s->options = internal_options(options);
  s->decoder = std::make_unique<dec::IncrementalDecoder>(
      s->buffer, s->options, [s](const dec::DecodedFrame& frame) { s->ready.push_back(frame); });
}

PushDecoder::PushDecoder(PushDecoder&&) noexcept = default;
PushDecoder& PushDecoder::operator=(PushDecoder&&) noexcept = default;
PushDecoder::~PushDecoder() = default;

void PushDecoder::feed(const void* data, size_t size) {
  State& s = *state_;
  if (s.failure) throw *s.failure;
  if (s.buffer.ended) throw Error("feed() after end_of_input()", "settings");
  if (size > 0 && !data) throw Error("feed(): no data given", "settings");
  s.buffer.append(data, size);
}

void PushDecoder::end_of_input() { state_->buffer.ended = true; }

const StreamInfo* PushDecoder::info() {
  State& s = *state_;
  while (!s.have_info && s.step()) {
  }
  return s.have_info ? &s.info : nullptr;
}

PushDecoder::Status PushDecoder::next(Frame* frame) {
  State& s = *state_;
  while (s.ready.empty())
    if (!s.step()) {
      if (s.failure) throw *s.failure;
      return s.ended ? Status::end : Status::need_data;
    }
  dec::DecodedFrame decoded = std::move(s.ready.front());
  s.ready.pop_front();
  to_frame(std::move(decoded), s.options, &s.last_faces, &s.delivered, frame);
  return Status::frame;
}

size_t PushDecoder::frames_decoded() const { return state_->delivered; }

size_t PushDecoder::bytes_buffered() const { return state_->buffer.available(); }

std::vector<float> PushDecoder::positions_float(const Frame& frame) const { return positions_of<float>(state_->info, frame); }

std::vector<double> PushDecoder::positions_double(const Frame& frame) const {
  return positions_of<double>(state_->info, frame);
}

}  // namespace api_v1
}  // namespace d3dmc
