// PLY reading, ascii and binary of either byte order; doubles kept exact. Texture coordinates
// come from a vertex pair (s t, u v, texture_u texture_v or texture_s texture_t) or, carrying
// seams, from a face list of two values per corner (texcoord, as MeshLab writes them).
#include "meshio_internal.h"

namespace d3dmc::meshio::detail {
namespace {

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
  int line = 0;  // of its declaration in the header, for messages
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
  // Texture coordinates: the per-corner list of the face element where there is one (it carries
  // seams), else a pair of vertex properties.
  std::optional<size_t> corner_texcoord_property;                 // within the face element
  std::optional<std::array<size_t, 2>> vertex_texcoord_property;  // within the vertex element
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

  // The header is ASCII lines ending in LF (or CR LF); a first line ended by a CR alone has
  // the classic Mac OS line endings, which the PLY format does not allow.
  if (data.size() > 4 && data.compare(0, 4, "ply\r") == 0 && data[4] != '\n')
    fail(path + ":1: PLY header lines end in CR alone (classic Mac OS line endings); PLY needs LF or CR LF");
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
        property = {std::string(words[3]), *item_type, true, *count_type, line_number};
      } else {
        if (words.size() != 2) fail_at("expected 'property <type> <name>'");
        const auto type = ply_type_from_name(words[0]);
        if (!type) fail_at("unknown property type " + quote_token(words[0]));
        property = {std::string(words[1]), *type, false, PlyType::uint8, line_number};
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

  // The pairs of names writers give vertex texture coordinates; the first pair the vertex has is
  // taken. One name of a pair without the other is an error rather than a coordinate of 0.
  static constexpr std::array<const char*, 2> texcoord_pairs[] = {
      {"s", "t"}, {"u", "v"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
  for (const auto& pair : texcoord_pairs) {
    const auto& properties = layout.vertex->properties;
    std::array<const PlyProperty*, 2> found{};
    for (int c = 0; c < 2; ++c) {
      const auto it = std::find_if(properties.begin(), properties.end(),
                                   [&](const PlyProperty& p) { return p.name == pair[c]; });
      if (it != properties.end()) found[c] = &*it;
    }
    if (!found[0] && !found[1]) continue;
    for (int c = 0; c < 2; ++c) {
      if (!found[c]) {
        fail(path + ":" + std::to_string(found[1 - c]->line) + ": vertex property '" + pair[1 - c] + "' without '" +
             pair[c] + "' (texture coordinates need both)");
      }
    }
    for (const PlyProperty* property : found) {
      if (property->is_list) {
        fail(path + ":" + std::to_string(property->line) + ": vertex property " + quote_token(property->name) +
             " is a list (a texture coordinate is one value)");
      }
    }
    if (!layout.vertex_texcoord_property) {
      layout.vertex_texcoord_property = {static_cast<size_t>(found[0] - properties.data()),
                                         static_cast<size_t>(found[1] - properties.data())};
    }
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
    const auto texcoord = std::find_if(properties.begin(), properties.end(),
                                       [](const PlyProperty& p) { return p.name == "texcoord"; });
    if (texcoord != properties.end()) {
      if (!texcoord->is_list) {
        fail(path + ":" + std::to_string(texcoord->line) +
             ": face property 'texcoord' is not a list (it holds 2 values per corner)");
      }
      layout.corner_texcoord_property = static_cast<size_t>(texcoord - properties.begin());
      layout.vertex_texcoord_property.reset();
    }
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

}  // namespace

Mesh read_ply(const std::string& path, const std::string& data) {
  const PlyHeader header = parse_ply_header(path, data);
  const PlyLayout layout = find_ply_layout(path, header);
  PlyValueSource source(path, data, header);

  Mesh mesh;
  const uint64_t vertex_count = layout.vertex->count;
  const bool vertex_texcoords = layout.face && layout.vertex_texcoord_property;
  const bool corner_texcoords = layout.face && layout.corner_texcoord_property;
  // Counts come from the file, so never reserve more than the body could possibly hold.
  mesh.positions.reserve(static_cast<size_t>(std::min<uint64_t>(vertex_count, data.size())));
  if (vertex_texcoords) mesh.texcoords.reserve(mesh.positions.capacity());
  if (layout.face) mesh.faces.reserve(static_cast<size_t>(std::min<uint64_t>(layout.face->count, data.size())));

  std::vector<uint32_t> corners;
  std::vector<double> corner_uv;            // the texcoord list of the current face
  std::vector<uint32_t> corner_uv_indices;  // where its pairs went in mesh.texcoords
  for (const PlyElement& element : header.elements) {
    const bool is_vertex = &element == layout.vertex;
    const bool is_face = &element == layout.face;
    // A record without properties takes no byte of a binary body: nothing to read, however many
    // the header counts (billions would otherwise be looped over).
    if (element.properties.empty() && header.encoding != PlyEncoding::ascii) continue;
    for (uint64_t record = 0; record < element.count; ++record) {
      source.begin_record(element, record);
      std::array<double, 3> position{};
      std::array<double, 2> uv{};
      corner_uv.clear();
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
            if (vertex_texcoords) {
              for (int c = 0; c < 2; ++c) {
                if ((*layout.vertex_texcoord_property)[c] == p) {
                  if (!std::isfinite(value)) source.fail_here("non-finite texture coordinate");
                  uv[c] = value;
                }
              }
            }
          }
          continue;
        }
        const double count = source.read(property.count_type);
        if (count < 0) source.fail_here("negative list length");
        const bool is_index_list = is_face && p == layout.index_list_property;
        const bool is_texcoord_list = is_face && corner_texcoords && p == *layout.corner_texcoord_property;
        if (is_index_list) {
          if (count < 3) source.fail_here("face needs at least 3 vertices, found " + std::to_string(static_cast<long long>(count)));
          corners.clear();
        }
        for (uint64_t item = 0; item < static_cast<uint64_t>(count); ++item) {
          const double value = source.read(property.type);
          if (is_texcoord_list) {
            if (!std::isfinite(value)) source.fail_here("non-finite texture coordinate");
            corner_uv.push_back(value);
          }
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
      // The texcoord list may come before or after vertex_indices: it is matched to the corners
      // once the whole record is read.
      if (is_face && corner_texcoords) {
        if (corner_uv.size() != 2 * corners.size()) {
          source.fail_here("texcoord list has " + std::to_string(corner_uv.size()) + " values, not 2 for each of its " +
                           std::to_string(corners.size()) + " corners");
        }
        if (mesh.texcoords.size() + corners.size() > max_vertex_count) source.fail_here("too many texture coordinates");
        corner_uv_indices.clear();
        for (size_t k = 0; k < corners.size(); ++k) {
          corner_uv_indices.push_back(static_cast<uint32_t>(mesh.texcoords.size()));
          mesh.texcoords.push_back({corner_uv[2 * k], corner_uv[2 * k + 1]});
        }
        append_fan(corner_uv_indices, mesh.face_texcoords);
      }
      source.end_record();
      if (is_vertex) {
        mesh.positions.push_back(position);
        if (vertex_texcoords) mesh.texcoords.push_back(uv);
      }
    }
  }
  source.finish();
  // Per-vertex texture coordinates: each corner takes its vertex's. None without faces (as OBJ).
  if (vertex_texcoords) mesh.face_texcoords = mesh.faces;
  if (mesh.faces.empty()) {
    mesh.texcoords.clear();
    mesh.face_texcoords.clear();
  }
  return mesh;
}

}  // namespace d3dmc::meshio::detail
