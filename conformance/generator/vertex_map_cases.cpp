#include "vertex_map_cases.h"

#include <zlib.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "decoder.h"
#include "intra_coder.h"
#include "synthetic_meshes.h"

namespace d3dmc::conformance {

namespace {

// Two bow ties whose centres (vertices 0 and 7) are distinct vertices at the same position:
// edgebreaker splits each centre into two points, so some point has two vertices to reuse.
std::vector<meshio::Mesh> double_bow_tie_sequence(size_t frames) {
  meshio::Mesh base;
  base.positions = {{0, 0, 0}, {1, 0, 0},  {1, 1, 0},  {0, 1, 0},  {-1, 0, 0},  {-1, -1, 0},  {0, -1, 0},
                    {0, 0, 0}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}, {-1, 0, 1}, {-1, -1, 1}, {0, -1, 1}};
  base.faces = {{0, 1, 2}, {0, 2, 3}, {0, 4, 5}, {0, 5, 6}, {7, 8, 9}, {7, 9, 10}, {7, 11, 12}, {7, 12, 13}};
  std::vector<meshio::Mesh> out;
  for (size_t f = 0; f < frames; ++f) {
    meshio::Mesh m = base;
    for (size_t v = 0; v < m.positions.size(); ++v) m.positions[v][2] += 0.25 * double(f) * double(v % 3);
    out.push_back(std::move(m));
  }
  return out;
}

// Renames the vertices so that a new name is `name[ old ]`, keeping the faces' order.
void rename_vertices(std::vector<meshio::Mesh>& frames, const std::vector<uint32_t>& name) {
  for (meshio::Mesh& m : frames) {
    std::vector<std::array<double, 3>> positions(m.positions.size());
    for (size_t v = 0; v < name.size(); ++v) positions[name[v]] = m.positions[v];
    m.positions = std::move(positions);
    for (auto& f : m.faces)
      for (uint32_t& v : f) v = name[v];
  }
}

// The vertex that edgebreaker makes Draco point 0 (its order depends on the connectivity only).
uint32_t first_point_vertex(const meshio::Mesh& mesh) {
  std::vector<LatticePoint> labels(mesh.positions.size());
  for (size_t v = 0; v < labels.size(); ++v) labels[v] = {int32_t(v), 0, 0};
  const enc::IntraCoded intra = enc::encode_intra(labels, mesh.faces, true, 0, IntraOrderMode::edgebreaker_mapped, true);
  if (intra.mode != IntraOrderMode::edgebreaker_mapped) throw std::runtime_error("the mesh has no vertex map");
  return intra.map[0];
}

// Point 0 becomes vertex 0, so that its vertex_map_delta is 0 (the far code without a sign).
void make_first_point_vertex_0(std::vector<meshio::Mesh>& frames) {
  const uint32_t first = first_point_vertex(frames[0]);
  std::vector<uint32_t> name(frames[0].positions.size());
  std::iota(name.begin(), name.end(), 0u);
  std::swap(name[0], name[first]);
  rename_vertices(frames, name);
  if (first_point_vertex(frames[0]) != 0) throw std::runtime_error("edgebreaker's first point moved with the renaming");
}

struct IMeshUnit {
  size_t offset;  // of unit_type
  size_t size;    // payload bytes
};

IMeshUnit first_i_mesh(const std::vector<uint8_t>& s) {
  for (size_t at = 6; at + 9 <= s.size();) {
    const size_t size = size_t(s[at + 1]) << 24 | size_t(s[at + 2]) << 16 | size_t(s[at + 3]) << 8 | s[at + 4];
    if (s[at] == uint8_t(UnitType::i_mesh)) return {at, size};
    at += 9 + size;
  }
  throw std::runtime_error("no i_mesh unit");
}

void set_crc(std::vector<uint8_t>& s, const IMeshUnit& u) {
  const uint32_t crc = uint32_t(crc32(crc32(0L, Z_NULL, 0), s.data() + u.offset, uInt(5 + u.size)));
  for (int i = 0; i < 4; ++i) s[u.offset + 5 + u.size + size_t(i)] = uint8_t(crc >> (24 - 8 * i));
}

// Payload byte offsets of 7.3.4 in a version 1.0 stream: intra_order_mode after four u(32), then
// draco_size, draco_data. A version 1.1 stream has intra_lattice_shift before intra_order_mode.
constexpr size_t kIntraOrderModeByte = 16;
constexpr size_t kDracoSizeByte = 17;

size_t vertex_map_start(const std::vector<uint8_t>& s, const IMeshUnit& u) {
  const size_t draco_size_byte = kDracoSizeByte + (s[5] >= 1 ? 1 : 0);  // s[5]: version_minor
  const uint8_t* p = s.data() + u.offset + 5 + draco_size_byte;
  const size_t draco_size = size_t(p[0]) << 24 | size_t(p[1]) << 16 | size_t(p[2]) << 8 | p[3];
  return draco_size_byte + 4 + draco_size;
}

// The class and message of the decoder's rejection, or an empty class when it decodes.
std::pair<std::string, std::string> decode_error(const std::vector<uint8_t>& s) {
  try {
    dec::decode_stream(s.data(), s.size(), {}, [](const dec::DecodedFrame&) {});
  } catch (const dec::DecodeError& e) {
    return {error_class_name(e.error_class()), e.what()};
  }
  return {"", ""};
}

}  // namespace

std::vector<Case> vertex_map_cases(const CaseBuilders& build) {
  std::vector<Case> out;
  const std::string fox = "samples/fox-walk";
  // The paper's configuration with the vertex map alone (14-bit lattice, Euclidean RDO).
  enc::EncoderConfig paper;
  paper.tools = enc::CodingTools::paper();
  paper.position_bits = 14;
  paper.squared_error = false;
  enc::EncoderConfig c = paper;
  c.tools.order_map = true;
  const std::string tools;  // describe_config names the tools
  const Case map_a = build.encoded_case(
      "MAP_A_1",
      "An edgebreaker I-mesh whose vertex order the CABAC-coded vertex map restores (intra_order_mode 4, "
      "version 1.1): every point coded from the vertices of its decoded neighbours (near differences, a choice "
      "among several candidates) or, where it has none, from the previous point (far differences).",
      build.sample(4), c, fox + " frames 0-3", tools);
  out.push_back(map_a);
  {
    enc::StreamOverrides mapped;
    mapped.permutation_mode = IntraOrderMode::edgebreaker_mapped;
    enc::EncoderConfig forced = c;
    forced.overrides = &mapped;
    std::vector<meshio::Mesh> bow_ties = double_bow_tie_sequence(4);
    make_first_point_vertex_0(bow_ties);
    out.push_back(build.encoded_case(
        "MAP_B_1",
        "A non-manifold I-mesh through edgebreaker with the vertex map (intra_order_mode 4): two bow ties whose "
        "centres are distinct vertices at one position, each split by edgebreaker into two points, so the Draco "
        "mesh has more points than vertex_count; points reuse a vertex (vertex_map_reuse_flag 1), choosing one of "
        "two (vertex_map_reuse_idx); point 0 is vertex 0 (a far difference of 0, no sign bin).",
        bow_ties, forced, "synthetic: two bow ties with coincident centres, 14 vertices", tools +
        "overrides: intra_order_mode 4 (Draco sequential would be smaller)\n"));
    std::vector<meshio::Mesh> grid = grid_sequence(40, 3);
    std::vector<uint32_t> name(grid[0].positions.size());
    std::iota(name.begin(), name.end(), 0u);
    Lcg random(20261216);
    for (size_t i = name.size() - 1; i > 0; --i) std::swap(name[i], name[random.next() % (i + 1)]);
    rename_vertices(grid, name);
    out.push_back(build.encoded_case(
        "MAP_C_1",
        "The vertex map of a mesh whose vertex order has nothing to do with its surface (a 40 x 40 grid with its "
        "vertices shuffled): large differences (counted in unused vertices), class Exp-Golomb classes of 8 and more.",
        grid, forced, "synthetic: 40 x 40 grid, vertices in a pseudo-random order", tools +
        "overrides: intra_order_mode 4\n"));
  }
  {
    // A version 1.0 stream (tools off) whose I-mesh claims intra_order_mode 4.
    std::vector<uint8_t> s = build.encode(build.sample(4), paper, "MAPVERSION_A_1 base");
    const IMeshUnit i = first_i_mesh(s);
    s[i.offset + 5 + kIntraOrderModeByte] = uint8_t(IntraOrderMode::edgebreaker_mapped);
    set_crc(s, i);
    out.push_back(build.reject_case("MAPVERSION_A_1", "out_of_range",
                                    "intra_order_mode 4 in a version 1.0 stream: the vertex map exists from version 1.1 on.",
                                    s, "intra_order_mode of the i_mesh unit set to 4, CRC recomputed"));
  }
  {
    // The first bit of MAP_A_1's vertex map data whose inversion gives a difference that
    // names no unused vertex.
    const std::vector<uint8_t>& base = map_a.stream;
    const IMeshUnit i = first_i_mesh(base);
    const size_t start = vertex_map_start(base, i);
    for (size_t bit = 8 * start + 64; bit < 8 * i.size; ++bit) {
      std::vector<uint8_t> s = base;
      s[i.offset + 5 + bit / 8] ^= uint8_t(0x80 >> (bit % 8));
      set_crc(s, i);
      const auto [error, message] = decode_error(s);
      if (error != "out_of_range" || message.find("Map[") == std::string::npos) continue;
      out.push_back(build.reject_case(
          "MAPRANGE_A_1", "out_of_range",
          "A vertex map (intra_order_mode 4) whose vertex_map_delta names no vertex that is still unused (no "
          "earlier point has it) (MAP_A_1 with one bit of its vertex map data inverted).",
          s, "MAP_A_1 with payload bit " + std::to_string(bit) + " of its i_mesh unit inverted (bit " +
                 std::to_string(bit - 8 * start) + " of the vertex map data), CRC recomputed"));
      break;
    }
    if (out.back().name != "MAPRANGE_A_1") throw std::runtime_error("MAPRANGE_A_1: no bit gives a bad Map value");
  }
  return out;
}

}  // namespace d3dmc::conformance
