// The normative d3dmc decoder (clause 8): stream in, lattice frames out.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>

#include "canonical.h"
#include "decode_error.h"
#include "levels.h"
#include "stream_source.h"

namespace d3dmc::dec {

// 7.3.1 version_minor and 7.3.3 sequence_header( ).
struct SequenceHeader {
  int version_minor = 0;
  uint32_t frame_count = 0;
  int position_bits = 0;
  double lattice_origin[3] = {0, 0, 0};
  double lattice_step = 1;
  uint32_t time_scale = 1;
  bool spatial_prediction_enabled = false;   // 1.1 tools; false in 1.0 streams
  bool temporal_prediction_enabled = false;
  bool mesh_lattice_enabled = false;         // 1.2 tool; false in 1.0 and 1.1 streams
  bool residual_context_enabled = false;     // 1.3 tools; false in earlier streams
  bool residual_prediction_enabled = false;
  bool affine_prediction_enabled = false;  // 1.4
  bool affine_key_geometry = false;        // 1.7: the affine fit on the I-mesh's positions
  bool texcoord_enabled = false;           // 1.8: every I-mesh with faces carries texcoord_data( )
};

// absent: no frame_hash unit follows the frame; match: one does and its frame_md5 is the frame's
// hash; unchecked: one does, but hashes were not asked for (DecoderOptions::check_hashes). A
// frame_md5 that differs rejects the stream (hash_mismatch, clause 8.6.3): no such frame is
// delivered.
enum class HashCheck { absent, match, unchecked };

struct DecodedFrame {
  LatticeFrame frame;
  Md5Digest md5;   // of the canonical record, 8.6 (zeros when not computed)
  HashCheck hash;  // against the stream's frame_md5, when present and checked
};

// One leaf of a P-mesh's octree (8.4.2) as it is decoded, for tools that show what the coder
// chose (informative: nothing in the decoding depends on who receives it).
struct OctreeLeaf {
  uint32_t mesh_index = 0;  // the P-mesh's
  int depth = 0;
  LatticePoint origin{};    // the cell's minimum corner; its side is 2^log2_size lattice units
  int log2_size = 0;
  int mode = -1;            // -1: all-zero (cell_nonzero_flag 0); else cell_mode (CellMode: 0 direct .. 3 predicted)
  uint32_t vertex_count = 0;
};
using OctreeLeafSink = std::function<void(const OctreeLeaf&)>;

struct DecoderOptions {
  std::ostream* trace = nullptr;  // 7.5 trace of every syntax element
  bool verify = false;            // every output frame must have a frame_md5 (8.6.3)
  uint32_t start_mesh_index = 0;  // 8.1: decoding starts at the first I-mesh at or after this
  // Hashing is the costliest part of decoding a stream; each is done only when asked for.
  bool check_hashes = true;       // compare every frame_md5 with the frame's hash, a mismatch is an error (implied by verify)
  bool compute_md5 = true;        // DecodedFrame::md5 of every frame (else zeros where not checked)
  uint64_t* bin_count = nullptr;  // when set, the P-meshes' CABAC bins are added to it
  const OctreeLeafSink* octree_leaves = nullptr;  // when set, called for every leaf of every P-mesh, in decoding order
  DecoderLimits limits = kDefaultLimits;  // 10.4: what is refused as limit_exceeded
};

// Receives each output frame as soon as it is known to be complete, in output order (increasing
// mesh_index), and may keep it or let it go: the decoder itself holds only the frames it still
// predicts from, so memory does not grow with the number of frames. The frame's mesh index is
// frame.frame.mesh_index. An exception thrown by the sink ends decoding and is passed on.
using FrameSink = std::function<void(const DecodedFrame&)>;

// Called once the sequence header is decoded, before any frame: lets a caller prepare its
// outputs for frame_count frames (or throw to stop).
using HeaderSink = std::function<void(const SequenceHeader&)>;

// Decodes a whole stream, reading it from source unit by unit and calling sink for every output
// frame in order. Throws DecodeError (and what the source or the sinks throw).
SequenceHeader decode_stream(StreamSource& source, const DecoderOptions& options, const FrameSink& sink,
                             const HeaderSink& on_header = nullptr);

// The same, one unit at a time, for callers that pull frames: each step() reads and decodes one
// unit (the first reads the stream header) and calls the sinks for what it completes; a frame
// is delivered at the unit after it, the last one at the end of the data. step() returns false
// once the stream has ended and passed the end-of-stream checks; errors are thrown as by
// decode_stream. The source must outlive the decoder.
class IncrementalDecoder {
 public:
  IncrementalDecoder(StreamSource& source, const DecoderOptions& options, FrameSink sink, HeaderSink on_header = nullptr);
  ~IncrementalDecoder();
  IncrementalDecoder(const IncrementalDecoder&) = delete;
  IncrementalDecoder& operator=(const IncrementalDecoder&) = delete;
  bool step();
  const SequenceHeader* header() const;  // once the sequence_header unit is decoded, else null

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// The same for a stream in memory.
SequenceHeader decode_stream(const uint8_t* data, size_t size, const DecoderOptions& options,
                             const FrameSink& sink);

}  // namespace d3dmc::dec
