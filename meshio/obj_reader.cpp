// OBJ reading: strict, so that no broken line can shift a later index.
#include "meshio_internal.h"

namespace d3dmc::meshio::detail {
namespace {

bool is_ignored_obj_keyword(std::string_view keyword) {
  // Attributes and grouping that do not change the triangle geometry.
  static constexpr std::string_view ignored[] = {"vn", "vp", "o", "g", "s", "usemtl", "mtllib", "l"};
  return std::find(std::begin(ignored), std::end(ignored), keyword) != std::end(ignored);
}

// Face lines read on this thread and what each gave: the frames of an animation repeat their
// connectivity, and a face line of the same text, read with as many vertices and texture
// coordinates defined before it, gives the same faces (the line number enters only error
// messages and forward references, and a line that failed or referred forward is not kept).
// The n-th face line of a file is looked up as the n-th kept; from the first that differs, the
// file's own lines replace the rest.
struct FaceLineCache {
  struct Line {
    size_t text_begin, text_size;   // in text
    uint64_t positions, texcoords;  // defined before the line
    size_t faces_begin, faces_end;  // in faces and face_texcoords
    bool textured;                  // its fan in face_texcoords too
  };
  std::string text;
  std::vector<Line> lines;
  std::vector<std::array<uint32_t, 3>> faces, face_texcoords;

  // The first count lines kept.
  void truncate(size_t count) {
    if (count >= lines.size()) return;
    text.resize(lines[count].text_begin);
    faces.resize(lines[count].faces_begin);
    face_texcoords.resize(lines[count].faces_begin);
    lines.resize(count);
  }
};

class ObjReader {
 public:
  ObjReader(const std::string& path, const std::string& data) : path_(path), data_(data) {}

  Mesh read() {
    thread_local FaceLineCache cache;
    cache_ = &cache;
    return read_lines();
  }

 private:
  Mesh read_lines() {
    // Lines end in LF or CR LF (the CR is then blank space); a file with CRs and no LF at all
    // has the classic Mac OS line endings, CR alone.
    const size_t size = data_.size();
    if (size > 0 && !std::memchr(data_.data(), '\n', size) && std::memchr(data_.data(), '\r', size)) newline_ = '\r';
    reserve_from_line_counts();
    const char* cursor = data_.data();
    const char* const end = cursor + data_.size();
    while (cursor != end) {
      ++line_number_;
      const char* newline = static_cast<const char*>(std::memchr(cursor, newline_, static_cast<size_t>(end - cursor)));
      const char* line_end = newline ? newline : end;
      // A '#' can never be part of data, so everything after it is a comment.
      const char* comment = static_cast<const char*>(std::memchr(cursor, '#', static_cast<size_t>(line_end - cursor)));
      read_line(cursor, comment ? comment : line_end);
      cursor = newline ? newline + 1 : end;
    }
    check_forward_references();
    if (mesh_.positions.empty()) fail(path_ + ": no vertices");
    // Texture coordinates are kept where every face has them on every corner.
    if (texcoords_broken_ || faces_without_texcoords_ > 0 || mesh_.face_texcoords.size() != mesh_.faces.size()) {
      mesh_.texcoords.clear();
      mesh_.face_texcoords.clear();
    } else if (mesh_.faces.empty()) {
      mesh_.texcoords.clear();
    }
    return std::move(mesh_);
  }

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
      const char* newline = static_cast<const char*>(std::memchr(cursor, newline_, static_cast<size_t>(end - cursor)));
      cursor = newline ? newline + 1 : end;
    }
    mesh_.positions.reserve(vertex_lines);
    mesh_.faces.reserve(face_lines);
  }

  void read_line(const char* begin, const char* end) {
    const char* p = begin;
    while (p != end && is_space(*p)) ++p;
    if (end - p >= 2 && p[0] == 'v' && is_space(p[1]) && read_plain_vertex(p + 2, end)) return;
    Tokenizer tokens(begin, end);
    std::string_view keyword;
    if (!tokens.next(keyword)) return;
    if (keyword == "v") {
      read_vertex(tokens);
    } else if (keyword == "vt") {
      read_texcoord(tokens);
    } else if (keyword == "f") {
      read_cached_face(begin, end, tokens);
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

  // A vertex line of three finite numbers and nothing else, each parsed where it starts (a
  // number holds no blank, so it ends where its token does); false, and nothing read, for any
  // other, which read_vertex reads or reports.
  bool read_plain_vertex(const char* p, const char* end) {
    std::array<double, 3> position{};
    for (int axis = 0; axis < 3; ++axis) {
      while (p != end && is_space(*p)) ++p;
      if (p == end || *p == '+') return false;
      const auto [last, error] = std::from_chars(p, end, position[axis]);
      if (error != std::errc() || (last != end && !is_space(*last)) || !std::isfinite(position[axis])) return false;
      p = last;
    }
    while (p != end && is_space(*p)) ++p;
    if (p != end || mesh_.positions.size() >= max_vertex_count) return false;
    mesh_.positions.push_back(position);
    return true;
  }

  // "vt u [v [w]]": u and v kept (v 0 when absent), w dropped but checked.
  void read_texcoord(Tokenizer& tokens) {
    std::array<double, 2> uv{};
    std::string_view token;
    if (!tokens.next(token)) fail_here("texture coordinate needs at least 1 value, found 0");
    for (int axis = 0; axis < 2; ++axis) {
      if (axis == 1 && !tokens.next(token)) break;
      uv[axis] = parse_number(token);
      if (!std::isfinite(uv[axis])) fail_here("non-finite texture coordinate " + quote_token(token));
    }
    if (tokens.next(token)) parse_number(token);
    if (mesh_.texcoords.size() >= max_vertex_count) fail_here("too many texture coordinates");
    mesh_.texcoords.push_back(uv);
  }

  // A texture index of a face corner, resolved as vertex indices are (relative ones count back).
  // An index that names no texture coordinate drops the mesh's (they were never validated
  // before they were kept, so such files still read).
  uint32_t resolve_texture(long long raw) {
    const uint64_t defined = mesh_.texcoords.size();
    if (raw < 0) {
      if (static_cast<uint64_t>(-(raw + 1)) >= defined) {
        texcoords_broken_ = true;
        return 0;
      }
      return static_cast<uint32_t>(defined - static_cast<uint64_t>(-(raw + 1)) - 1);
    }
    const uint64_t index = static_cast<uint64_t>(raw) - 1;
    if (index >= max_vertex_count) {
      texcoords_broken_ = true;
      return 0;
    }
    if (index >= defined) texture_forward_references_.push_back({line_number_, index});
    return static_cast<uint32_t>(index);
  }

  long long parse_index(std::string_view part, std::string_view token, const char* what) const {
    long long value = 0;
    if (parse_integer(part, value) != NumberStatus::ok) {
      fail_here(std::string("unparsable ") + what + " index in face corner " + quote_token(token));
    }
    if (value == 0) fail_here(std::string(what) + " index 0 in face corner " + quote_token(token) + " (indices start at 1)");
    return value;
  }

  // Accepts "v", "v/t", "v//n" and "v/t/n"; the vertex index and the texture index (-1 where
  // there is none, into corner_texture_) are kept.
  uint32_t parse_corner(std::string_view token) {
    long long texture = 0;
    const size_t first_slash = token.find('/');
    const std::string_view vertex_part = token.substr(0, first_slash);
    const long long raw = parse_index(vertex_part, token, "vertex");
    if (first_slash != std::string_view::npos) {
      const std::string_view rest = token.substr(first_slash + 1);
      const size_t second_slash = rest.find('/');
      const std::string_view texture_part = rest.substr(0, second_slash);
      if (second_slash == std::string_view::npos) {
        texture = parse_index(texture_part, token, "texture");
      } else {
        if (!texture_part.empty()) texture = parse_index(texture_part, token, "texture");
        parse_index(rest.substr(second_slash + 1), token, "normal");
      }
    }
    corner_texture_.push_back(texture == 0 ? -1 : int64_t(resolve_texture(texture)));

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
    corner_texture_.clear();
    std::string_view token;
    while (tokens.next(token)) corners_.push_back(parse_corner(token));
    if (corners_.size() < 3) fail_here("face needs at least 3 vertices, found " + std::to_string(corners_.size()));
    if (const auto repeated = repeated_corner(corners_)) {
      fail_here("degenerate face: vertex " + std::to_string(*repeated + 1) + " appears more than once");
    }
    append_fan(corners_, mesh_.faces);
    const size_t textured = size_t(std::count_if(corner_texture_.begin(), corner_texture_.end(), [](int64_t t) { return t >= 0; }));
    // A face with texture indices on some corners only: the mesh's are dropped (as where a
    // face has none).
    if (textured != corner_texture_.size()) {
      ++faces_without_texcoords_;
      return;
    }
    texture_corners_.assign(corner_texture_.begin(), corner_texture_.end());
    append_fan(texture_corners_, mesh_.face_texcoords);
  }

  // read_face, or what the same line gave before (FaceLineCache).
  void read_cached_face(const char* begin, const char* end, Tokenizer& tokens) {
    FaceLineCache& cache = *cache_;
    const std::string_view text(begin, size_t(end - begin));
    const uint64_t positions = mesh_.positions.size(), texcoords = mesh_.texcoords.size();
    const size_t face_line = face_lines_++;
    if (matching_) {
      if (face_line < cache.lines.size()) {
        const FaceLineCache::Line& line = cache.lines[face_line];
        if (line.positions == positions && line.texcoords == texcoords && line.text_size == text.size() &&
            std::memcmp(cache.text.data() + line.text_begin, text.data(), text.size()) == 0) {
          for (size_t f = line.faces_begin; f < line.faces_end; ++f) mesh_.faces.push_back(cache.faces[f]);
          if (!line.textured) {
            ++faces_without_texcoords_;
          } else {
            for (size_t f = line.faces_begin; f < line.faces_end; ++f) mesh_.face_texcoords.push_back(cache.face_texcoords[f]);
          }
          return;
        }
      }
      matching_ = false;
      cache.truncate(face_line);
    }
    const size_t forward = forward_references_.size(), texture_forward = texture_forward_references_.size();
    const size_t untextured = faces_without_texcoords_;
    const bool broken = texcoords_broken_;
    const size_t faces_begin = mesh_.faces.size();
    read_face(tokens);
    if (!recording_) return;
    if (forward_references_.size() != forward || texture_forward_references_.size() != texture_forward ||
        texcoords_broken_ != broken) {
      recording_ = false;  // the lines kept stay those before this one
      return;
    }
    FaceLineCache::Line line{cache.text.size(), text.size(), positions, texcoords, cache.faces.size(), 0,
                             faces_without_texcoords_ == untextured};
    cache.text.append(text);
    cache.faces.insert(cache.faces.end(), mesh_.faces.begin() + std::ptrdiff_t(faces_begin), mesh_.faces.end());
    line.faces_end = cache.faces.size();
    if (line.textured)
      cache.face_texcoords.insert(cache.face_texcoords.end(),
                                  mesh_.face_texcoords.end() - std::ptrdiff_t(line.faces_end - line.faces_begin),
                                  mesh_.face_texcoords.end());
    else
      cache.face_texcoords.resize(line.faces_end);
    cache.lines.push_back(line);
  }

  void check_forward_references() {
    for (const ForwardReference& reference : forward_references_) {
      if (reference.index >= mesh_.positions.size()) {
        line_number_ = reference.line;
        fail_here("vertex index " + std::to_string(reference.index + 1) + " out of range (file has " +
                  std::to_string(mesh_.positions.size()) + " vertices)");
      }
    }
    for (const ForwardReference& reference : texture_forward_references_)
      if (reference.index >= mesh_.texcoords.size()) texcoords_broken_ = true;
  }

  struct ForwardReference {
    int line;
    uint64_t index;
  };

  const std::string& path_;
  const std::string& data_;
  char newline_ = '\n';
  int line_number_ = 0;
  Mesh mesh_;
  std::vector<uint32_t> corners_;
  std::vector<ForwardReference> forward_references_;
  std::vector<int64_t> corner_texture_;
  std::vector<uint32_t> texture_corners_;
  std::vector<ForwardReference> texture_forward_references_;
  size_t faces_without_texcoords_ = 0;
  bool texcoords_broken_ = false;
  FaceLineCache* cache_ = nullptr;
  size_t face_lines_ = 0;  // read so far
  bool matching_ = true;   // every face line so far found in the cache
  bool recording_ = true;  // every face line so far kept in it
};

}  // namespace

Mesh read_obj(const std::string& path, const std::string& data) { return ObjReader(path, data).read(); }

}  // namespace d3dmc::meshio::detail
