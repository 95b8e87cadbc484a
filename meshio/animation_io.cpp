// Animation files: dispatch by extension, welding, and weld maps.
#include "animation_io.h"

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>

#include "binary_input.h"

namespace d3dmc::meshio {

namespace detail {

std::string read_binary_file(const std::string& path, const ReadOptions& options) {
  std::error_code size_error;
  if (fs::is_directory(path, size_error)) fail(path + ": is a folder, not a file");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) fail(path + ": cannot open: " + system_error_text(errno));
  const auto size = fs::file_size(path, size_error);
  if (!size_error && size > options.max_file_bytes)
    fail(path + ": " + std::to_string(size) + " bytes, above the limit of " + std::to_string(options.max_file_bytes) +
         " for one file (--max-frame-size raises it)");
  std::string data;
  char buffer[1 << 16];
  size_t got;
  while ((got = std::fread(buffer, 1, sizeof buffer, file.get())) > 0) {
    data.append(buffer, got);
    if (data.size() > options.max_file_bytes) fail(path + ": above the limit for one file (--max-frame-size raises it)");
  }
  if (std::ferror(file.get())) fail(path + ": cannot read: " + system_error_text(errno));
  return data;
}

void write_point_cache(const std::string& path, const std::vector<Mesh>& frames, const std::vector<double>& times);
void write_gltf(const std::string& path, const std::vector<Mesh>& frames, const std::vector<double>& times,
                const WriteOptions& options);
void write_vrml(const std::string& path, const std::vector<Mesh>& frames, const std::vector<double>& times);

}  // namespace detail

using namespace detail;

namespace {

std::string extension_of(const std::string& path) { return lowercase(fs::path(path).extension().string()); }

}  // namespace

bool is_animation_file(const std::string& path) {
  const std::string e = extension_of(path);
  return e == ".gltf" || e == ".glb" || e == ".md2" || e == ".pc2" || e == ".mdd" || e == ".wrl" || is_assimp_file(path);
}

bool is_animation_output(const std::string& path) {
  const std::string e = extension_of(path);
  return e == ".gltf" || e == ".glb" || e == ".pc2" || e == ".mdd" || e == ".wrl";
}

Animation read_animation(const std::string& path, const AnimationOptions& options) {
  const std::string e = extension_of(path);
  if (e == ".gltf" || e == ".glb") return read_gltf(path, options);
  if (e == ".md2") return read_md2(path, options.read);
  if (e == ".wrl") return read_vrml(path, options.read);
  if (is_assimp_file(path)) return read_assimp(path, options);
  if (e == ".pc2" || e == ".mdd") {
    if (options.base_mesh.empty())
      fail(path + ": a point cache has no faces: give the mesh it belongs to (--base MESH.obj)");
    return read_point_cache(path, read_mesh(options.base_mesh, options.read), options.read);
  }
  fail(path + ": not an animation file (.gltf, .glb, .md2, .pc2, .mdd, .wrl, .dae, .fbx, .md5mesh, .x, .ms3d, .b3d, .smd)");
}

void write_animation(const std::string& path, const std::vector<Mesh>& frames, const std::vector<double>& times,
                     const WriteOptions& options) {
  if (frames.empty()) fail(path + ": no frames to write");
  if (times.size() != frames.size()) fail(path + ": " + std::to_string(times.size()) + " times for " + std::to_string(frames.size()) + " frames");
  for (size_t f = 1; f < frames.size(); ++f)
    if (frames[f].positions.size() != frames[0].positions.size() || frames[f].faces != frames[0].faces)
      fail(path + ": frame " + std::to_string(f) + " has another connectivity than frame 0; one " + extension_of(path) +
           " file holds one connectivity (write frames as OBJ or PLY instead)");
  for (size_t f = 0; f < frames.size(); ++f)
    for (size_t v = 0; v < frames[f].positions.size(); ++v)
      for (double c : frames[f].positions[v])
        if (!std::isfinite(static_cast<float>(c)))
          fail(path + ": frame " + std::to_string(f) + " vertex " + std::to_string(v) + " is beyond the range of a float");
  const std::string e = extension_of(path);
  if (e == ".pc2" || e == ".mdd") return write_point_cache(path, frames, times);
  if (e == ".gltf" || e == ".glb") return write_gltf(path, frames, times, options);
  if (e == ".wrl") return write_vrml(path, frames, times);
  fail(path + ": not an animation output (.gltf, .glb, .pc2, .mdd, .wrl)");
}

WeldMap weld_by_position(std::vector<Mesh>& frames) {
  WeldMap map;
  if (frames.empty()) return map;
  const size_t vertices = frames.front().positions.size();
  map.faces = frames.front().faces;
  // Two vertices are one when every frame has them at the same place: the key is the track.
  std::map<std::vector<double>, uint32_t> first_of_track;
  map.welded.resize(vertices);
  std::vector<uint32_t> kept;
  std::vector<double> track(3 * frames.size());
  for (size_t v = 0; v < vertices; ++v) {
    for (size_t f = 0; f < frames.size(); ++f)
      for (int a = 0; a < 3; ++a) track[3 * f + size_t(a)] = frames[f].positions[v][size_t(a)];
    const auto [it, inserted] = first_of_track.emplace(track, uint32_t(kept.size()));
    if (inserted) kept.push_back(uint32_t(v));
    map.welded[v] = it->second;
  }
  std::vector<std::array<uint32_t, 3>> faces;
  // Texture coordinates per corner follow the faces kept (their indices do not change).
  const bool textured = frames.front().face_texcoords.size() == map.faces.size() && !map.faces.empty();
  std::vector<std::array<uint32_t, 3>> face_texcoords;
  for (size_t f = 0; f < map.faces.size(); ++f) {
    const auto& face = map.faces[f];
    const std::array<uint32_t, 3> w{map.welded[face[0]], map.welded[face[1]], map.welded[face[2]]};
    if (w[0] != w[1] && w[1] != w[2] && w[0] != w[2]) {
      faces.push_back(w);
      if (textured) face_texcoords.push_back(frames.front().face_texcoords[f]);
    }
  }
  for (Mesh& frame : frames) {
    std::vector<std::array<double, 3>> positions;
    positions.reserve(kept.size());
    for (uint32_t v : kept) positions.push_back(frame.positions[v]);
    frame.positions = std::move(positions);
    frame.faces = faces;
    if (textured) frame.face_texcoords = face_texcoords;
  }
  return map;
}

namespace {

// A face's corners rotated so that its smallest vertex comes first (orientation kept).
std::array<uint32_t, 3> rotated_to_smallest(const std::array<uint32_t, 3>& f) {
  const int r = f[0] < f[1] ? (f[0] < f[2] ? 0 : 2) : (f[1] < f[2] ? 1 : 2);
  return {f[size_t(r)], f[size_t((r + 1) % 3)], f[size_t((r + 2) % 3)]};
}

// The texture coordinates of a welded frame per corner of the original faces. The frame's faces
// are the original ones over the welded vertices, less those welding closed up, though a decoder
// may list them in another order and start each at another corner: each original face takes the
// corners of the frame's face over the same vertices (the first of equal faces first), and a
// face that welding closed up the first values met of its vertices.
void unweld_texcoords(const Mesh& frame, const WeldMap& map, Mesh* out) {
  constexpr uint32_t kNone = ~uint32_t{0};
  std::multimap<std::array<uint32_t, 3>, uint32_t> faces_over;
  std::vector<uint32_t> first_value(frame.positions.size(), kNone);
  for (uint32_t f = 0; f < frame.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k)
      if (first_value[frame.faces[f][size_t(k)]] == kNone) first_value[frame.faces[f][size_t(k)]] = frame.face_texcoords[f][size_t(k)];
    faces_over.emplace(rotated_to_smallest(frame.faces[f]), f);
  }
  std::vector<std::array<uint32_t, 3>> corners;
  corners.reserve(map.faces.size());
  for (const auto& face : map.faces) {
    const std::array<uint32_t, 3> w{map.welded[face[0]], map.welded[face[1]], map.welded[face[2]]};
    std::array<uint32_t, 3> values{};
    const auto it = faces_over.find(rotated_to_smallest(w));
    if (it != faces_over.end()) {
      const uint32_t f = it->second;
      faces_over.erase(it);
      int r = 0;
      while (r < 3 && frame.faces[f][size_t(r)] != w[0]) ++r;
      for (int k = 0; k < 3; ++k) values[size_t(k)] = frame.face_texcoords[f][size_t((r + k) % 3)];
    } else {
      for (int k = 0; k < 3; ++k) values[size_t(k)] = first_value[w[size_t(k)]];
      if (values[0] == kNone || values[1] == kNone || values[2] == kNone) return;  // a vertex of no face: none
    }
    corners.push_back(values);
  }
  out->texcoords = frame.texcoords;
  out->face_texcoords = std::move(corners);
}

}  // namespace

Mesh unweld(const Mesh& frame, const WeldMap& map) {
  Mesh out;
  out.positions.reserve(map.welded.size());
  for (uint32_t w : map.welded) {
    if (w >= frame.positions.size())
      fail("the weld map refers to vertex " + std::to_string(w) + " but the frame has " +
           std::to_string(frame.positions.size()) + " (a map of another sequence?)");
    out.positions.push_back(frame.positions[w]);
  }
  out.faces = map.faces;
  if (!frame.face_texcoords.empty() && frame.face_texcoords.size() == frame.faces.size())
    unweld_texcoords(frame, map, &out);
  return out;
}

// Text: "d3dmc-weld-map 1", the vertex counts before and after, the face count, then one line
// per original vertex (its welded index) and one per original face (three original indices).
void write_weld_map(const std::string& path, const WeldMap& map) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail(path + ": cannot open for writing: " + system_error_text(errno));
  uint32_t welded_count = 0;
  for (uint32_t w : map.welded) welded_count = std::max(welded_count, w + 1);
  out << "d3dmc-weld-map 1\n" << map.welded.size() << ' ' << welded_count << ' ' << map.faces.size() << '\n';
  for (uint32_t w : map.welded) out << w << '\n';
  for (const auto& f : map.faces) out << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
  out.close();
  if (!out) {
    std::error_code ignored;
    fs::remove(path, ignored);
    fail(path + ": write failed: " + system_error_text(errno));
  }
}

WeldMap read_weld_map(const std::string& path) {
  const std::string data = read_binary_file(path, ReadOptions{});
  size_t line = 1;
  size_t cursor = 0;
  auto next = [&](const char* what) -> uint64_t {
    while (cursor < data.size() && (data[cursor] == ' ' || data[cursor] == '\n' || data[cursor] == '\r')) {
      if (data[cursor] == '\n') ++line;
      ++cursor;
    }
    const size_t start = cursor;
    while (cursor < data.size() && data[cursor] >= '0' && data[cursor] <= '9') ++cursor;
    if (start == cursor || cursor - start > 10)
      fail(path + ":" + std::to_string(line) + ": expected " + what + ", found " +
           quote_token(std::string_view(data).substr(start, std::min<size_t>(20, data.size() - start))));
    return std::stoull(data.substr(start, cursor - start));
  };
  const std::string magic = "d3dmc-weld-map 1\n";
  if (data.compare(0, magic.size(), magic) != 0) fail(path + ":1: not a d3dmc weld map (no 'd3dmc-weld-map 1' line)");
  cursor = magic.size();
  line = 2;
  WeldMap map;
  const uint64_t original = next("the vertex count"), welded = next("the welded vertex count"), faces = next("the face count");
  if (original > max_vertex_count || faces > max_vertex_count * 4) fail(path + ":2: counts out of range");
  map.welded.reserve(original);
  for (uint64_t v = 0; v < original; ++v) {
    const uint64_t w = next("a welded vertex index");
    if (w >= welded) fail(path + ":" + std::to_string(line) + ": welded index " + std::to_string(w) + " of " + std::to_string(welded));
    map.welded.push_back(uint32_t(w));
  }
  for (uint64_t f = 0; f < faces; ++f) {
    std::array<uint32_t, 3> face{};
    for (uint32_t& c : face) {
      const uint64_t i = next("a vertex index of a face");
      if (i >= original) fail(path + ":" + std::to_string(line) + ": vertex index " + std::to_string(i) + " of " + std::to_string(original));
      c = uint32_t(i);
    }
    map.faces.push_back(face);
  }
  return map;
}

}  // namespace d3dmc::meshio
