// d3dmc decoder library: open a stream, read its header, then pull its frames one at a time.
//
//   d3dmc::Decoder decoder = d3dmc::Decoder::open_file("anim.d3dmc");
//   const d3dmc::StreamInfo& info = decoder.info();   // lattice, counts, time scale
//   d3dmc::Frame frame;
//   while (decoder.next(&frame)) {
//     std::vector<float> xyz = decoder.positions_float(frame);
//     ...
//   }
//
// The stream is read unit by unit from its source as frames are pulled, so memory does not grow
// with the number of frames; a source that blocks until bytes arrive (a pipe, a socket) decodes
// frames as they come. Every error is a d3dmc::Error naming the unit, the byte offset and the
// error class of the specification; after one the decoder delivers nothing more.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "d3dmc/version.h"

namespace d3dmc {
inline namespace api_v1 {

// The stream header: what is known before the first frame.
struct StreamInfo {
  int version_major = 1;
  int version_minor = 0;
  uint32_t frame_count = 0;
  int position_bits = 0;                  // lattice resolution
  double lattice_origin[3] = {0, 0, 0};   // a position is lattice_origin + lattice_step * lattice
  double lattice_step = 1;
  uint32_t time_scale = 1;                // mesh time ticks per second
  bool spatial_prediction = false;        // coding tools the stream enables (versions 1.1, 1.2)
  bool temporal_prediction = false;
  bool mesh_lattice = false;
  bool residual_contexts = false;         // version 1.3
  bool residual_prediction = false;
  bool affine_prediction = false;         // version 1.4 (version 1.5 adds no flag: its P-mesh header)
  bool affine_key_geometry = false;       // version 1.7: the affine fits on the GOM's I-mesh positions
  bool texcoords = false;                 // version 1.8: the I-meshes carry texture coordinates
};

// The texture coordinates of a GOM (version 1.8), per face corner: corner k of face f has
// uv[ corners[ f ][ k ] ]; the integer values on their lattice (clause 8.3.5) are `values`.
struct TexCoords {
  std::vector<std::array<double, 2>> uv;       // texcoord_origin + texcoord_step * value
  std::vector<std::array<int32_t, 2>> values;  // the lattice values of the canonical output
  std::vector<std::array<uint32_t, 3>> corners;
  int bits = 0;
  double origin[2] = {0, 0};
  double step = 1;
};

// One decoded frame. Connectivity is shared by the frames of a group of meshes (GOM): a frame
// whose `intra` is set starts a new GOM and may have other faces and vertex counts.
struct Frame {
  uint32_t index = 0;  // mesh_index, 0 .. frame_count - 1 (from the starting I-mesh on)
  uint32_t time = 0;   // mesh_time in ticks of StreamInfo::time_scale
  bool intra = false;
  std::vector<std::array<int32_t, 3>> lattice;                    // positions on the lattice
  std::shared_ptr<const std::vector<std::array<uint32_t, 3>>> faces;  // triangles, vertex indices
  std::shared_ptr<const TexCoords> texcoords;  // null where the GOM carries none (shared like faces)
  bool hash_checked = false;   // the stream's frame_md5 was compared with the frame (and matched)
  std::array<uint8_t, 16> md5{};  // MD5 of the frame's canonical record (clause 8.6), when computed

  size_t vertex_count() const { return lattice.size(); }
  size_t face_count() const { return faces ? faces->size() : 0; }
  std::string md5_hex() const;
};

// A stream that does not decode (corrupt, truncated, non-conforming, beyond the limits) or a
// source that cannot be read. kind() is the error class of the specification ("crc_mismatch",
// "truncated", ...) or "io" for a read error.
class Error : public std::runtime_error {
 public:
  Error(const std::string& message, std::string kind, int64_t unit_index = -1, uint64_t byte_offset = 0);
  const std::string& kind() const { return kind_; }
  int64_t unit_index() const { return unit_index_; }  // -1: before the first unit, or not in a unit
  uint64_t byte_offset() const { return byte_offset_; }

 private:
  std::string kind_;
  int64_t unit_index_;
  uint64_t byte_offset_;
};

// Where the stream's bytes come from.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // Copies up to `size` next bytes to `buffer` and returns how many; fewer only at the end of
  // the stream (it may block until they arrive). Throw to report a read error.
  virtual size_t read(uint8_t* buffer, size_t size) = 0;
  // Bytes left when known in advance, else -1: lets an oversized unit fail before it is read.
  virtual int64_t bytes_left() const { return -1; }
};

struct DecoderOptions {
  bool check_hashes = true;   // compare every frame_md5 with its frame (a mismatch is an Error)
  bool compute_md5 = false;   // Frame::md5 for every frame, also without a frame_md5 in the stream
  bool require_hashes = false;  // every frame must carry a frame_md5 (the decoder's --verify)
  uint32_t start_mesh_index = 0;  // start at the first I-mesh at or after this mesh
  int level = 3;              // refuse streams beyond this level of clause 10.4 (1, 2 or 3)
};

struct DecoderFactory;

class Decoder {
 public:
  // Opens a stream and reads it up to its sequence header (throws Error). "-" is standard input.
  static Decoder open_file(const std::string& path, const DecoderOptions& options = {});
  // The bytes must stay valid while the decoder is used.
  static Decoder open_memory(const void* data, size_t size, const DecoderOptions& options = {});
  static Decoder open(std::unique_ptr<ByteSource> source, const DecoderOptions& options = {});

  Decoder(Decoder&&) noexcept;
  Decoder& operator=(Decoder&&) noexcept;
  ~Decoder();

  const StreamInfo& info() const;
  // The next frame in output order; false at the end of a stream that passed every check.
  bool next(Frame* frame);
  size_t frames_decoded() const;

  // Positions in the stream's units: lattice_origin + lattice_step * lattice, x y z per vertex.
  std::vector<float> positions_float(const Frame& frame) const;
  std::vector<double> positions_double(const Frame& frame) const;

 private:
  struct State;
  friend struct DecoderFactory;
  explicit Decoder(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

// Push decoding, for bytes that come in pieces the caller receives (a network callback, a
// stream being written): feed() them as they arrive, and next() gives every frame that the bytes
// so far complete, then says it needs more.
//
//   d3dmc::PushDecoder decoder;
//   while (receive(&chunk)) {
//     decoder.feed(chunk.data(), chunk.size());
//     d3dmc::Frame frame;
//     while (decoder.next(&frame) == d3dmc::PushDecoder::Status::frame) show(frame);
//   }
//   decoder.end_of_input();   // the last frame, and the end-of-stream checks
//   while (decoder.next(&frame) == d3dmc::PushDecoder::Status::frame) show(frame);
//
// A unit is decoded once all of its bytes are fed; a frame is delivered with the unit after it
// (which shows whether a frame_hash checks it), the last one after end_of_input(). The decoder
// holds the bytes fed and not yet decoded (at most a unit, when fed no faster than it is asked
// for frames) and the frames it predicts from. The frames are those Decoder delivers for the same
// bytes, and so are the errors: a d3dmc::Error, as soon as the bytes that show it are fed.
class PushDecoder {
 public:
  enum class Status {
    frame,      // *frame holds the next frame
    need_data,  // no frame can be decoded from the bytes fed so far
    end,        // the stream ended (end_of_input) and passed every check
  };
  explicit PushDecoder(const DecoderOptions& options = {});  // throws Error (kind "settings")
  PushDecoder(PushDecoder&&) noexcept;
  PushDecoder& operator=(PushDecoder&&) noexcept;
  ~PushDecoder();

  void feed(const void* data, size_t size);
  void end_of_input();  // no more bytes will come
  // The stream header, once the bytes that hold it are fed (else null).
  const StreamInfo* info();
  Status next(Frame* frame);
  size_t frames_decoded() const;
  size_t bytes_buffered() const;  // fed and not yet decoded

  std::vector<float> positions_float(const Frame& frame) const;
  std::vector<double> positions_double(const Frame& frame) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// "1.0.0": the library version; the stream versions are 1.0 to 1.D3DMC_STREAM_VERSION_MINOR_MAX.
const char* library_version();

}  // namespace api_v1
}  // namespace d3dmc
