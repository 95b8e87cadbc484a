// OBJ and PLY reading: the format by the file name, the whole file read and handed to the
// reader of its format (obj_reader.cpp, ply_reader.cpp); writing is in mesh_writer.cpp and the
// frame sequences in frame_sequence.cpp.
//
// Both formats are parsed and written by meshio rather than by OpenMesh: OpenMesh's OBJ reader
// reports success on broken input (skipping unparsable lines, which shifts every later index,
// and dropping degenerate faces), and its PLY reader and writer go through float, so a double
// PLY would not round-trip. Every error names the file and, where known, the line or element.
#include "mesh_io.h"

#include <cerrno>
#include <cstdio>
#include <memory>

#include "meshio_internal.h"

namespace d3dmc::meshio {
namespace {

using namespace detail;

// ---------------------------------------------------------------------------------------------
// Whole-file input, in chunks

std::string byte_count_text(uint64_t bytes) {
  const double mib = double(bytes) / double(1 << 20);
  char text[64];
  std::snprintf(text, sizeof text, "%llu bytes (%.1f MiB)", static_cast<unsigned long long>(bytes), mib);
  return text;
}

[[noreturn]] void fail_too_large(const std::string& path, uint64_t bytes, bool at_least, uint64_t limit) {
  fail(path + ": " + (at_least ? "more than " : "") + byte_count_text(bytes) + ", above the limit of " +
       byte_count_text(limit) + " for one mesh file (--max-frame-size raises it)");
}

// Text formats have no NUL byte; finding one in the first chunk stops a sparse or binary file
// from being read whole.
[[noreturn]] void fail_nul_byte(const std::string& path, const std::string& data, size_t offset) {
  const auto line = 1 + std::count(data.begin(), data.begin() + static_cast<std::ptrdiff_t>(offset), '\n');
  fail(path + ":" + std::to_string(line) + ": NUL byte at byte offset " + std::to_string(offset) +
       ": not an OBJ text file");
}

std::string read_whole_file(const std::string& path, MeshFormat format, bool compressed, const ReadOptions& options) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) fail(path + ": cannot open: " + system_error_text(errno));

  std::string data;
  // The size is only a hint: the loop reads whatever is there (a file that grew, or one whose
  // size is unknown), and stops at the limit.
  std::error_code size_error;
  const auto size_hint = fs::file_size(path, size_error);
  if (!size_error && size_hint > options.max_file_bytes) fail_too_large(path, size_hint, false, options.max_file_bytes);
  constexpr size_t chunk = size_t{1} << 20;
  for (bool first = true;; first = false) {
    // The whole size is reserved once the first chunk was good (one byte more, so that the read
    // that finds the end needs no larger buffer).
    if (!first && !size_error && data.capacity() < size_hint + 1) data.reserve(static_cast<size_t>(size_hint) + 1);
    const size_t old_size = data.size();
    const size_t room = data.capacity() - old_size;
    const size_t want = first || room == 0 ? chunk : std::min(chunk, room);
    data.resize(old_size + want);
    const size_t got = std::fread(&data[old_size], 1, want, file.get());
    data.resize(old_size + got);
    if (got == 0) break;
    if (format == MeshFormat::obj && !compressed) {
      if (const void* nul = std::memchr(data.data() + old_size, '\0', got))
        fail_nul_byte(path, data, static_cast<size_t>(static_cast<const char*>(nul) - data.data()));
    }
    if (data.size() > options.max_file_bytes) fail_too_large(path, data.size(), true, options.max_file_bytes);
  }
  if (std::ferror(file.get())) fail(path + ": cannot read: " + system_error_text(errno));
  return data;
}

}  // namespace

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) {
      static constexpr char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[byte >> 4];
      out += hex[byte & 15];
    } else {
      out += c;
    }
  }
  return out;
}

Mesh parse_mesh(const std::string& name, const std::string& data) {
  const MeshFormat format = format_of(name);
  const Compression compression = compression_of(name);
  if (compression != Compression::none) {
    const std::string text = decompress(name, data, compression, ReadOptions{}.max_file_bytes);
    if (format == MeshFormat::obj)
      if (const void* nul = std::memchr(text.data(), '\0', text.size()))
        fail_nul_byte(name + " (decompressed)", text, static_cast<size_t>(static_cast<const char*>(nul) - text.data()));
    return format == MeshFormat::obj ? read_obj(name, text) : read_ply(name, text);
  }
  if (format == MeshFormat::obj) return read_obj(name, data);
  return read_ply(name, data);
}

Mesh read_mesh(const std::string& path, const ReadOptions& options) {
  const MeshFormat format = format_of(path);
  const Compression compression = compression_of(path);
  const std::string data = read_whole_file(path, format, compression != Compression::none, options);
  if (compression == Compression::none) return format == MeshFormat::obj ? read_obj(path, data) : read_ply(path, data);
  const std::string text = decompress(path, data, compression, options.max_file_bytes);
  if (format == MeshFormat::obj)
    if (const void* nul = std::memchr(text.data(), '\0', text.size()))
      fail_nul_byte(path + " (decompressed)", text, static_cast<size_t>(static_cast<const char*>(nul) - text.data()));
  return format == MeshFormat::obj ? read_obj(path, text) : read_ply(path, text);
}

}  // namespace d3dmc::meshio
