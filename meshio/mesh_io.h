// Mesh sequence input and output: OBJ and PLY files (ascii and binary), read and written exactly
// (doubles round-trip) and validated strictly.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace d3dmc::meshio {

struct Mesh {
  std::vector<std::array<double, 3>> positions;
  std::vector<std::array<uint32_t, 3>> faces;  // triangles; polygons are fan-triangulated on read
};

// Every failure names the file and, where known, the line or element.
class MeshIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads one .obj or .ply file (by extension, case-insensitive). Vertex order, face order and
// each face's first corner are kept.
Mesh read_mesh(const std::string& path);

// Parses the contents of a .obj or .ply file (format by the extension of `name`, which also
// names the file in error messages).
Mesh parse_mesh(const std::string& name, const std::string& data);

// Writes .obj or .ply (by extension); coordinates with enough digits to round-trip a double.
void write_mesh(const std::string& path, const Mesh& mesh);

// The frames named by an input argument, in frame order:
//  - a folder: its .obj and .ply files sorted by name;
//  - a printf-style pattern with one integer conversion ("walk/frame_%04d.obj"): consecutive
//    indices from the first that exists (0 or 1) up to the last consecutive one.
std::vector<std::string> list_sequence(const std::string& input);

// The file name of frame `index` under a printf-style pattern.
std::string format_pattern(const std::string& pattern, int index);

// The files that exist under a printf-style pattern, for any index, in index order (empty when
// the conversion is in a folder name).
std::vector<std::string> pattern_files(const std::string& pattern);

}  // namespace d3dmc::meshio
