// d3dmc-enc's input: frames from a folder, a frame pattern, one mesh file or an animation file
// (glTF, MD2, PC2, MDD), with the files taken and skipped, and checks that name the file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "animation_io.h"
#include "mesh_io.h"

namespace d3dmc::enc_cli {

struct InputOptions {
  meshio::SequenceOptions sequence;
  meshio::AnimationOptions animation;  // its read options are used for frame files too
};

struct Input {
  std::vector<meshio::Mesh> frames;
  std::vector<std::string> frame_names;    // per frame: its file, or "FILE frame N"
  std::vector<std::string> files_read;     // every file read (none may be written)
  std::vector<meshio::SkippedFile> skipped;  // mesh files of the folder that are not frames
  std::vector<std::string> ignored;        // other files of the folder
  std::vector<std::string> notes;          // what an animation reader did
  std::vector<double> times;               // seconds per frame when the input has timing
  meshio::WeldMap weld;
};

Input read_input(const std::string& input, const InputOptions& options);

// Mesh times in ticks of `time_scale` from times in seconds: rounded, and refused (naming the
// frames) unless they increase.
std::vector<uint32_t> ticks_of(const std::vector<double>& seconds, uint32_t time_scale, const std::vector<std::string>& names);

// Frames whose connectivity changes from the one before, each "NAME: what changed" (each starts
// a group of meshes); frames that cannot be coded are an error naming the first.
std::vector<std::string> check_frames(const Input& input);

}  // namespace d3dmc::enc_cli
