// Mesh sequence input and output: OBJ and PLY files (ascii and binary), read and written exactly
// (doubles round-trip) and validated strictly.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace d3dmc::meshio {

struct Mesh {
  std::vector<std::array<double, 3>> positions;
  std::vector<std::array<uint32_t, 3>> faces;  // triangles; polygons are fan-triangulated on read
  // Texture coordinates per face corner (OBJ's vt and f v/vt; PLY's face list texcoord, or its
  // vertex pair s t, u v, ... where face_texcoords equals faces): corner k of face f has
  // texcoords[ face_texcoords[ f ][ k ] ]. Both empty when the mesh has none; otherwise
  // face_texcoords has one entry per face. Several corners of one vertex may differ (seams).
  std::vector<std::array<double, 2>> texcoords;
  std::vector<std::array<uint32_t, 3>> face_texcoords;
};

// Every failure names the file and, where known, the line or element.
class MeshIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ReadOptions {
  // A file larger than this is refused before it is read (a frame of the largest level-2
  // sequence, 1 M vertices and 2 M faces, is far below it as OBJ).
  uint64_t max_file_bytes = uint64_t{512} << 20;
};

// Reads one .obj or .ply file (by extension, case-insensitive; NAME.obj.gz, NAME.ply.xz, ...
// are decompressed first, their decompressed size held to options.max_file_bytes). Vertex order, face order and
// each face's first corner are kept. The file is read in chunks; an OBJ file with a NUL byte
// is refused at the chunk that holds it, a file above options.max_file_bytes before reading.
Mesh read_mesh(const std::string& path, const ReadOptions& options = {});

// Parses the contents of a .obj or .ply file (format by the extension of `name`, which also
// names the file in error messages).
Mesh parse_mesh(const std::string& name, const std::string& data);

enum class PlyEncoding {
  binary_double,  // binary little-endian doubles: exact (the default)
  binary_float,   // binary little-endian floats: half the size, rounded to float
  ascii,          // text, each coordinate the shortest text that reads back as the same double
};

struct WriteOptions {
  PlyEncoding ply = PlyEncoding::binary_double;
  bool normals = false;  // add area-weighted vertex normals computed from the faces (OBJ vn, PLY nx ny nz)
};

// Writes .obj or .ply (by extension); OBJ coordinates with enough digits to round-trip a double.
void write_mesh(const std::string& path, const Mesh& mesh, const WriteOptions& options = {});

// Area-weighted, unit-length vertex normals of the faces (0 0 0 for a vertex of no face).
std::vector<std::array<double, 3>> compute_normals(const Mesh& mesh);

struct SequenceOptions {
  bool allow_gaps = false;  // a frame number missing from a numbered sequence is not an error
};

// The frames named by an input argument, in frame order:
//  - a folder: its mesh files (.obj, .ply, either may end in .gz or .xz). The frames are the
//    largest set of them whose names differ only in one number, the last run of digits of the
//    name (frame_1.obj, frame_0002.ply, ...), in the order of that number; a number missing
//    between the first and the last, or one given twice, is an error (a gap is not with
//    options.allow_gaps), and so are two such sets of the same size. Every other mesh file
//    (head-reference.obj beside frame_0000.obj ...) is skipped. When no two names are numbered
//    alike, every mesh file is a frame, sorted by name;
//  - a printf-style pattern with one integer conversion ("walk/frame_%04d.obj"): consecutive
//    indices from the first that exists (0 or 1); a file of the pattern beyond the first missing
//    index is an error (with options.allow_gaps, every file of the pattern in index order).
std::vector<std::string> list_sequence(const std::string& input, const SequenceOptions& options = {});

struct SkippedFile {
  std::string file;
  std::string reason;
};

struct SequenceListing {
  std::vector<std::string> frames;
  std::vector<SkippedFile> skipped;  // mesh files of a folder that are not its frames, and why
  std::vector<std::string> ignored;  // the folder's files that are not mesh files
};

// list_sequence with the files of a folder that were not taken.
SequenceListing scan_sequence(const std::string& input, const SequenceOptions& options = {});

// Error text with its control bytes (NUL, CR, escape, ...) and DEL written as \xNN, so that
// a message quoting a binary file stays one readable line.
std::string printable(std::string_view text);

// The file name of frame `index` under a printf-style pattern.
std::string format_pattern(const std::string& pattern, int index);

// The files that exist under a printf-style pattern, for any index, in index order (empty when
// the conversion is in a folder name).
std::vector<std::string> pattern_files(const std::string& pattern);

}  // namespace d3dmc::meshio
