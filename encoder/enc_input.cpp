// d3dmc-enc's input reading (see enc_input.h).
#include "enc_input.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <system_error>
#include <stdexcept>

#include "syntax.h"

namespace d3dmc::enc_cli {

void read_listed_frames(Input* input, const InputOptions& options) {
  if (!input->streamed) return;
  for (const std::string& file : input->frame_names) input->frames.push_back(meshio::read_mesh(file, options.animation.read));
  input->streamed = false;
}

Input read_input(const std::string& input, const InputOptions& options, bool stream) {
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
  for (const std::string& file : listing.frames)
    if (meshio::is_animation_file(file))
      throw std::runtime_error(file + ": an animation file is read on its own, not as a frame of " + input);
  out.streamed = true;
  out.frame_names = listing.frames;
  out.files_read = listing.frames;
  out.skipped = listing.skipped;
  out.ignored = listing.ignored;
  if (!stream) read_listed_frames(&out, options);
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

namespace {

// What a frame cannot be coded with, named by its file.
void check_limits(const meshio::Mesh& frame, const std::string& name) {
  if (frame.positions.size() > kMaxVertexCount)
    throw std::runtime_error(name + ": " + std::to_string(frame.positions.size()) + " vertices, above the " +
                             std::to_string(kMaxVertexCount) + " a stream allows");
  if (frame.faces.size() > uint64_t(info(SyntaxElement::face_count).max))
    throw std::runtime_error(name + ": " + std::to_string(frame.faces.size()) + " faces, more than a stream allows");
}

// A change of connectivity from the frame before, or "".
std::string connectivity_change(size_t previous_vertices, const std::vector<std::array<uint32_t, 3>>& previous_faces,
                                const meshio::Mesh& frame, const std::string& name, const std::string& previous_name) {
  if (previous_vertices != frame.positions.size())
    return name + ": " + std::to_string(frame.positions.size()) + " vertices where " + previous_name + " has " +
           std::to_string(previous_vertices);
  if (previous_faces != frame.faces) return name + ": other faces than " + previous_name;
  return "";
}

uint32_t fingerprint(const meshio::Mesh& frame) {
  uLong crc = crc32(0L, Z_NULL, 0);
  auto add = [&crc](const void* data, size_t bytes) {
    const Bytef* p = static_cast<const Bytef*>(data);
    while (bytes > 0) {
      const uInt n = uInt(std::min<size_t>(bytes, size_t(1) << 30));
      crc = crc32(crc, p, n);
      p += n;
      bytes -= n;
    }
  };
  add(frame.positions.data(), frame.positions.size() * sizeof frame.positions[0]);
  add(frame.faces.data(), frame.faces.size() * sizeof frame.faces[0]);
  return uint32_t(crc);
}

}  // namespace

std::vector<std::string> check_frames(const Input& input) {
  std::vector<std::string> changes;
  for (size_t f = 0; f < input.frames.size(); ++f) {
    const meshio::Mesh& frame = input.frames[f];
    const std::string& name = input.frame_names[f];
    check_limits(frame, name);
    if (f == 0) continue;
    const meshio::Mesh& previous = input.frames[f - 1];
    const std::string change =
        connectivity_change(previous.positions.size(), previous.faces, frame, name, input.frame_names[f - 1]);
    if (!change.empty()) changes.push_back(change);
  }
  return changes;
}

meshio::Mesh InputFrames::read(size_t index) {
  const std::string& name = input_.frame_names.at(index);
  if (index < cached_.size() && cached_[index]) return cache_[index];
  if (!input_.streamed && index < fingerprints_.size()) return input_.frames.at(index);
  meshio::Mesh frame;
  if (input_.streamed) {
    frame = meshio::read_mesh(name, options_.animation.read);
    ++files_parsed_;
  } else {
    frame = input_.frames.at(index);
  }
  if (index < fingerprints_.size()) {
    if (fingerprints_[index] != fingerprint(frame))
      throw std::runtime_error(name + " changed while it was being encoded (it differs from when it was first read)");
    return frame;
  }
  if (index != fingerprints_.size()) throw std::logic_error("the frames are first read in order");
  check_limits(frame, name);
  if (index == 0) first_vertex_count_ = frame.positions.size();
  else if (std::string change =
               connectivity_change(previous_vertices_, previous_faces_, frame, name, input_.frame_names[index - 1]);
           !change.empty())
    changes_.push_back(std::move(change));
  previous_vertices_ = frame.positions.size();
  previous_faces_ = frame.faces;
  // A frame kept is never read again, so it needs no fingerprint.
  const size_t bytes = frame.positions.size() * sizeof frame.positions[0] + frame.faces.size() * sizeof frame.faces[0];
  const bool keep = input_.streamed && bytes <= cache_bytes_ - std::min(cached_bytes_, cache_bytes_);
  fingerprints_.push_back(input_.streamed && !keep ? fingerprint(frame) : 0);
  cache_.emplace_back();
  cached_.push_back(keep ? 1 : 0);
  if (keep) {
    cached_bytes_ += bytes;
    cache_.back() = frame;
  }
  return frame;
}

}  // namespace d3dmc::enc_cli
