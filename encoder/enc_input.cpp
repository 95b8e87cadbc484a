// d3dmc-enc's input reading (see enc_input.h).
#include "enc_input.h"

#include <cmath>
#include <filesystem>
#include <system_error>
#include <stdexcept>

#include "syntax.h"

namespace d3dmc::enc_cli {

Input read_input(const std::string& input, const InputOptions& options) {
  Input out;
  std::error_code ignored;
  if (meshio::is_animation_file(input) && !std::filesystem::is_directory(input, ignored)) {
    meshio::Animation animation = meshio::read_animation(input, options.animation);
    out.files_read.push_back(input);
    if (!options.animation.base_mesh.empty()) out.files_read.push_back(options.animation.base_mesh);
    for (size_t f = 0; f < animation.frames.size(); ++f)
      out.frame_names.push_back(input + " frame " + std::to_string(f) +
                                (f < animation.frame_names.size() ? " (" + animation.frame_names[f] + ")" : ""));
    out.frames = std::move(animation.frames);
    out.times = std::move(animation.times);
    out.notes = std::move(animation.notes);
    out.weld = std::move(animation.weld);
    return out;
  }
  if (!options.animation.base_mesh.empty())
    throw std::runtime_error("--base is for a point cache input (.pc2, .mdd), not " + input);
  const meshio::SequenceListing listing = meshio::scan_sequence(input, options.sequence);
  for (const std::string& file : listing.frames) {
    if (meshio::is_animation_file(file))
      throw std::runtime_error(file + ": an animation file is read on its own, not as a frame of " + input);
    out.frames.push_back(meshio::read_mesh(file, options.animation.read));
  }
  out.frame_names = listing.frames;
  out.files_read = listing.frames;
  out.skipped = listing.skipped;
  out.ignored = listing.ignored;
  return out;
}

std::vector<uint32_t> ticks_of(const std::vector<double>& seconds, uint32_t time_scale, const std::vector<std::string>& names) {
  std::vector<uint32_t> ticks;
  for (size_t f = 0; f < seconds.size(); ++f) {
    const double t = std::round(seconds[f] * time_scale);
    if (!(t >= 0) || t > 4294967295.0)
      throw std::runtime_error(names[f] + ": time " + std::to_string(seconds[f]) + " s is not a mesh time at " +
                               std::to_string(time_scale) + " ticks per second");
    if (!ticks.empty() && uint32_t(t) <= ticks.back())
      throw std::runtime_error(names[f] + ": time " + std::to_string(seconds[f]) + " s falls on the tick of " + names[f - 1] +
                               " at " + std::to_string(time_scale) + " ticks per second (a higher --fps keeps them apart)");
    ticks.push_back(uint32_t(t));
  }
  return ticks;
}

std::vector<std::string> check_frames(const Input& input) {
  std::vector<std::string> changes;
  for (size_t f = 0; f < input.frames.size(); ++f) {
    const meshio::Mesh& frame = input.frames[f];
    const std::string& name = input.frame_names[f];
    if (frame.positions.size() > kMaxVertexCount)
      throw std::runtime_error(name + ": " + std::to_string(frame.positions.size()) + " vertices, above the " +
                               std::to_string(kMaxVertexCount) + " a stream allows");
    if (frame.faces.size() > uint64_t(info(SyntaxElement::face_count).max))
      throw std::runtime_error(name + ": " + std::to_string(frame.faces.size()) + " faces, more than a stream allows");
    if (f == 0) continue;
    const meshio::Mesh& previous = input.frames[f - 1];
    if (previous.positions.size() != frame.positions.size())
      changes.push_back(name + ": " + std::to_string(frame.positions.size()) + " vertices where " + input.frame_names[f - 1] +
                        " has " + std::to_string(previous.positions.size()));
    else if (previous.faces != frame.faces)
      changes.push_back(name + ": other faces than " + input.frame_names[f - 1]);
  }
  return changes;
}

}  // namespace d3dmc::enc_cli
