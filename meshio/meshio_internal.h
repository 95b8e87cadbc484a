// What the OBJ and PLY readers, the writers and the sequence listing share: errors, tokens,
// number parsing, face checks and the format of a file name. Internal to meshio.
#pragma once

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "mesh_io.h"

namespace d3dmc::meshio::detail {

namespace fs = std::filesystem;

[[noreturn]] inline void fail(const std::string& message) { throw MeshIoError(message); }

inline std::string system_error_text(int error_number) { return std::strerror(error_number); }

// Writes a whole file at once; on a failed write the partial file is removed and the error
// names the path.
void write_whole_file(const std::string& path, const std::string& bytes);

inline std::string quote_token(std::string_view text) {
  // Keeps messages readable when a token is long binary garbage: cut, control bytes escaped.
  constexpr size_t max_shown = 40;
  std::string shown = printable(text.substr(0, max_shown));
  if (text.size() > max_shown) shown += "...";
  return "'" + shown + "'";
}

inline std::string lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

enum class MeshFormat { obj, ply };

// A frame file may be compressed: NAME.obj.gz, NAME.ply.xz (compressed.cpp).
enum class Compression { none, gzip, xz };
Compression compression_of(const fs::path& path);
// The contents of a compressed file, at most `limit` bytes once decompressed.
std::string decompress(const std::string& path, const std::string& data, Compression compression, uint64_t limit);

// The mesh format by the extension, under a compression extension if there is one.
inline std::optional<MeshFormat> format_from_extension(const fs::path& path) {
  const fs::path inner = compression_of(path) == Compression::none ? path : path.stem();
  const std::string extension = lowercase(inner.extension().string());
  if (extension == ".obj") return MeshFormat::obj;
  if (extension == ".ply") return MeshFormat::ply;
  return std::nullopt;
}

inline MeshFormat format_of(const std::string& path) {
  if (auto format = format_from_extension(path)) return *format;
  fail(path + ": unknown mesh file extension (expected .obj or .ply, either may end in .gz or .xz)");
}

// ---------------------------------------------------------------------------------------------
// Number parsing shared by the OBJ and ASCII PLY readers

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Splits one line into whitespace-separated tokens without allocating.
class Tokenizer {
 public:
  Tokenizer(const char* begin, const char* end) : cursor_(begin), end_(end) {}

  bool next(std::string_view& token) {
    while (cursor_ != end_ && is_space(*cursor_)) ++cursor_;
    if (cursor_ == end_) return false;
    const char* start = cursor_;
    while (cursor_ != end_ && !is_space(*cursor_)) ++cursor_;
    token = std::string_view(start, static_cast<size_t>(cursor_ - start));
    return true;
  }

 private:
  const char* cursor_;
  const char* end_;
};

enum class NumberStatus { ok, unparsable, out_of_range };

inline NumberStatus parse_double(std::string_view token, double& value) {
  const char* first = token.data();
  const char* last = first + token.size();
  // from_chars rejects the explicit '+' that some writers emit.
  if (first != last && *first == '+') {
    ++first;
    if (first != last && *first == '-') return NumberStatus::unparsable;
  }
  if (first == last) return NumberStatus::unparsable;
  const auto [end, error] = std::from_chars(first, last, value);
  if (end != last) return NumberStatus::unparsable;
  if (error == std::errc::result_out_of_range) {
    // from_chars also refuses values that merely underflow to zero or a subnormal; those are
    // fine, only overflow is an error.
    const std::string copy(first, last);
    const double rounded = std::strtod(copy.c_str(), nullptr);
    if (std::fabs(rounded) >= 1.0) return NumberStatus::out_of_range;
    value = rounded;
    return NumberStatus::ok;
  }
  return error == std::errc() ? NumberStatus::ok : NumberStatus::unparsable;
}

inline NumberStatus parse_integer(std::string_view token, long long& value) {
  const char* first = token.data();
  const char* last = first + token.size();
  if (first != last && *first == '+') {
    ++first;
    if (first != last && *first == '-') return NumberStatus::unparsable;
  }
  if (first == last) return NumberStatus::unparsable;
  const auto [end, error] = std::from_chars(first, last, value);
  if (end != last) return NumberStatus::unparsable;
  if (error == std::errc::result_out_of_range) return NumberStatus::out_of_range;
  return error == std::errc() ? NumberStatus::ok : NumberStatus::unparsable;
}

// ---------------------------------------------------------------------------------------------
// Face handling shared by both readers

// Returns a corner that appears more than once, if any.
inline std::optional<uint32_t> repeated_corner(const std::vector<uint32_t>& corners) {
  constexpr size_t small_polygon = 16;
  if (corners.size() <= small_polygon) {
    for (size_t i = 1; i < corners.size(); ++i) {
      for (size_t j = 0; j < i; ++j) {
        if (corners[i] == corners[j]) return corners[i];
      }
    }
    return std::nullopt;
  }
  // Sorting a copy keeps a huge polygon from costing quadratic time.
  std::vector<uint32_t> sorted = corners;
  std::sort(sorted.begin(), sorted.end());
  const auto repeated = std::adjacent_find(sorted.begin(), sorted.end());
  if (repeated == sorted.end()) return std::nullopt;
  return *repeated;
}

// Fans from the first corner so that a triangle comes back unchanged and a polygon's first
// corner stays the first corner of each of its triangles.
inline void append_fan(const std::vector<uint32_t>& corners, std::vector<std::array<uint32_t, 3>>& faces) {
  for (size_t i = 1; i + 1 < corners.size(); ++i) {
    faces.push_back({corners[0], corners[i], corners[i + 1]});
  }
}

inline constexpr uint64_t max_vertex_count = std::numeric_limits<uint32_t>::max();

// The two readers, over a file's whole contents; `path` names the file in messages.
Mesh read_obj(const std::string& path, const std::string& data);
Mesh read_ply(const std::string& path, const std::string& data);

}  // namespace d3dmc::meshio::detail
