// The functions the JavaScript module (web/lib/d3dmc.js) calls: the normative decoder's pull
// decoding (decoder/decoder.h, IncrementalDecoder) over a stream held in the module's memory,
// one frame at a time, with the decoder's options (--verify, --start, --level, hashes, trace).
#include <emscripten.h>

#include <cstring>
#include <deque>
#include <memory>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include "decoder.h"
#include "levels.h"
#include "md5.h"
#include "syntax.h"

namespace {

using namespace d3dmc;

// Options, as bits of the flags argument of d3dmc_wasm_open.
constexpr int kCheckHashes = 1;  // compare every frame_md5 (a mismatch is hash_mismatch)
constexpr int kComputeMd5 = 2;   // the MD5 of every frame's canonical record
constexpr int kVerify = 4;       // every frame must carry a frame_md5 (d3dmc-dec --verify)
constexpr int kTrace = 8;        // keep the trace of clause 7.5 (d3dmc-dec --trace)
constexpr int kPositions = 16;   // positions as floats, lattice_origin + lattice_step * lattice
constexpr int kOctree = 32;      // the leaves of every P-mesh's octree (dec::OctreeLeaf)
constexpr int kLeafInts = 8;     // per leaf: mesh_index, depth, origin x y z, log2 size, mode, vertex count

struct Stream {
  std::vector<uint8_t> bytes;
  std::unique_ptr<dec::MemorySource> source;
  dec::DecoderOptions options;
  std::ostringstream trace;
  std::deque<dec::DecodedFrame> ready;
  std::unique_ptr<dec::IncrementalDecoder> decoder;
  dec::DecodedFrame frame;
  std::vector<float> positions;
  const void* last_faces = nullptr;
  bool float_positions = false;
  bool ended = false;
  uint32_t delivered = 0;
  uint64_t bins = 0;
  double header[12] = {};  // see d3dmc_wasm_header
  double texcoord_lattice[3] = {0, 0, 1};  // see d3dmc_wasm_frame_texcoord_lattice
  double frame_info[8] = {};  // see d3dmc_wasm_frame
  std::string error_kind;  // "" until an error; then every call fails with it
  std::string error_message;
  double error_where[2] = {-1, 0};  // unit index, byte offset
  std::string trace_text;
  dec::OctreeLeafSink leaf_sink;
  std::vector<int32_t> leaves;        // of the meshes decoded and not yet delivered
  std::vector<int32_t> frame_leaves;  // of the frame delivered last
  std::vector<uint32_t> unit_bytes;

  void fail(const std::string& kind, const std::string& message, int64_t unit, uint64_t offset) {
    error_kind = kind;
    error_message = message;
    error_where[0] = double(unit);
    error_where[1] = double(offset);
  }

  // Runs the decoder until `done` holds or the stream ends; false after an error.
  template <typename Done>
  bool run_until(Done done) {
    if (!error_kind.empty()) return false;
    try {
      while (!done() && !ended)
        if (!decoder->step()) ended = true;
      return true;
    } catch (const dec::DecodeError& error) {
      fail(dec::error_class_name(error.error_class()), error.what(), error.unit_index(), error.byte_offset());
    } catch (const std::bad_alloc&) {
      fail("limit_exceeded", "out of memory", -1, 0);
    } catch (const std::exception& error) {
      fail("io", error.what(), -1, 0);
    }
    return false;
  }
};

}  // namespace

extern "C" {

// Takes a stream of `size` bytes (copied) and reads it up to its sequence header. Always returns
// a stream; d3dmc_wasm_error_kind says whether it opened.
EMSCRIPTEN_KEEPALIVE Stream* d3dmc_wasm_open(const uint8_t* data, size_t size, int flags, uint32_t start_mesh_index,
                                             int level) {
  auto* s = new Stream;
  const DecoderLimits* limits = level_limits(level);
  if (!limits) {
    s->fail("settings", "level " + std::to_string(level) + " is not a level of clause 10.4 (1 to " +
                            std::to_string(kLevelCount) + ")", -1, 0);
    return s;
  }
  s->bytes.assign(data, data + size);
  s->source = std::make_unique<dec::MemorySource>(s->bytes.data(), s->bytes.size());
  s->options.verify = (flags & kVerify) != 0;
  s->options.check_hashes = (flags & (kCheckHashes | kVerify)) != 0;
  s->options.compute_md5 = (flags & kComputeMd5) != 0;
  s->options.start_mesh_index = start_mesh_index;
  s->options.limits = *limits;
  s->options.trace = (flags & kTrace) ? &s->trace : nullptr;
  s->options.bin_count = &s->bins;
  s->float_positions = (flags & kPositions) != 0;
  if (flags & kOctree) {
    s->leaf_sink = [s](const dec::OctreeLeaf& leaf) {
      const int32_t values[kLeafInts] = {int32_t(leaf.mesh_index), leaf.depth, leaf.origin[0], leaf.origin[1],
                                         leaf.origin[2], leaf.log2_size, leaf.mode, int32_t(leaf.vertex_count)};
      s->leaves.insert(s->leaves.end(), values, values + kLeafInts);
    };
    s->options.octree_leaves = &s->leaf_sink;
  }
  Stream* self = s;
  s->decoder = std::make_unique<dec::IncrementalDecoder>(
      *s->source, s->options, [self](const dec::DecodedFrame& frame) { self->ready.push_back(frame); });
  if (!s->run_until([s] { return s->decoder->header() != nullptr; })) return s;
  const dec::SequenceHeader* h = s->decoder->header();
  if (!h) {
    s->fail("unit_order", "the stream has no sequence_header", -1, 0);
    return s;
  }
  const double header[12] = {1, double(h->version_minor), double(h->frame_count), double(h->position_bits),
                             h->lattice_origin[0], h->lattice_origin[1], h->lattice_origin[2], h->lattice_step,
                             double(h->time_scale), h->spatial_prediction_enabled ? 1.0 : 0.0,
                             h->temporal_prediction_enabled ? 1.0 : 0.0, h->mesh_lattice_enabled ? 1.0 : 0.0};
  std::memcpy(s->header, header, sizeof header);
  return s;
}

// "" when the stream decodes so far, else the error class of clause 10 ("io", "settings" for
// what is not the stream's fault).
EMSCRIPTEN_KEEPALIVE const char* d3dmc_wasm_error_kind(Stream* s) { return s->error_kind.c_str(); }
EMSCRIPTEN_KEEPALIVE const char* d3dmc_wasm_error_message(Stream* s) { return s->error_message.c_str(); }
// unit index (-1: before the first unit), byte offset.
EMSCRIPTEN_KEEPALIVE const double* d3dmc_wasm_error_where(Stream* s) { return s->error_where; }

// version_major, version_minor, frame_count, position_bits, lattice_origin x y z, lattice_step,
// time_scale, spatial, temporal, mesh lattice tools.
EMSCRIPTEN_KEEPALIVE const double* d3dmc_wasm_header(Stream* s) { return s->header; }

// The next frame in output order: 1 a frame, 0 the end of a stream that passed every check,
// -1 an error.
EMSCRIPTEN_KEEPALIVE int d3dmc_wasm_next(Stream* s) {
  if (!s->run_until([s] { return !s->ready.empty(); })) return -1;
  if (s->ready.empty()) return 0;
  s->frame = std::move(s->ready.front());
  s->ready.pop_front();
  const LatticeFrame& f = s->frame.frame;
  const bool intra = s->delivered == 0 || f.faces.get() != s->last_faces;
  s->last_faces = f.faces.get();
  ++s->delivered;
  if (s->float_positions) {
    s->positions.resize(3 * f.positions.size());
    const double* origin = s->header + 4;
    const double step = s->header[7];
    for (size_t i = 0; i < f.positions.size(); ++i)
      for (int c = 0; c < 3; ++c) s->positions[3 * i + c] = float(origin[c] + step * f.positions[i][c]);
  }
  if (s->options.octree_leaves) {
    // The leaves of this frame's P-mesh; those of a later mesh decoded already stay.
    s->frame_leaves.clear();
    std::vector<int32_t> later;
    for (size_t i = 0; i < s->leaves.size(); i += kLeafInts) {
      const uint32_t mesh = uint32_t(s->leaves[i]);
      if (mesh == f.mesh_index) s->frame_leaves.insert(s->frame_leaves.end(), &s->leaves[i], &s->leaves[i] + kLeafInts);
      else if (mesh > f.mesh_index) later.insert(later.end(), &s->leaves[i], &s->leaves[i] + kLeafInts);
    }
    s->leaves.swap(later);
  }
  const double hash = s->frame.hash == dec::HashCheck::match ? 1 : s->frame.hash == dec::HashCheck::unchecked ? 2 : 0;
  const double info[8] = {double(f.mesh_index), double(f.mesh_time), intra ? 1.0 : 0.0, double(f.positions.size()),
                          double(f.faces ? f.faces->size() : 0), hash, double(s->bins), 0};
  std::memcpy(s->frame_info, info, sizeof info);
  return 1;
}

// mesh_index, mesh_time, intra (starts a GOM), vertex count, face count, hash (0 no frame_hash,
// 1 matched, 2 not checked), CABAC bins decoded so far.
EMSCRIPTEN_KEEPALIVE const double* d3dmc_wasm_frame(Stream* s) { return s->frame_info; }
EMSCRIPTEN_KEEPALIVE const int32_t* d3dmc_wasm_frame_lattice(Stream* s) {
  return s->frame.frame.positions.empty() ? nullptr : s->frame.frame.positions[0].data();
}
EMSCRIPTEN_KEEPALIVE const float* d3dmc_wasm_frame_positions(Stream* s) { return s->positions.data(); }
EMSCRIPTEN_KEEPALIVE const uint32_t* d3dmc_wasm_frame_faces(Stream* s) {
  const auto& faces = s->frame.frame.faces;
  return faces && !faces->empty() ? (*faces)[0].data() : nullptr;
}
EMSCRIPTEN_KEEPALIVE const uint8_t* d3dmc_wasm_frame_md5(Stream* s) { return s->frame.md5.data(); }

// Version 1.8: the texture coordinates of the frame's GOM (clause 8.3.5): whether it has them,
// their count, the values (2 per value), the value of every face corner (3 per face) and the
// lattice (origin u, origin v, step).
EMSCRIPTEN_KEEPALIVE int d3dmc_wasm_frame_has_texcoords(Stream* s) { return s->frame.frame.texcoords ? 1 : 0; }
EMSCRIPTEN_KEEPALIVE uint32_t d3dmc_wasm_frame_texcoord_count(Stream* s) {
  const auto& t = s->frame.frame.texcoords;
  return t ? uint32_t(t->values.size()) : 0;
}
EMSCRIPTEN_KEEPALIVE const int32_t* d3dmc_wasm_frame_texcoord_values(Stream* s) {
  const auto& t = s->frame.frame.texcoords;
  return t && !t->values.empty() ? t->values[0].data() : nullptr;
}
EMSCRIPTEN_KEEPALIVE const uint32_t* d3dmc_wasm_frame_texcoord_corners(Stream* s) {
  const auto& t = s->frame.frame.texcoords;
  return t && !t->corners.empty() ? t->corners[0].data() : nullptr;
}
EMSCRIPTEN_KEEPALIVE const double* d3dmc_wasm_frame_texcoord_lattice(Stream* s) {
  const auto& t = s->frame.frame.texcoords;
  s->texcoord_lattice[0] = t ? t->origin[0] : 0;
  s->texcoord_lattice[1] = t ? t->origin[1] : 0;
  s->texcoord_lattice[2] = t ? t->step : 1;
  return s->texcoord_lattice;
}

// The octree leaves of the frame delivered last (with kOctree; none for an I-mesh): kLeafInts
// values per leaf. Returns the number of leaves.
EMSCRIPTEN_KEEPALIVE uint32_t d3dmc_wasm_frame_leaves(Stream* s, const int32_t** values) {
  *values = s->frame_leaves.data();
  return uint32_t(s->frame_leaves.size() / kLeafInts);
}

// The size in bytes of every i_mesh and p_mesh unit (header and CRC included), in stream order,
// from the unit headers (7.3.2: unit_type u(8), unit_size (u(32), or 1 to 5 bytes in version 1.6),
// payload, unit_crc32 u(32)), as far as they are whole. Returns the number of mesh units.
EMSCRIPTEN_KEEPALIVE uint32_t d3dmc_wasm_mesh_unit_bytes(Stream* s, const uint32_t** sizes) {
  s->unit_bytes.clear();
  const std::vector<uint8_t>& b = s->bytes;
  uint64_t at = 6;  // stream_magic, version_major, version_minor
  const int version_minor = b.size() >= 6 ? b[5] : 0;
  while (at + 2 <= b.size()) {
    const uint8_t type = b[at];
    uint64_t size = 0;
    int size_bytes = 0;
    if (parse_unit_size(b.data() + at + 1, b.size() - at - 1, version_minor, &size, &size_bytes) != UnitSizeCode::ok) break;
    const uint64_t whole = 1 + uint64_t(size_bytes) + size + kUnitTrailerBytes;
    if (at + whole > b.size()) break;
    if (type == uint8_t(UnitType::i_mesh) || type == uint8_t(UnitType::p_mesh)) s->unit_bytes.push_back(uint32_t(whole));
    at += whole;
  }
  *sizes = s->unit_bytes.data();
  return uint32_t(s->unit_bytes.size());
}

// The trace lines written since the last call (with kTrace).
EMSCRIPTEN_KEEPALIVE const char* d3dmc_wasm_take_trace(Stream* s) {
  s->trace_text = s->trace.str();
  s->trace.str(std::string());
  return s->trace_text.c_str();
}

EMSCRIPTEN_KEEPALIVE void d3dmc_wasm_close(Stream* s) { delete s; }

}  // extern "C"
