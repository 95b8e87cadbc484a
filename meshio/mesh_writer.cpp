// OBJ and PLY writing: every value round-trips, every write and close is checked.
#include "meshio_internal.h"

#include <cerrno>
#include <cstdio>
#include <fstream>

namespace d3dmc::meshio {
namespace {

using namespace detail;

// Buffers output and reports every failure, including those that only show at flush or close
// (a full disk). A file that could not be written completely is removed so that a truncated
// frame is never mistaken for a good one.
class OutputFile {
 public:
  explicit OutputFile(const std::string& path) : path_(path), file_(std::fopen(path.c_str(), "wb")) {
    if (!file_) fail(path_ + ": cannot open for writing: " + system_error_text(errno));
    buffer_.reserve(flush_threshold + 4096);
  }

  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  ~OutputFile() {
    if (file_) {
      std::fclose(file_);
      remove_partial_file();
    }
  }

  std::string& buffer() { return buffer_; }

  void flush_if_full() {
    if (buffer_.size() >= flush_threshold) flush();
  }

  void close() {
    flush();
    if (std::fflush(file_) != 0) fail_writing(errno);
    std::FILE* file = file_;
    file_ = nullptr;
    if (std::fclose(file) != 0) {
      const int error_number = errno;
      remove_partial_file();
      fail(path_ + ": write failed: " + system_error_text(error_number));
    }
  }

 private:
  static constexpr size_t flush_threshold = size_t{1} << 20;

  void flush() {
    if (buffer_.empty()) return;
    if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) fail_writing(errno);
    buffer_.clear();
  }

  [[noreturn]] void fail_writing(int error_number) {
    std::fclose(file_);
    file_ = nullptr;
    remove_partial_file();
    fail(path_ + ": write failed: " + system_error_text(error_number));
  }

  void remove_partial_file() const {
    // Only plain files: the path may name a device or a link the caller wants to keep.
    std::error_code ignored;
    if (fs::is_regular_file(fs::symlink_status(path_, ignored))) fs::remove(path_, ignored);
  }

  std::string path_;
  std::FILE* file_;
  std::string buffer_;
};

// Refuses what the readers would refuse, so that every file written can be read back.
void validate_for_writing(const std::string& path, const Mesh& mesh) {
  if (mesh.positions.empty()) fail(path + ": cannot write a mesh with no vertices");
  if (mesh.positions.size() > max_vertex_count) fail(path + ": too many vertices");
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    for (double coordinate : mesh.positions[v]) {
      if (!std::isfinite(coordinate)) fail(path + ": vertex " + std::to_string(v) + " has a non-finite coordinate");
    }
  }
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    for (uint32_t corner : face) {
      if (corner >= mesh.positions.size()) {
        fail(path + ": face " + std::to_string(f) + " refers to vertex " + std::to_string(corner) + " of " +
             std::to_string(mesh.positions.size()));
      }
    }
    if (face[0] == face[1] || face[1] == face[2] || face[0] == face[2]) {
      fail(path + ": face " + std::to_string(f) + " is degenerate (repeats a vertex)");
    }
  }
}

void append_shortest(std::string& out, double value) {
  // Shortest text that parses back to the same double.
  char text[32];
  const auto result = std::to_chars(std::begin(text), std::end(text), value);
  out.append(text, result.ptr);
}

void append_decimal(std::string& out, uint64_t value) {
  char text[24];
  const auto result = std::to_chars(std::begin(text), std::end(text), value);
  out.append(text, result.ptr);
}

// Area-weighted vertex normals of the faces (a vertex of no face gets 0 0 0).
std::vector<std::array<double, 3>> vertex_normals(const Mesh& mesh) {
  std::vector<std::array<double, 3>> normals(mesh.positions.size(), {0.0, 0.0, 0.0});
  for (const auto& face : mesh.faces) {
    const auto& a = mesh.positions[face[0]];
    const auto& b = mesh.positions[face[1]];
    const auto& c = mesh.positions[face[2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    for (uint32_t corner : face)
      for (int axis = 0; axis < 3; ++axis) normals[corner][axis] += n[axis];
  }
  for (auto& n : normals) {
    const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (length > 0 && std::isfinite(length))
      for (double& x : n) x /= length;
    else
      n = {0.0, 0.0, 0.0};
  }
  return normals;
}

void write_obj(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  OutputFile file(path);
  std::string& out = file.buffer();
  for (const auto& position : mesh.positions) {
    out += 'v';
    for (double coordinate : position) {
      out += ' ';
      append_shortest(out, coordinate);
    }
    out += '\n';
    file.flush_if_full();
  }
  if (options.normals) {
    for (const auto& normal : vertex_normals(mesh)) {
      out += "vn";
      for (double coordinate : normal) {
        out += ' ';
        append_shortest(out, static_cast<double>(static_cast<float>(coordinate)));
      }
      out += '\n';
      file.flush_if_full();
    }
  }
  // Texture coordinates per corner: vt lines, f v/vt (v/vt/vn with normals).
  const bool textured = !mesh.faces.empty() && mesh.face_texcoords.size() == mesh.faces.size();
  if (textured) {
    for (const auto& uv : mesh.texcoords) {
      out += "vt";
      for (double coordinate : uv) {
        out += ' ';
        append_shortest(out, coordinate);
      }
      out += '\n';
      file.flush_if_full();
    }
  }
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    out += 'f';
    for (int k = 0; k < 3; ++k) {
      const uint32_t corner = mesh.faces[f][k];
      out += ' ';
      append_decimal(out, uint64_t{corner} + 1);
      if (textured) {
        out += '/';
        append_decimal(out, uint64_t{mesh.face_texcoords[f][k]} + 1);
      }
      if (options.normals) {
        out += textured ? "/" : "//";
        append_decimal(out, uint64_t{corner} + 1);
      }
    }
    out += '\n';
    file.flush_if_full();
  }
  file.close();
}

void append_little_endian(std::string& out, uint64_t bits, size_t size) {
  for (size_t i = 0; i < size; ++i) out += static_cast<char>((bits >> (8 * i)) & 0xff);
}

void append_binary(std::string& out, double value, bool as_float) {
  if (as_float) {
    const float single = static_cast<float>(value);
    uint32_t bits = 0;
    std::memcpy(&bits, &single, sizeof bits);
    append_little_endian(out, bits, 4);
  } else {
    uint64_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    append_little_endian(out, bits, 8);
  }
}

// PLY: binary little-endian doubles (exact), binary floats, or ascii (shortest exact text).
void write_ply(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  const bool ascii = options.ply == PlyEncoding::ascii;
  const bool as_float = options.ply == PlyEncoding::binary_float;
  if (as_float)
    for (size_t v = 0; v < mesh.positions.size(); ++v)
      for (double coordinate : mesh.positions[v])
        if (!std::isfinite(static_cast<float>(coordinate)))
          fail(path + ": vertex " + std::to_string(v) + " has a coordinate beyond the range of a float");
  const std::vector<std::array<double, 3>> normals =
      options.normals ? vertex_normals(mesh) : std::vector<std::array<double, 3>>{};
  // Texture coordinates as vertex properties s and t, where every corner of a vertex has the
  // same one (no seam); a mesh with seams is written without them (OBJ and glTF keep them).
  std::vector<std::array<double, 2>> vertex_uv;
  if (!mesh.faces.empty() && mesh.face_texcoords.size() == mesh.faces.size()) {
    std::vector<int64_t> of_vertex(mesh.positions.size(), -1);
    bool seam = false;
    for (size_t f = 0; f < mesh.faces.size() && !seam; ++f)
      for (int k = 0; k < 3; ++k) {
        int64_t& t = of_vertex[mesh.faces[f][k]];
        const uint32_t uv = mesh.face_texcoords[f][k];
        if (t >= 0 && mesh.texcoords[size_t(t)] != mesh.texcoords[uv]) seam = true;
        t = uv;
      }
    if (!seam) {
      vertex_uv.assign(mesh.positions.size(), {0.0, 0.0});
      for (size_t v = 0; v < of_vertex.size(); ++v)
        if (of_vertex[v] >= 0) vertex_uv[v] = mesh.texcoords[size_t(of_vertex[v])];
    }
  }
  OutputFile file(path);
  std::string& out = file.buffer();
  out += ascii ? "ply\nformat ascii 1.0\nelement vertex " : "ply\nformat binary_little_endian 1.0\nelement vertex ";
  append_decimal(out, mesh.positions.size());
  const std::string type = ascii || !as_float ? "double" : "float";
  out += "\nproperty " + type + " x\nproperty " + type + " y\nproperty " + type + " z";
  if (options.normals) out += "\nproperty float nx\nproperty float ny\nproperty float nz";
  if (!vertex_uv.empty()) out += "\nproperty " + type + " s\nproperty " + type + " t";
  out += "\nelement face ";
  append_decimal(out, mesh.faces.size());
  out += "\nproperty list uchar uint vertex_indices\nend_header\n";
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    for (int axis = 0; axis < 3; ++axis) {
      const double coordinate = mesh.positions[v][axis];
      if (ascii) {
        if (axis) out += ' ';
        append_shortest(out, coordinate);
      } else {
        append_binary(out, coordinate, as_float);
      }
    }
    if (options.normals)
      for (int axis = 0; axis < 3; ++axis) {
        if (ascii) {
          out += ' ';
          append_shortest(out, static_cast<double>(static_cast<float>(normals[v][axis])));
        } else {
          append_binary(out, normals[v][axis], true);
        }
      }
    if (!vertex_uv.empty())
      for (int axis = 0; axis < 2; ++axis) {
        if (ascii) {
          out += ' ';
          append_shortest(out, vertex_uv[v][axis]);
        } else {
          append_binary(out, vertex_uv[v][axis], as_float);
        }
      }
    if (ascii) out += '\n';
    file.flush_if_full();
  }
  for (const auto& face : mesh.faces) {
    if (ascii) {
      out += '3';
      for (uint32_t corner : face) {
        out += ' ';
        append_decimal(out, corner);
      }
      out += '\n';
    } else {
      out += static_cast<char>(3);
      for (uint32_t corner : face) append_little_endian(out, corner, 4);
    }
    file.flush_if_full();
  }
  file.close();
}

}  // namespace

void write_mesh(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  const MeshFormat format = format_of(path);
  if (compression_of(path) != Compression::none) fail(path + ": frames are written uncompressed (.obj or .ply)");
  validate_for_writing(path, mesh);
  if (format == MeshFormat::obj) {
    write_obj(path, mesh, options);
  } else {
    write_ply(path, mesh, options);
  }
}

std::vector<std::array<double, 3>> compute_normals(const Mesh& mesh) { return vertex_normals(mesh); }

}  // namespace d3dmc::meshio

namespace d3dmc::meshio::detail {

void write_whole_file(const std::string& path, const std::string& bytes) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) fail(path + ": cannot open for writing: " + system_error_text(errno));
  file.write(bytes.data(), std::streamsize(bytes.size()));
  file.close();
  if (!file) {
    std::error_code ignored;
    fs::remove(path, ignored);
    fail(path + ": write failed: " + system_error_text(errno));
  }
}

}  // namespace d3dmc::meshio::detail
