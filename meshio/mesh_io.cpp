// OBJ and PLY reading and writing with strict validation, and frame sequence listing.
//
// Both formats are parsed and written by this file rather than by OpenMesh: OpenMesh's OBJ
// reader reports success on broken input (skipping unparsable lines, which shifts every later
// index, and dropping degenerate faces), and its PLY reader and writer go through float, so a
// double PLY would not round-trip. Every error names the file and, where known, the line or
// element.
#include "mesh_io.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string_view>
#include <system_error>

namespace d3dmc::meshio {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& message) { throw MeshIoError(message); }

std::string system_error_text(int error_number) { return std::strerror(error_number); }

std::string quote_token(std::string_view text) {
  // Keeps messages readable when a token is long binary garbage.
  constexpr size_t max_shown = 40;
  std::string shown(text.substr(0, max_shown));
  if (text.size() > max_shown) shown += "...";
  return "'" + shown + "'";
}

std::string lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

enum class MeshFormat { obj, ply };

std::optional<MeshFormat> format_from_extension(const fs::path& path) {
  const std::string extension = lowercase(path.extension().string());
  if (extension == ".obj") return MeshFormat::obj;
  if (extension == ".ply") return MeshFormat::ply;
  return std::nullopt;
}

MeshFormat format_of(const std::string& path) {
  if (auto format = format_from_extension(path)) return *format;
  fail(path + ": unknown mesh file extension (expected .obj or .ply)");
}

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

// ---------------------------------------------------------------------------------------------
// Number parsing shared by the OBJ and ASCII PLY readers

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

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

NumberStatus parse_double(std::string_view token, double& value) {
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

NumberStatus parse_integer(std::string_view token, long long& value) {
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
std::optional<uint32_t> repeated_corner(const std::vector<uint32_t>& corners) {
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
void append_fan(const std::vector<uint32_t>& corners, std::vector<std::array<uint32_t, 3>>& faces) {
  for (size_t i = 1; i + 1 < corners.size(); ++i) {
    faces.push_back({corners[0], corners[i], corners[i + 1]});
  }
}

constexpr uint64_t max_vertex_count = std::numeric_limits<uint32_t>::max();

// ---------------------------------------------------------------------------------------------
// OBJ reading

bool is_ignored_obj_keyword(std::string_view keyword) {
  // Attributes and grouping that do not change the triangle geometry.
  static constexpr std::string_view ignored[] = {"vt", "vn", "vp", "o", "g", "s", "usemtl", "mtllib", "l"};
  return std::find(std::begin(ignored), std::end(ignored), keyword) != std::end(ignored);
}

class ObjReader {
 public:
  ObjReader(const std::string& path, const std::string& data) : path_(path), data_(data) {}

  Mesh read() {
    reserve_from_line_counts();
    const char* cursor = data_.data();
    const char* const end = cursor + data_.size();
    while (cursor != end) {
      ++line_number_;
      const char* newline = static_cast<const char*>(std::memchr(cursor, '\n', static_cast<size_t>(end - cursor)));
      const char* line_end = newline ? newline : end;
      // A '#' can never be part of data, so everything after it is a comment.
      const char* comment = static_cast<const char*>(std::memchr(cursor, '#', static_cast<size_t>(line_end - cursor)));
      read_line(cursor, comment ? comment : line_end);
      cursor = newline ? newline + 1 : end;
    }
    check_forward_references();
    if (mesh_.positions.empty()) fail(path_ + ": no vertices");
    return std::move(mesh_);
  }

 private:
  [[noreturn]] void fail_here(const std::string& what) const {
    fail(path_ + ":" + std::to_string(line_number_) + ": " + what);
  }

  // A quick pass over line starts sizes the arrays once; growing them instead costs more than
  // the pass, mostly in fresh pages.
  void reserve_from_line_counts() {
    size_t vertex_lines = 0;
    size_t face_lines = 0;
    const char* cursor = data_.data();
    const char* const end = cursor + data_.size();
    while (cursor != end) {
      if (end - cursor >= 2 && (cursor[1] == ' ' || cursor[1] == '\t')) {
        vertex_lines += cursor[0] == 'v';
        face_lines += cursor[0] == 'f';
      }
      const char* newline = static_cast<const char*>(std::memchr(cursor, '\n', static_cast<size_t>(end - cursor)));
      cursor = newline ? newline + 1 : end;
    }
    mesh_.positions.reserve(vertex_lines);
    mesh_.faces.reserve(face_lines);
  }

  void read_line(const char* begin, const char* end) {
    Tokenizer tokens(begin, end);
    std::string_view keyword;
    if (!tokens.next(keyword)) return;
    if (keyword == "v") {
      read_vertex(tokens);
    } else if (keyword == "f") {
      read_face(tokens);
    } else if (!is_ignored_obj_keyword(keyword)) {
      fail_here("unknown keyword " + quote_token(keyword));
    }
  }

  double parse_number(std::string_view token) const {
    double value = 0.0;
    switch (parse_double(token, value)) {
      case NumberStatus::ok:
        return value;
      case NumberStatus::out_of_range:
        fail_here("number out of range " + quote_token(token));
      case NumberStatus::unparsable:
        break;
    }
    fail_here("unparsable number " + quote_token(token));
  }

  void read_vertex(Tokenizer& tokens) {
    std::array<double, 3> position{};
    std::string_view token;
    for (int axis = 0; axis < 3; ++axis) {
      if (!tokens.next(token)) fail_here("vertex needs 3 coordinates, found " + std::to_string(axis));
      position[axis] = parse_number(token);
      if (!std::isfinite(position[axis])) fail_here("non-finite coordinate " + quote_token(token));
    }
    // A homogeneous w or per-vertex colour may follow; they are dropped but must still be numbers.
    while (tokens.next(token)) parse_number(token);
    if (mesh_.positions.size() >= max_vertex_count) fail_here("too many vertices");
    mesh_.positions.push_back(position);
  }

  long long parse_index(std::string_view part, std::string_view token, const char* what) const {
    long long value = 0;
    if (parse_integer(part, value) != NumberStatus::ok) {
      fail_here(std::string("unparsable ") + what + " index in face corner " + quote_token(token));
    }
    if (value == 0) fail_here(std::string(what) + " index 0 in face corner " + quote_token(token) + " (indices start at 1)");
    return value;
  }

  // Accepts "v", "v/t", "v//n" and "v/t/n"; only the vertex index is kept.
  uint32_t parse_corner(std::string_view token) {
    const size_t first_slash = token.find('/');
    const std::string_view vertex_part = token.substr(0, first_slash);
    const long long raw = parse_index(vertex_part, token, "vertex");
    if (first_slash != std::string_view::npos) {
      const std::string_view rest = token.substr(first_slash + 1);
      const size_t second_slash = rest.find('/');
      const std::string_view texture_part = rest.substr(0, second_slash);
      if (second_slash == std::string_view::npos) {
        parse_index(texture_part, token, "texture");
      } else {
        if (!texture_part.empty()) parse_index(texture_part, token, "texture");
        parse_index(rest.substr(second_slash + 1), token, "normal");
      }
    }

    const uint64_t defined = mesh_.positions.size();
    if (raw < 0) {
      // Relative indices count back from the last vertex defined so far.
      if (static_cast<uint64_t>(-(raw + 1)) >= defined) {
        fail_here("relative vertex index " + std::to_string(raw) + " reaches before the first vertex (" +
                  std::to_string(defined) + " defined so far)");
      }
      return static_cast<uint32_t>(defined - static_cast<uint64_t>(-(raw + 1)) - 1);
    }
    const uint64_t index = static_cast<uint64_t>(raw) - 1;
    if (index >= max_vertex_count) fail_here("vertex index " + std::to_string(raw) + " out of range");
    // A vertex defined further down is allowed; whether it exists is known only at the end.
    if (index >= defined) forward_references_.push_back({line_number_, index});
    return static_cast<uint32_t>(index);
  }

  void read_face(Tokenizer& tokens) {
    corners_.clear();
    std::string_view token;
    while (tokens.next(token)) corners_.push_back(parse_corner(token));
    if (corners_.size() < 3) fail_here("face needs at least 3 vertices, found " + std::to_string(corners_.size()));
    if (const auto repeated = repeated_corner(corners_)) {
      fail_here("degenerate face: vertex " + std::to_string(*repeated + 1) + " appears more than once");
    }
    append_fan(corners_, mesh_.faces);
  }

  void check_forward_references() {
    for (const ForwardReference& reference : forward_references_) {
      if (reference.index >= mesh_.positions.size()) {
        line_number_ = reference.line;
        fail_here("vertex index " + std::to_string(reference.index + 1) + " out of range (file has " +
                  std::to_string(mesh_.positions.size()) + " vertices)");
      }
    }
  }

  struct ForwardReference {
    int line;
    uint64_t index;
  };

  const std::string& path_;
  const std::string& data_;
  int line_number_ = 0;
  Mesh mesh_;
  std::vector<uint32_t> corners_;
  std::vector<ForwardReference> forward_references_;
};

// ---------------------------------------------------------------------------------------------
// PLY reading

enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

std::optional<PlyType> ply_type_from_name(std::string_view name) {
  if (name == "char" || name == "int8") return PlyType::int8;
  if (name == "uchar" || name == "uint8") return PlyType::uint8;
  if (name == "short" || name == "int16") return PlyType::int16;
  if (name == "ushort" || name == "uint16") return PlyType::uint16;
  if (name == "int" || name == "int32") return PlyType::int32;
  if (name == "uint" || name == "uint32") return PlyType::uint32;
  if (name == "float" || name == "float32") return PlyType::float32;
  if (name == "double" || name == "float64") return PlyType::float64;
  return std::nullopt;
}

size_t ply_type_size(PlyType type) {
  switch (type) {
    case PlyType::int8:
    case PlyType::uint8:
      return 1;
    case PlyType::int16:
    case PlyType::uint16:
      return 2;
    case PlyType::int32:
    case PlyType::uint32:
    case PlyType::float32:
      return 4;
    case PlyType::float64:
      return 8;
  }
  return 0;
}

bool is_integer_type(PlyType type) { return type != PlyType::float32 && type != PlyType::float64; }

void integer_type_range(PlyType type, double& low, double& high) {
  switch (type) {
    case PlyType::int8: low = -128; high = 127; return;
    case PlyType::uint8: low = 0; high = 255; return;
    case PlyType::int16: low = -32768; high = 32767; return;
    case PlyType::uint16: low = 0; high = 65535; return;
    case PlyType::int32: low = -2147483648.0; high = 2147483647.0; return;
    case PlyType::uint32: low = 0; high = 4294967295.0; return;
    case PlyType::float32:
    case PlyType::float64: break;
  }
  low = -std::numeric_limits<double>::infinity();
  high = std::numeric_limits<double>::infinity();
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;  // the item type for a list
  bool is_list = false;
  PlyType count_type = PlyType::uint8;
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyEncoding { ascii, binary_little_endian, binary_big_endian };

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::ascii;
  std::vector<PlyElement> elements;
  size_t body_offset = 0;
  int body_first_line = 0;  // line number of the first body line, for ASCII messages
};

// Where each needed value sits in a record; other properties are read and dropped.
struct PlyLayout {
  const PlyElement* vertex = nullptr;
  const PlyElement* face = nullptr;
  std::array<size_t, 3> coordinate_property{};  // x, y, z within the vertex element
  size_t index_list_property = 0;               // within the face element
};

PlyHeader parse_ply_header(const std::string& path, const std::string& data) {
  PlyHeader header;
  const char* const begin = data.data();
  const char* const end = begin + data.size();
  const char* cursor = begin;
  int line_number = 0;
  bool saw_format = false;

  auto fail_at = [&](const std::string& what) {
    fail(path + ":" + std::to_string(line_number) + ": " + what);
  };

  for (;;) {
    if (cursor == end) fail(path + ": PLY header has no end_header line");
    ++line_number;
    const char* newline = static_cast<const char*>(std::memchr(cursor, '\n', static_cast<size_t>(end - cursor)));
    if (!newline) fail(path + ": PLY header has no end_header line");
    Tokenizer tokens(cursor, newline);
    cursor = newline + 1;

    std::string_view keyword;
    const bool has_keyword = tokens.next(keyword);
    if (line_number == 1) {
      std::string_view extra;
      if (!has_keyword || keyword != "ply" || tokens.next(extra)) fail_at("not a PLY file (first line is not 'ply')");
      continue;
    }
    if (!has_keyword) fail_at("blank line in PLY header");

    std::vector<std::string_view> words;
    for (std::string_view word; tokens.next(word);) words.push_back(word);

    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      if (!words.empty()) fail_at("unexpected text after end_header");
      break;
    }
    if (keyword == "format") {
      if (saw_format) fail_at("second format line");
      if (words.size() != 2 || words[1] != "1.0") fail_at("expected 'format <encoding> 1.0'");
      if (words[0] == "ascii") {
        header.encoding = PlyEncoding::ascii;
      } else if (words[0] == "binary_little_endian") {
        header.encoding = PlyEncoding::binary_little_endian;
      } else if (words[0] == "binary_big_endian") {
        header.encoding = PlyEncoding::binary_big_endian;
      } else {
        fail_at("unknown PLY format " + quote_token(words[0]));
      }
      saw_format = true;
    } else if (keyword == "element") {
      if (words.size() != 2) fail_at("expected 'element <name> <count>'");
      long long count = 0;
      if (parse_integer(words[1], count) != NumberStatus::ok || count < 0) {
        fail_at("bad element count " + quote_token(words[1]));
      }
      for (const PlyElement& element : header.elements) {
        if (element.name == words[0]) fail_at("element " + quote_token(words[0]) + " declared twice");
      }
      header.elements.push_back({std::string(words[0]), static_cast<uint64_t>(count), {}});
    } else if (keyword == "property") {
      if (header.elements.empty()) fail_at("property before any element");
      PlyProperty property;
      if (!words.empty() && words[0] == "list") {
        if (words.size() != 4) fail_at("expected 'property list <count type> <item type> <name>'");
        const auto count_type = ply_type_from_name(words[1]);
        const auto item_type = ply_type_from_name(words[2]);
        if (!count_type || !is_integer_type(*count_type)) fail_at("bad list count type " + quote_token(words[1]));
        if (!item_type) fail_at("unknown property type " + quote_token(words[2]));
        property = {std::string(words[3]), *item_type, true, *count_type};
      } else {
        if (words.size() != 2) fail_at("expected 'property <type> <name>'");
        const auto type = ply_type_from_name(words[0]);
        if (!type) fail_at("unknown property type " + quote_token(words[0]));
        property = {std::string(words[1]), *type, false, PlyType::uint8};
      }
      for (const PlyProperty& existing : header.elements.back().properties) {
        if (existing.name == property.name) fail_at("property " + quote_token(property.name) + " declared twice");
      }
      header.elements.back().properties.push_back(property);
    } else {
      fail_at("unknown PLY header keyword " + quote_token(keyword));
    }
  }
  if (!saw_format) fail(path + ": PLY header has no format line");
  header.body_offset = static_cast<size_t>(cursor - begin);
  header.body_first_line = line_number + 1;
  return header;
}

PlyLayout find_ply_layout(const std::string& path, const PlyHeader& header) {
  PlyLayout layout;
  for (const PlyElement& element : header.elements) {
    if (element.name == "vertex") layout.vertex = &element;
    if (element.name == "face") layout.face = &element;
  }
  if (!layout.vertex || layout.vertex->count == 0) fail(path + ": no vertices");
  if (layout.vertex->count > max_vertex_count) fail(path + ": too many vertices");

  static constexpr const char* axis_names[] = {"x", "y", "z"};
  for (int axis = 0; axis < 3; ++axis) {
    const auto& properties = layout.vertex->properties;
    const auto found = std::find_if(properties.begin(), properties.end(),
                                    [&](const PlyProperty& p) { return p.name == axis_names[axis]; });
    if (found == properties.end()) fail(path + ": vertex element has no '" + axis_names[axis] + "' property");
    if (found->is_list) fail(path + ": vertex property '" + axis_names[axis] + "' is a list");
    layout.coordinate_property[axis] = static_cast<size_t>(found - properties.begin());
  }

  if (layout.face) {
    const auto& properties = layout.face->properties;
    const auto found = std::find_if(properties.begin(), properties.end(), [](const PlyProperty& p) {
      return p.name == "vertex_indices" || p.name == "vertex_index";
    });
    if (found == properties.end()) fail(path + ": face element has no vertex_indices property");
    if (!found->is_list || !is_integer_type(found->type)) {
      fail(path + ": face property " + quote_token(found->name) + " is not a list of integers");
    }
    layout.index_list_property = static_cast<size_t>(found - properties.begin());
  }
  return layout;
}

// Supplies the values of the PLY body one at a time, in either encoding.
class PlyValueSource {
 public:
  PlyValueSource(const std::string& path, const std::string& data, const PlyHeader& header)
      : path_(path),
        encoding_(header.encoding),
        cursor_(data.data() + header.body_offset),
        end_(data.data() + data.size()),
        next_line_(header.body_first_line) {}

  void begin_record(const PlyElement& element, uint64_t record) {
    element_ = &element;
    record_ = record;
    if (encoding_ == PlyEncoding::ascii) next_ascii_record_line();
  }

  void end_record() {
    if (encoding_ != PlyEncoding::ascii) return;
    std::string_view extra;
    if (line_tokens_.next(extra)) fail_here("unexpected value " + quote_token(extra) + " at end of record");
  }

  double read(PlyType type) { return encoding_ == PlyEncoding::ascii ? read_ascii(type) : read_binary(type); }

  void finish() {
    if (encoding_ == PlyEncoding::ascii) {
      for (; cursor_ != end_; ++cursor_) {
        if (*cursor_ == '\n') {
          ++next_line_;
        } else if (!is_space(*cursor_)) {
          fail(path_ + ":" + std::to_string(next_line_) + ": unexpected data after the last element");
        }
      }
    } else if (cursor_ != end_) {
      fail(path_ + ": " + std::to_string(end_ - cursor_) + " unexpected bytes after the last element");
    }
  }

  [[noreturn]] void fail_here(const std::string& what) const {
    std::string where = path_;
    if (encoding_ == PlyEncoding::ascii) where += ":" + std::to_string(record_line_);
    fail(where + ": " + element_->name + " " + std::to_string(record_) + ": " + what);
  }

 private:
  // Each ASCII record is one line; blank lines between records are tolerated.
  void next_ascii_record_line() {
    for (;;) {
      record_line_ = next_line_;
      if (cursor_ == end_) fail_here("file ends early");
      const char* newline = static_cast<const char*>(std::memchr(cursor_, '\n', static_cast<size_t>(end_ - cursor_)));
      const char* line_end = newline ? newline : end_;
      line_tokens_ = Tokenizer(cursor_, line_end);
      cursor_ = newline ? newline + 1 : end_;
      if (newline) ++next_line_;
      Tokenizer probe = line_tokens_;
      std::string_view token;
      if (probe.next(token)) return;
    }
  }

  double read_ascii(PlyType type) {
    std::string_view token;
    if (!line_tokens_.next(token)) fail_here("record has too few values");
    double value = 0.0;
    if (is_integer_type(type)) {
      long long integer = 0;
      if (parse_integer(token, integer) != NumberStatus::ok) fail_here("unparsable integer " + quote_token(token));
      value = static_cast<double>(integer);
      double low = 0.0;
      double high = 0.0;
      integer_type_range(type, low, high);
      if (value < low || value > high) fail_here("value " + quote_token(token) + " out of range for its type");
    } else if (parse_double(token, value) != NumberStatus::ok) {
      fail_here("unparsable number " + quote_token(token));
    }
    return value;
  }

  double read_binary(PlyType type) {
    const size_t size = ply_type_size(type);
    if (static_cast<size_t>(end_ - cursor_) < size) fail_here("file ends early");
    uint64_t bits = 0;
    const auto* bytes = reinterpret_cast<const unsigned char*>(cursor_);
    for (size_t i = 0; i < size; ++i) {
      const size_t shift = encoding_ == PlyEncoding::binary_little_endian ? i : size - 1 - i;
      bits |= static_cast<uint64_t>(bytes[i]) << (8 * shift);
    }
    cursor_ += size;
    switch (type) {
      case PlyType::int8: return static_cast<int8_t>(bits);
      case PlyType::uint8: return static_cast<uint8_t>(bits);
      case PlyType::int16: return static_cast<int16_t>(bits);
      case PlyType::uint16: return static_cast<uint16_t>(bits);
      case PlyType::int32: return static_cast<int32_t>(bits);
      case PlyType::uint32: return static_cast<uint32_t>(bits);
      case PlyType::float32: {
        const uint32_t narrow = static_cast<uint32_t>(bits);
        float value = 0.0f;
        std::memcpy(&value, &narrow, sizeof value);
        return value;
      }
      case PlyType::float64: {
        double value = 0.0;
        std::memcpy(&value, &bits, sizeof value);
        return value;
      }
    }
    return 0.0;
  }

  const std::string& path_;
  PlyEncoding encoding_;
  const char* cursor_;
  const char* end_;
  int next_line_;        // line number of the first unread line
  int record_line_ = 0;  // line number of the current record, for messages
  Tokenizer line_tokens_{nullptr, nullptr};
  const PlyElement* element_ = nullptr;
  uint64_t record_ = 0;
};

Mesh read_ply(const std::string& path, const std::string& data) {
  const PlyHeader header = parse_ply_header(path, data);
  const PlyLayout layout = find_ply_layout(path, header);
  PlyValueSource source(path, data, header);

  Mesh mesh;
  const uint64_t vertex_count = layout.vertex->count;
  // Counts come from the file, so never reserve more than the body could possibly hold.
  mesh.positions.reserve(static_cast<size_t>(std::min<uint64_t>(vertex_count, data.size())));
  if (layout.face) mesh.faces.reserve(static_cast<size_t>(std::min<uint64_t>(layout.face->count, data.size())));

  std::vector<uint32_t> corners;
  for (const PlyElement& element : header.elements) {
    const bool is_vertex = &element == layout.vertex;
    const bool is_face = &element == layout.face;
    for (uint64_t record = 0; record < element.count; ++record) {
      source.begin_record(element, record);
      std::array<double, 3> position{};
      for (size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& property = element.properties[p];
        if (!property.is_list) {
          const double value = source.read(property.type);
          if (is_vertex) {
            for (int axis = 0; axis < 3; ++axis) {
              if (layout.coordinate_property[axis] == p) {
                if (!std::isfinite(value)) source.fail_here("non-finite coordinate");
                position[axis] = value;
              }
            }
          }
          continue;
        }
        const double count = source.read(property.count_type);
        if (count < 0) source.fail_here("negative list length");
        const bool is_index_list = is_face && p == layout.index_list_property;
        if (is_index_list) {
          if (count < 3) source.fail_here("face needs at least 3 vertices, found " + std::to_string(static_cast<long long>(count)));
          corners.clear();
        }
        for (uint64_t item = 0; item < static_cast<uint64_t>(count); ++item) {
          const double value = source.read(property.type);
          if (!is_index_list) continue;
          if (value < 0 || value >= static_cast<double>(vertex_count)) {
            source.fail_here("vertex index " + std::to_string(static_cast<long long>(value)) +
                             " out of range (file has " + std::to_string(vertex_count) + " vertices)");
          }
          corners.push_back(static_cast<uint32_t>(value));
        }
        if (is_index_list) {
          if (const auto repeated = repeated_corner(corners)) {
            source.fail_here("degenerate face: vertex " + std::to_string(*repeated) + " appears more than once");
          }
          append_fan(corners, mesh.faces);
        }
      }
      source.end_record();
      if (is_vertex) mesh.positions.push_back(position);
    }
  }
  source.finish();
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// Output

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

// ---------------------------------------------------------------------------------------------
// Frame patterns

struct FramePattern {
  std::string prefix;  // with "%%" already turned into "%"
  std::string suffix;
  bool zero_pad = false;
  int width = 0;
};

// Returns nothing when the text has no conversion at all (only literal text and "%%").
std::optional<FramePattern> parse_frame_pattern(const std::string& text) {
  FramePattern pattern;
  bool has_conversion = false;
  std::string* part = &pattern.prefix;
  for (size_t i = 0; i < text.size();) {
    if (text[i] != '%') {
      *part += text[i++];
      continue;
    }
    if (i + 1 < text.size() && text[i + 1] == '%') {
      *part += '%';
      i += 2;
      continue;
    }
    const size_t start = i++;
    bool zero_pad = false;
    if (i < text.size() && text[i] == '0') {
      zero_pad = true;
      ++i;
    }
    int width = 0;
    const size_t width_start = i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
      if (width <= 1000) width = width * 10 + (text[i] - '0');  // capped; only the limit check below matters
      ++i;
    }
    if (i >= text.size() || text[i] != 'd' || (i > width_start && text[width_start] == '0')) {
      const size_t shown_end = std::min(text.size(), i + 1);
      fail("frame pattern '" + text + "': unsupported conversion " + quote_token(text.substr(start, shown_end - start)) +
           " (use %d, %Nd or %0Nd, and %% for a literal percent sign)");
    }
    ++i;
    if (has_conversion) fail("frame pattern '" + text + "': more than one conversion");
    if (width > 32) fail("frame pattern '" + text + "': field width above 32");
    has_conversion = true;
    pattern.zero_pad = zero_pad;
    pattern.width = width;
    part = &pattern.suffix;
  }
  if (!has_conversion) return std::nullopt;
  return pattern;
}

std::string expand(const FramePattern& pattern, int index) {
  char number[48];
  std::snprintf(number, sizeof number, pattern.zero_pad ? "%0*d" : "%*d", pattern.width, index);
  return pattern.prefix + number + pattern.suffix;
}

bool is_existing_file(const std::string& path) {
  std::error_code ignored;
  return fs::is_regular_file(path, ignored);
}

std::vector<std::string> list_folder(const std::string& folder) {
  std::vector<std::string> names;
  std::error_code error;
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    std::error_code entry_error;
    if (!it->is_regular_file(entry_error)) continue;
    if (format_from_extension(it->path())) names.push_back(it->path().filename().string());
  }
  if (error) fail(folder + ": cannot list folder: " + error.message());
  if (names.empty()) fail(folder + ": folder has no .obj or .ply files");
  // Plain name order: frame numbers must be zero-padded to sort in frame order.
  std::sort(names.begin(), names.end());
  std::vector<std::string> paths;
  paths.reserve(names.size());
  for (const std::string& name : names) paths.push_back((fs::path(folder) / name).string());
  return paths;
}

}  // namespace

Mesh read_mesh(const std::string& path) {
  const MeshFormat format = format_of(path);
  const std::string data = read_whole_file(path);
  if (format == MeshFormat::obj) return ObjReader(path, data).read();
  return read_ply(path, data);
}

Mesh parse_mesh(const std::string& name, const std::string& data) {
  if (format_of(name) == MeshFormat::obj) return ObjReader(name, data).read();
  return read_ply(name, data);
}

void write_mesh(const std::string& path, const Mesh& mesh) {
  const MeshFormat format = format_of(path);
  validate_for_writing(path, mesh);
  if (format == MeshFormat::obj) {
    write_obj(path, mesh);
  } else {
    write_ply(path, mesh);
  }
}

std::vector<std::string> list_sequence(const std::string& input) {
  std::error_code ignored;
  if (fs::is_directory(input, ignored)) return list_folder(input);

  if (const auto pattern = parse_frame_pattern(input)) {
    int index = 0;
    if (!is_existing_file(expand(*pattern, index))) index = 1;
    if (!is_existing_file(expand(*pattern, index))) {
      fail(input + ": no first frame (neither " + expand(*pattern, 0) + " nor " + expand(*pattern, 1) + " exists)");
    }
    std::vector<std::string> frames;
    for (std::string frame = expand(*pattern, index); is_existing_file(frame); frame = expand(*pattern, ++index)) {
      frames.push_back(frame);
      if (index == std::numeric_limits<int>::max()) break;
    }
    return frames;
  }

  if (is_existing_file(input)) return {input};
  fail(input + ": no such file, folder or frame pattern");
}

std::string format_pattern(const std::string& pattern, int index) {
  const auto parsed = parse_frame_pattern(pattern);
  if (!parsed) fail("frame pattern '" + pattern + "': no %d conversion");
  return expand(*parsed, index);
}

std::vector<std::string> pattern_files(const std::string& pattern) {
  const auto parsed = parse_frame_pattern(pattern);
  if (!parsed) fail("frame pattern '" + pattern + "': no %d conversion");
  if (parsed->suffix.find('/') != std::string::npos) return {};
  const size_t slash = parsed->prefix.rfind('/');
  const std::string folder = slash == std::string::npos ? "." : parsed->prefix.substr(0, slash + 1);
  const std::string name_prefix = slash == std::string::npos ? parsed->prefix : parsed->prefix.substr(slash + 1);
  std::vector<std::pair<long long, std::string>> found;
  std::error_code error;
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    std::error_code kind_error;
    if (it->is_directory(kind_error)) continue;
    const std::string name = it->path().filename().string();
    if (name.size() <= name_prefix.size() + parsed->suffix.size() || name.compare(0, name_prefix.size(), name_prefix) != 0 ||
        name.compare(name.size() - parsed->suffix.size(), parsed->suffix.size(), parsed->suffix) != 0)
      continue;
    std::string number = name.substr(name_prefix.size(), name.size() - name_prefix.size() - parsed->suffix.size());
    const size_t first = number.find_first_not_of(' ');
    if (first == std::string::npos || number.size() - first > 10 ||
        number.find_first_not_of("0123456789", first) != std::string::npos)
      continue;
    const long long index = std::stoll(number.substr(first));
    if (index > std::numeric_limits<int>::max()) continue;
    const std::string path = expand(*parsed, int(index));
    if (fs::path(path).filename().string() != name) continue;
    found.emplace_back(index, path);
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> paths;
  for (auto& [index, path] : found) paths.push_back(path);
  return paths;
}

}  // namespace d3dmc::meshio
