// Point caches: positions only, one float triple per point per frame, over a base mesh that has
// the faces.
//  PC2 (Blender, 3ds Max): "POINTCACHE2\0", version 1, point count, start frame, sample rate and
//      sample count, then the samples, all little-endian. Its timing is in frames, not seconds:
//      frames read from it take the encoder's rate.
//  MDD (LightWave, Blender): frame count, point count, one time per frame in seconds, then the
//      frames, all big-endian.
#include <cerrno>
#include <fstream>

#include "animation_io.h"
#include "binary_input.h"

namespace d3dmc::meshio {

namespace {

using namespace detail;

constexpr char kPc2Magic[12] = {'P', 'O', 'I', 'N', 'T', 'C', 'A', 'C', 'H', 'E', '2', '\0'};

Mesh frame_over(const Mesh& base, const BinaryInput& in, uint64_t at, size_t points, bool big_endian, size_t frame) {
  Mesh mesh;
  mesh.faces = base.faces;
  mesh.positions.resize(points);
  for (size_t p = 0; p < points; ++p)
    for (int axis = 0; axis < 3; ++axis) {
      const uint64_t where = at + 12 * uint64_t(p) + 4 * uint64_t(axis);
      const float value = big_endian ? in.f32be(where) : in.f32le(where);
      if (!std::isfinite(value))
        in.fail_at(where, "frame " + std::to_string(frame) + " point " + std::to_string(p) + " has a coordinate that is not finite");
      mesh.positions[p][axis] = value;
    }
  return mesh;
}

void check_base(const BinaryInput& in, const Mesh& base, uint64_t points, uint64_t at) {
  if (points == 0) in.fail_at(at, "no points");
  if (points != base.positions.size())
    in.fail_at(at, std::to_string(points) + " points, but the base mesh has " + std::to_string(base.positions.size()) +
                       " vertices");
}

void append_le(std::string& out, uint32_t bits) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((bits >> (8 * i)) & 0xff);
}
void append_be(std::string& out, uint32_t bits) {
  for (int i = 3; i >= 0; --i) out += static_cast<char>((bits >> (8 * i)) & 0xff);
}
uint32_t float_bits(double value) {
  const float single = static_cast<float>(value);
  uint32_t bits;
  std::memcpy(&bits, &single, sizeof bits);
  return bits;
}

}  // namespace

Animation read_point_cache(const std::string& path, const Mesh& base, const ReadOptions& options) {
  const std::string data = read_binary_file(path, options);
  const BinaryInput in(path, data);
  const bool pc2 = lowercase(fs::path(path).extension().string()) == ".pc2";
  Animation animation;
  if (pc2) {
    in.need(0, 1, 32, "the PC2 header");
    if (std::memcmp(data.data(), kPc2Magic, sizeof kPc2Magic) != 0) in.fail_at(0, "not a PC2 file (no POINTCACHE2 signature)");
    if (in.i32le(12) != 1) in.fail_at(12, "PC2 version " + std::to_string(in.i32le(12)) + " (only version 1 is read)");
    const int32_t points = in.i32le(16), samples = in.i32le(28);
    if (points < 0) in.fail_at(16, "negative point count");
    if (samples <= 0) in.fail_at(28, "no samples");
    check_base(in, base, uint64_t(points), 16);
    in.need(32, uint64_t(samples), 12 * uint64_t(points), "the samples");
    if (data.size() != 32 + uint64_t(samples) * 12 * uint64_t(points))
      in.fail_at(32 + uint64_t(samples) * 12 * uint64_t(points), "unexpected bytes after the last sample");
    const float start = in.f32le(20), rate = in.f32le(24);
    if (start != 0.0f || rate != 1.0f)
      animation.notes.push_back("start frame " + std::to_string(start) + " and sample rate " + std::to_string(rate) +
                                " (in frames) are not kept: the frames take the encoder's rate");
    for (int32_t s = 0; s < samples; ++s)
      animation.frames.push_back(frame_over(base, in, 32 + uint64_t(s) * 12 * uint64_t(points), size_t(points), false, size_t(s)));
    return animation;
  }
  in.need(0, 1, 8, "the MDD header");
  const uint32_t frames = in.u32be(0), points = in.u32be(4);
  if (frames == 0 || frames > (1u << 24)) in.fail_at(0, "frame count " + std::to_string(frames) + " (not an MDD file?)");
  check_base(in, base, points, 4);
  in.need(8, frames, 4, "the frame times");
  const uint64_t first = 8 + 4 * uint64_t(frames);
  in.need(first, frames, 12 * uint64_t(points), "the frames");
  // Some writers add one more frame (the rest pose) or nothing; anything else is an error.
  const uint64_t expected = first + uint64_t(frames) * 12 * points;
  if (data.size() != expected && data.size() != expected + 12 * uint64_t(points))
    in.fail_at(expected, std::to_string(data.size() - expected) + " unexpected bytes after the last frame");
  for (uint32_t f = 0; f < frames; ++f) {
    const double time = in.f32be(8 + 4 * uint64_t(f));
    if (!std::isfinite(time)) in.fail_at(8 + 4 * uint64_t(f), "frame " + std::to_string(f) + " has a time that is not finite");
    animation.times.push_back(time);
    animation.frames.push_back(frame_over(base, in, first + uint64_t(f) * 12 * points, points, true, f));
  }
  return animation;
}

namespace detail {

void write_point_cache(const std::string& path, const std::vector<Mesh>& frames, const std::vector<double>& times) {
  const bool pc2 = lowercase(fs::path(path).extension().string()) == ".pc2";
  const size_t points = frames.front().positions.size();
  std::string out;
  out.reserve(32 + frames.size() * (12 * points + 4));
  if (pc2) {
    out.append(kPc2Magic, sizeof kPc2Magic);
    append_le(out, 1);
    append_le(out, uint32_t(points));
    append_le(out, float_bits(0.0));
    append_le(out, float_bits(1.0));
    append_le(out, uint32_t(frames.size()));
  } else {
    append_be(out, uint32_t(frames.size()));
    append_be(out, uint32_t(points));
    for (double time : times) append_be(out, float_bits(time));
  }
  for (const Mesh& frame : frames)
    for (const auto& position : frame.positions)
      for (double coordinate : position) pc2 ? append_le(out, float_bits(coordinate)) : append_be(out, float_bits(coordinate));
  write_whole_file(path, out);
}

}  // namespace detail

}  // namespace d3dmc::meshio
