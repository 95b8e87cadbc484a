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
// Whole-file input

std::string read_whole_file(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) fail(path + ": cannot open: " + system_error_text(errno));

  std::string data;
  // The size is only a hint for one exact read; the loop picks up anything beyond it (a file
  // that grew, or one whose size is unknown).
  std::error_code size_error;
  const auto size_hint = fs::file_size(path, size_error);
  if (!size_error && size_hint > 0) {
    data.resize(static_cast<size_t>(size_hint));
    data.resize(std::fread(&data[0], 1, data.size(), file.get()));
  }
  char chunk[1 << 16];
  for (size_t got; (got = std::fread(chunk, 1, sizeof chunk, file.get())) > 0;) data.append(chunk, got);
  if (std::ferror(file.get())) fail(path + ": cannot read: " + system_error_text(errno));
  return data;
}

}  // namespace

Mesh read_mesh(const std::string& path) {
  const MeshFormat format = format_of(path);
  const std::string data = read_whole_file(path);
  if (format == MeshFormat::obj) return read_obj(path, data);
  return read_ply(path, data);
}

Mesh parse_mesh(const std::string& name, const std::string& data) {
  if (format_of(name) == MeshFormat::obj) return read_obj(name, data);
  return read_ply(name, data);
}

}  // namespace d3dmc::meshio
