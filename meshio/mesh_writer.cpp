// OBJ and PLY writing: every value round-trips, every write and close is checked.
#include "meshio_internal.h"

#include <cerrno>
#include <cstdio>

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

void write_obj(const std::string& path, const Mesh& mesh) {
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
  for (const auto& face : mesh.faces) {
    out += 'f';
    for (uint32_t corner : face) {
      out += ' ';
      append_decimal(out, uint64_t{corner} + 1);
    }
    out += '\n';
    file.flush_if_full();
  }
  file.close();
}

void append_little_endian(std::string& out, uint64_t bits, size_t size) {
  for (size_t i = 0; i < size; ++i) out += static_cast<char>((bits >> (8 * i)) & 0xff);
}

void write_ply(const std::string& path, const Mesh& mesh) {
  OutputFile file(path);
  std::string& out = file.buffer();
  out += "ply\nformat binary_little_endian 1.0\nelement vertex ";
  append_decimal(out, mesh.positions.size());
  out += "\nproperty double x\nproperty double y\nproperty double z\nelement face ";
  append_decimal(out, mesh.faces.size());
  out += "\nproperty list uchar uint vertex_indices\nend_header\n";
  for (const auto& position : mesh.positions) {
    for (double coordinate : position) {
      uint64_t bits = 0;
      std::memcpy(&bits, &coordinate, sizeof bits);
      append_little_endian(out, bits, 8);
    }
    file.flush_if_full();
  }
  for (const auto& face : mesh.faces) {
    out += static_cast<char>(3);
    for (uint32_t corner : face) append_little_endian(out, corner, 4);
    file.flush_if_full();
  }
  file.close();
}

}  // namespace

void write_mesh(const std::string& path, const Mesh& mesh) {
  const MeshFormat format = format_of(path);
  validate_for_writing(path, mesh);
  if (format == MeshFormat::obj) {
    write_obj(path, mesh);
  } else {
    write_ply(path, mesh);
  }
}

}  // namespace d3dmc::meshio
