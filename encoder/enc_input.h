// d3dmc-enc's input: frames from a folder, a frame pattern, one mesh file or an animation file
// (glTF, MD2, PC2, MDD), with the files taken and skipped, and checks that name the file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "animation_io.h"
#include "encoder.h"
#include "mesh_io.h"

namespace d3dmc::enc_cli {

struct InputOptions {
  meshio::SequenceOptions sequence;
  meshio::AnimationOptions animation;  // its read options are used for frame files too
};

struct Input {
  // An animation file is read whole: its frames. Frame files (a folder, a pattern) are read one at
  // a time as they are needed (InputFrames), unless read_input was asked to read them all.
  std::vector<meshio::Mesh> frames;
  bool streamed = false;                   // the frames are frame_names' files, not read yet
  std::vector<std::string> frame_names;    // per frame: its file, or "FILE frame N"
  std::vector<std::string> files_read;     // every file read (none may be written)
  std::vector<meshio::SkippedFile> skipped;  // mesh files of the folder that are not frames
  std::vector<std::string> ignored;        // other files of the folder
  std::vector<std::string> notes;          // what an animation reader did
  std::vector<double> times;               // seconds per frame when the input has timing
  meshio::WeldMap weld;
};

// stream: frame files are listed, not read (InputFrames reads them).
Input read_input(const std::string& input, const InputOptions& options, bool stream = false);
// Reads the frame files a streamed input lists into its frames (what read_input does without
// stream); an animation file's input is left as it is.
void read_listed_frames(Input* input, const InputOptions& options);

// The input's frames for the encoder (an animation file's from memory). The first time a frame
// file is read it is checked as check_frames does (a frame that cannot be coded is an error naming
// its file; a connectivity change is noted in changes()). Frames are kept as they are first read
// while all those kept take at most cache_bytes; a frame beyond that is read from its file again
// each time it is asked for, fingerprinted when first read: a file that differs when it is read
// again (changed while the encode runs) is an error. Memory stays bounded by cache_bytes whatever
// the sequence's length, and a sequence within it is read and parsed once.
class InputFrames : public enc::FrameSource {
 public:
  static constexpr size_t kDefaultCacheBytes = size_t{64} << 20;
  InputFrames(const Input& input, const InputOptions& options, size_t cache_bytes = kDefaultCacheBytes)
      : input_(input), options_(options), cache_bytes_(cache_bytes) {}
  size_t size() const override { return input_.frame_names.size(); }
  meshio::Mesh read(size_t index) override;
  const std::vector<std::string>& changes() const { return changes_; }
  size_t first_vertex_count() const { return first_vertex_count_; }
  // How many times a frame file has been read and parsed (the cache's effect, for tests).
  size_t files_parsed() const { return files_parsed_; }

 private:
  const Input& input_;
  const InputOptions& options_;
  size_t cache_bytes_;
  std::vector<uint32_t> fingerprints_;  // of the frames read so far, in order
  std::vector<meshio::Mesh> cache_;     // by index: the frames kept (the others empty)
  std::vector<uint8_t> cached_;         // by index: 1 where cache_ holds the frame
  size_t cached_bytes_ = 0;
  size_t files_parsed_ = 0;
  std::vector<std::string> changes_;
  size_t previous_vertices_ = 0;
  std::vector<std::array<uint32_t, 3>> previous_faces_;
  size_t first_vertex_count_ = 0;
};

// Mesh times in ticks of `time_scale` from times in seconds: rounded, and refused (naming the
// frames) unless they increase.
std::vector<uint32_t> ticks_of(const std::vector<double>& seconds, uint32_t time_scale, const std::vector<std::string>& names);

// Frames whose connectivity changes from the one before, each "NAME: what changed" (each starts
// a group of meshes); frames that cannot be coded are an error naming the first.
std::vector<std::string> check_frames(const Input& input);

}  // namespace d3dmc::enc_cli
