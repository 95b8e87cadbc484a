// VRML97 animations, as MPEG-4 AFX's interpolator coding takes them: an IndexedFaceSet whose
// Coordinate a CoordinateInterpolator drives. Each key of the interpolator is a frame (its
// keyValue slice the positions, the face set's coordIndex the faces, polygons fan-triangulated);
// a key's time is key x the cycleInterval of the TimeSensor routed to the interpolator (1 s
// without one). Only these nodes are read; every other node and field is skipped by its brackets.
// With several face sets, the one whose Coordinate the interpolator's ROUTE names is taken.
#include <cerrno>
#include <fstream>
#include <map>

#include "animation_io.h"
#include "binary_input.h"

namespace d3dmc::meshio {

namespace {

using namespace detail;

struct Token {
  std::string_view text;
  int line;
};

std::vector<Token> tokenize(const std::string& path, const std::string& data) {
  std::vector<Token> tokens;
  int line = 1;
  size_t i = 0;
  while (i < data.size()) {
    const char c = data[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == '#') {
      while (i < data.size() && data[i] != '\n') ++i;
    } else if (is_space(c) || c == ',') {
      ++i;
    } else if (c == '{' || c == '}' || c == '[' || c == ']') {
      tokens.push_back({std::string_view(data).substr(i, 1), line});
      ++i;
    } else if (c == '"') {
      const size_t start = i++;
      while (i < data.size() && data[i] != '"') {
        if (data[i] == '\\') ++i;
        if (i < data.size() && data[i] == '\n') ++line;
        ++i;
      }
      if (i >= data.size()) fail(path + ":" + std::to_string(line) + ": a string is not closed");
      ++i;
      tokens.push_back({std::string_view(data).substr(start, i - start), line});
    } else {
      const size_t start = i;
      while (i < data.size() && !is_space(data[i]) && data[i] != '\n' && data[i] != ',' && data[i] != '#' &&
             data[i] != '{' && data[i] != '}' && data[i] != '[' && data[i] != ']')
        ++i;
      tokens.push_back({std::string_view(data).substr(start, i - start), line});
    }
  }
  return tokens;
}

class VrmlReader {
 public:
  VrmlReader(const std::string& path, const std::string& data) : path_(path), tokens_(tokenize(path, data)) {}

  [[noreturn]] void fail_at(size_t token, const std::string& what) const {
    const int line = token < tokens_.size() ? tokens_[token].line : (tokens_.empty() ? 1 : tokens_.back().line);
    fail(path_ + ":" + std::to_string(line) + ": " + what);
  }

  // Index of the bracket that closes the one at `open`.
  size_t closing(size_t open) const {
    int depth = 0;
    for (size_t i = open; i < tokens_.size(); ++i) {
      const std::string_view t = tokens_[i].text;
      if (t == "{" || t == "[") ++depth;
      if (t == "}" || t == "]") {
        if (--depth == 0) return i;
        if (depth < 0) break;
      }
    }
    fail_at(open, "'" + std::string(tokens_[open].text) + "' is not closed");
  }

  // Every occurrence of a node type: the index of its '{'.
  std::vector<size_t> nodes(std::string_view type) const {
    std::vector<size_t> found;
    for (size_t i = 0; i + 1 < tokens_.size(); ++i)
      if (tokens_[i].text == type && tokens_[i + 1].text == "{") found.push_back(i + 1);
    return found;
  }

  // The DEF name of the node whose '{' is at `open`, or "".
  std::string def_name(size_t open) const {
    if (open >= 3 && tokens_[open - 3].text == "DEF") return std::string(tokens_[open - 2].text);
    return {};
  }

  // The token after a field name at depth 1 of the node whose '{' is at `open`, or 0.
  size_t field(size_t open, std::string_view name) const {
    const size_t end = closing(open);
    for (size_t i = open + 1; i < end; ++i) {
      const std::string_view t = tokens_[i].text;
      if (t == "{" || t == "[") {
        i = closing(i);
        continue;
      }
      if (t == name && i + 1 < end) return i + 1;
    }
    return 0;
  }

  std::vector<double> numbers(size_t at, const std::string& what) const {
    std::vector<double> values;
    auto parse = [&](size_t i) {
      double value = 0;
      if (parse_double(tokens_[i].text, value) != NumberStatus::ok || !std::isfinite(value))
        fail_at(i, "unparsable number " + quote_token(tokens_[i].text) + " in " + what);
      values.push_back(value);
    };
    if (tokens_[at].text != "[") {
      parse(at);  // a single value
      return values;
    }
    const size_t end = closing(at);
    for (size_t i = at + 1; i < end; ++i) parse(i);
    return values;
  }

  const Token& token(size_t i) const { return tokens_[i]; }
  size_t size() const { return tokens_.size(); }

  // ROUTE A.field TO B.field, as pairs of node names.
  std::vector<std::pair<std::string, std::string>> routes() const {
    std::vector<std::pair<std::string, std::string>> out;
    for (size_t i = 0; i + 3 < tokens_.size(); ++i)
      if (tokens_[i].text == "ROUTE" && tokens_[i + 2].text == "TO") {
        auto node = [](std::string_view t) { return std::string(t.substr(0, t.find('.'))); };
        out.emplace_back(node(tokens_[i + 1].text), node(tokens_[i + 3].text));
      }
    return out;
  }

 private:
  const std::string& path_;
  std::vector<Token> tokens_;
};

}  // namespace

Animation read_vrml(const std::string& path, const ReadOptions& options) {
  const std::string data = read_binary_file(path, options);
  if (data.compare(0, 15, "#VRML V2.0 utf8") != 0) fail(path + ":1: not a VRML97 file (no '#VRML V2.0 utf8' header)");
  const VrmlReader vrml(path, data);
  const std::vector<size_t> interpolators = vrml.nodes("CoordinateInterpolator");
  if (interpolators.empty()) fail(path + ": no CoordinateInterpolator (a VRML file without one is not an animation)");
  if (interpolators.size() > 1)
    fail(path + ":" + std::to_string(vrml.token(interpolators[1]).line) + ": a second CoordinateInterpolator (one is read)");
  const size_t interpolator = interpolators.front();
  const std::string interpolator_name = vrml.def_name(interpolator);
  const auto routes = vrml.routes();

  // The face set: the one whose Coordinate the interpolator drives, else the only one.
  std::string driven;
  double cycle = 1.0;
  for (const auto& [from, to] : routes) {
    if (!interpolator_name.empty() && from == interpolator_name) driven = to;
  }
  for (const size_t sensor : vrml.nodes("TimeSensor")) {
    const std::string name = vrml.def_name(sensor);
    bool drives = false;
    for (const auto& [from, to] : routes) drives = drives || (from == name && to == interpolator_name);
    if (!drives) continue;
    if (const size_t at = vrml.field(sensor, "cycleInterval")) {
      cycle = vrml.numbers(at, "cycleInterval").front();
      if (!(cycle > 0)) vrml.fail_at(at, "cycleInterval must be positive");
    }
  }
  const std::vector<size_t> face_sets = vrml.nodes("IndexedFaceSet");
  if (face_sets.empty()) fail(path + ": no IndexedFaceSet");
  size_t face_set = 0, coordinate = 0;
  for (const size_t set : face_sets) {
    const size_t coord = vrml.field(set, "coord");
    if (!coord) continue;
    size_t open = coord;
    std::string name;
    if (vrml.token(coord).text == "DEF") {
      name = std::string(vrml.token(coord + 1).text);
      open = coord + 3;
    } else if (vrml.token(coord).text == "USE") {
      name = std::string(vrml.token(coord + 1).text);
      for (const size_t c : vrml.nodes("Coordinate"))
        if (vrml.def_name(c) == name) open = c;
      if (open == coord) vrml.fail_at(coord, "USE " + name + ": no Coordinate of that name");
    } else {
      open = coord + 1;
    }
    if (open >= vrml.size() || vrml.token(open).text != "{") vrml.fail_at(coord, "coord is not a Coordinate node");
    if (driven.empty() || name == driven) {
      if (face_set && driven.empty()) vrml.fail_at(set, "a second IndexedFaceSet, and no ROUTE says which one the interpolator drives");
      face_set = set;
      coordinate = open;
    }
  }
  if (!face_set) fail(path + ": no IndexedFaceSet has the Coordinate " + (driven.empty() ? "" : "'" + driven + "' ") + "the interpolator drives");

  const size_t point_at = vrml.field(coordinate, "point");
  if (!point_at) vrml.fail_at(coordinate, "the Coordinate has no point field");
  const std::vector<double> points = vrml.numbers(point_at, "point");
  if (points.size() % 3 != 0 || points.empty()) vrml.fail_at(point_at, "point holds " + std::to_string(points.size()) + " numbers, not a list of 3D points");
  const size_t vertices = points.size() / 3;
  const size_t index_at = vrml.field(face_set, "coordIndex");
  if (!index_at) vrml.fail_at(face_set, "the IndexedFaceSet has no coordIndex");
  const std::vector<double> indices = vrml.numbers(index_at, "coordIndex");
  Mesh base;
  std::vector<uint32_t> corners;
  size_t polygon = 0;
  auto close_polygon = [&] {
    if (corners.empty()) return;
    if (corners.size() < 3) vrml.fail_at(index_at, "coordIndex polygon " + std::to_string(polygon) + " has fewer than 3 corners");
    if (const auto repeated = repeated_corner(corners))
      vrml.fail_at(index_at, "coordIndex polygon " + std::to_string(polygon) + " repeats vertex " + std::to_string(*repeated));
    append_fan(corners, base.faces);
    corners.clear();
    ++polygon;
  };
  for (double index : indices) {
    if (index == -1) {
      close_polygon();
      continue;
    }
    if (index < 0 || index >= double(vertices) || index != std::floor(index))
      vrml.fail_at(index_at, "coordIndex polygon " + std::to_string(polygon) + " refers to vertex " +
                                 (index == std::floor(index) && std::fabs(index) < 1e15 ? std::to_string((long long)index) : std::to_string(index)) +
                                 " of " + std::to_string(vertices));
    corners.push_back(uint32_t(index));
  }
  close_polygon();

  const size_t key_at = vrml.field(interpolator, "key"), value_at = vrml.field(interpolator, "keyValue");
  if (!key_at || !value_at) vrml.fail_at(interpolator, "the CoordinateInterpolator needs key and keyValue");
  const std::vector<double> keys = vrml.numbers(key_at, "key");
  const std::vector<double> values = vrml.numbers(value_at, "keyValue");
  if (keys.empty()) vrml.fail_at(key_at, "no keys");
  for (size_t k = 1; k < keys.size(); ++k)
    if (!(keys[k] > keys[k - 1])) vrml.fail_at(key_at, "key " + std::to_string(k) + " does not increase");
  if (values.size() != keys.size() * vertices * 3)
    vrml.fail_at(value_at, "keyValue holds " + std::to_string(values.size() / 3) + " points for " + std::to_string(keys.size()) +
                               " keys of " + std::to_string(vertices) + " points");
  Animation animation;
  for (size_t k = 0; k < keys.size(); ++k) {
    Mesh frame;
    frame.faces = base.faces;
    frame.positions.resize(vertices);
    for (size_t v = 0; v < vertices; ++v)
      for (int a = 0; a < 3; ++a) frame.positions[v][size_t(a)] = values[(k * vertices + v) * 3 + size_t(a)];
    animation.frames.push_back(std::move(frame));
    animation.times.push_back(keys[k] * cycle);
  }
  animation.notes.push_back(std::to_string(keys.size()) + " keys over a cycle of " + std::to_string(cycle) + " s");
  return animation;
}

namespace detail {

// Written with 9 significant digits (VRML readers parse floats), times as keys of one cycle.
void write_vrml(const std::string& path, const std::vector<Mesh>& frames, const std::vector<double>& times) {
  const double first = times.front();
  const double cycle = times.size() > 1 && times.back() > first ? times.back() - first : 1.0;
  std::string out = "#VRML V2.0 utf8\n# frames written by d3dmc\nShape {\n  geometry IndexedFaceSet {\n    coord DEF COORD Coordinate { point [\n";
  char text[96];
  for (const auto& p : frames.front().positions) {
    std::snprintf(text, sizeof text, "      %.9g %.9g %.9g,\n", p[0], p[1], p[2]);
    out += text;
  }
  out += "    ] }\n    coordIndex [\n";
  for (const auto& f : frames.front().faces) out += "      " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + " -1,\n";
  out += "    ]\n  }\n}\nDEF TIMER TimeSensor { cycleInterval ";
  std::snprintf(text, sizeof text, "%.17g loop TRUE }\nDEF INTERP CoordinateInterpolator {\n  key [", cycle);
  out += text;
  for (double t : times) {
    std::snprintf(text, sizeof text, " %.17g", (t - first) / cycle);
    out += text;
  }
  out += " ]\n  keyValue [\n";
  for (const Mesh& frame : frames)
    for (const auto& p : frame.positions) {
      std::snprintf(text, sizeof text, "    %.9g %.9g %.9g,\n", p[0], p[1], p[2]);
      out += text;
    }
  out += "  ]\n}\nROUTE TIMER.fraction_changed TO INTERP.set_fraction\nROUTE INTERP.value_changed TO COORD.set_point\n";
  write_whole_file(path, out);
}

}  // namespace detail

}  // namespace d3dmc::meshio
