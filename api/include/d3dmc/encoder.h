// d3dmc encoder library: frames in, a stream out.
//
//   d3dmc::EncoderSettings settings;      // the RD-optimized coder with every coding tool
//   d3dmc::Encoder encoder(settings);
//   for (each frame) encoder.add_frame(xyz, vertex_count, triangles, triangle_count);
//   std::vector<uint8_t> stream = encoder.finish();
//
// Frames are kept until finish(), which codes the sequence (the encoder chooses the lattice
// from the whole sequence's bounding box). A frame whose connectivity differs from the previous
// one starts a new group of meshes.
//
// Frame by frame, when the frame count and a box that holds every vertex are known beforehand:
//
//   encoder.begin(frame_count, box_min, box_max);
//   for (each frame) {
//     encoder.add_frame(xyz, vertex_count, triangles, triangle_count);
//     std::vector<uint8_t> bytes = encoder.take_output();  // the units completed so far
//   }
//   std::vector<uint8_t> rest = encoder.finish();
//
// The lattice then spans the box given; with the sequence's own bounding box the stream is the
// whole-sequence encode's byte for byte. A mesh is coded when the frame after it is added (the
// choice of an I-mesh looks one mesh ahead), the last one by finish(); the encoder holds two
// frames and the reconstructed frames it predicts from, whatever the sequence's length.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "d3dmc/decoder.h"  // Error, library_version

namespace d3dmc {
inline namespace api_v1 {

struct EncoderSettings {
  std::string mode = "rdo";     // rdo, rdo-ti, rdo-ti-direct, fixed or direct
  std::string tools = "all";    // coding tools: all, paper (a version 1.0 stream) or a list
  double lambda = 2e-5;         // RD trade-off of the rdo modes
  int position_bits = 0;        // lattice resolution 1..24; 0: chosen from lambda
  int motion_bits = 0;          // motion vector quantization; 0: searched (rdo) or 8
  int gom_length = 0;           // at most this many meshes per GOM (random access); 0: no limit
  bool intra_switch = true;     // rdo modes: an I-mesh wherever it costs less (J) than the P-mesh
  bool preserve_order = true;   // the decoder outputs the input's vertex order
  uint32_t time_scale = 30;     // mesh time ticks per second
  bool frame_hash = true;       // a frame_md5 after every mesh
  int threads = 0;              // 0: every core; the stream does not depend on it
};

// What finish() reports besides the stream.
struct EncodeSummary {
  size_t bytes = 0;
  double bits_per_vertex_frame = 0;
  int position_bits = 0;
  double lattice_origin[3] = {0, 0, 0};
  double lattice_step = 1;
};

class Encoder {
 public:
  // Throws Error (kind "settings") naming a setting that is not valid.
  explicit Encoder(const EncoderSettings& settings = {});
  Encoder(Encoder&&) noexcept;
  Encoder& operator=(Encoder&&) noexcept;
  ~Encoder();

  // A frame: x y z per vertex, three vertex indices per triangle. `time` in ticks of the time
  // scale, increasing; frames added without a time are at 0, 1, 2, ... Throws Error (kind
  // "input") naming the frame and what is wrong with it.
  void add_frame(const double* xyz, size_t vertex_count, const uint32_t* triangles, size_t triangle_count);
  void add_frame(const float* xyz, size_t vertex_count, const uint32_t* triangles, size_t triangle_count);
  void add_frame(const double* xyz, size_t vertex_count, const uint32_t* triangles, size_t triangle_count,
                 uint32_t time);
  void add_frame(const float* xyz, size_t vertex_count, const uint32_t* triangles, size_t triangle_count,
                 uint32_t time);
  size_t frame_count() const;  // frames added so far

  // Starts a frame-by-frame encode of frame_count frames whose vertices all lie in the box
  // [box_min, box_max] (a vertex outside it is an Error of kind "input"); before the first frame.
  // Throws Error (kind "settings") for a box that is not finite or a count of no frames.
  void begin(size_t frame_count, const double box_min[3], const double box_max[3]);
  // Frame by frame: the stream's bytes of the units completed since the last call (the first
  // call after the first frame has the stream's header).
  std::vector<uint8_t> take_output();

  // Codes every frame added and returns the stream; frame by frame, codes the last frame and
  // returns the bytes not yet taken (an Error unless frame_count frames were added). The encoder
  // is empty afterwards.
  std::vector<uint8_t> finish(EncodeSummary* summary = nullptr);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace api_v1
}  // namespace d3dmc
