// Texture coordinates (version 1.8, clauses 7.3.4.2 and 8.3.5): OBJ vt read per face corner,
// carried with every I-mesh, decoded within half a lattice step, written back as OBJ vt; the
// errors of a malformed texcoord_data( ).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "decode_frames.h"
#include "encoder.h"
#include "mesh_io.h"
#include "stream_test_util.h"
#include "syntax.h"

using namespace d3dmc;
namespace fs = std::filesystem;

namespace {

// A cube of side 2 subdivided n x n per face (24 n^2 triangles), each face its own square of the
// texture: every vertex on a cube edge has two or three texture coordinates (a seam), and the
// positions wave from frame to frame.
std::string cube_obj(int n, int frame) {
  std::string out;
  std::map<std::array<int, 3>, int> vertex_of;
  std::vector<std::array<int, 3>> vertices;
  auto vertex = [&](std::array<int, 3> p) {
    auto [it, added] = vertex_of.try_emplace(p, int(vertices.size()) + 1);
    if (added) vertices.push_back(p);
    return it->second;
  };
  std::string faces, vts;
  int vt = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int chart = 2 * axis + side;
      std::vector<std::vector<int>> v(n + 1, std::vector<int>(n + 1)), t(n + 1, std::vector<int>(n + 1));
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          std::array<int, 3> p;
          p[axis] = side * n;
          p[(axis + 1) % 3] = side ? i : j;
          p[(axis + 2) % 3] = side ? j : i;
          v[i][j] = vertex(p);
          t[i][j] = ++vt;
          char line[96];
          std::snprintf(line, sizeof line, "vt %.9g %.9g\n", (chart % 3 + (0.05 + 0.9 * i / n)) / 3.0,
                        (chart / 3 + (0.05 + 0.9 * j / n)) / 2.0);
          vts += line;
        }
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          auto corner = [&](int a, int b) { return std::to_string(v[a][b]) + "/" + std::to_string(t[a][b]); };
          faces += "f " + corner(i, j) + " " + corner(i + 1, j) + " " + corner(i + 1, j + 1) + "\n";
          faces += "f " + corner(i, j) + " " + corner(i + 1, j + 1) + " " + corner(i, j + 1) + "\n";
        }
    }
  for (const auto& p : vertices) {
    char line[128];
    const double wave = 0.05 * std::sin(0.7 * frame + p[0] + 2.0 * p[1]);
    std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", p[0] * (2.0 / n) + wave, p[1] * (2.0 / n) - wave,
                  p[2] * (2.0 / n) + 0.5 * wave);
    out += line;
  }
  return out + vts + faces;
}

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("d3dmc_texcoord_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<meshio::Mesh> cube_frames(const fs::path& dir, int n, int count) {
  std::vector<meshio::Mesh> frames;
  for (int f = 0; f < count; ++f) {
    const fs::path file = dir / ("frame_" + std::to_string(f) + ".obj");
    std::ofstream(file) << cube_obj(n, f);
    frames.push_back(meshio::read_mesh(file.string()));
  }
  return frames;
}

enc::EncodeResult encode(const std::vector<meshio::Mesh>& frames, int gom_length, bool preserve_order = true) {
  enc::EncoderConfig config;
  config.gom_length = gom_length;
  config.preserve_order = preserve_order;
  config.measure_quality = false;
  return enc::encode_sequence(frames, config);
}

// The decoded texture coordinate of every corner of frame `decoded`, against the input's: the
// face of the input with the same vertices in the same cyclic order (output vertex = input vertex).
double max_corner_error(const meshio::Mesh& input, const dec::DecodedFrame& decoded, size_t* seam_vertices) {
  const TexCoordSet& t = *decoded.frame.texcoords;
  std::map<std::array<uint32_t, 3>, size_t> input_face;
  for (size_t f = 0; f < input.faces.size(); ++f) input_face[input.faces[f]] = f;
  double worst = 0;
  std::map<uint32_t, std::set<uint32_t>> values_of_vertex;
  const auto& faces = *decoded.frame.faces;
  EXPECT_EQ(faces.size(), input.faces.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    bool found = false;
    for (int r = 0; r < 3 && !found; ++r) {
      const std::array<uint32_t, 3> rotated = {faces[f][r], faces[f][(r + 1) % 3], faces[f][(r + 2) % 3]};
      auto it = input_face.find(rotated);
      if (it == input_face.end()) continue;
      found = true;
      for (int k = 0; k < 3; ++k) {
        const auto& expected = input.texcoords[input.face_texcoords[it->second][k]];
        const uint32_t index = t.corners[f][(r + k) % 3];
        values_of_vertex[rotated[k]].insert(index);
        for (int c = 0; c < 2; ++c) {
          const double uv = t.origin[c] + t.step * t.values[index][c];
          worst = std::max(worst, std::fabs(uv - expected[c]));
        }
      }
    }
    EXPECT_TRUE(found) << "decoded face " << f << " is no face of the input";
  }
  *seam_vertices = 0;
  for (const auto& [v, values] : values_of_vertex) *seam_vertices += values.size() > 1;
  return worst;
}

TEST(TexCoords, ObjReaderKeepsPerCornerTexCoordsAndTheWriterWritesThemBack) {
  const fs::path dir = temp_dir("obj");
  const meshio::Mesh mesh = cube_frames(dir, 3, 1)[0];
  EXPECT_EQ(mesh.positions.size(), 56u);     // 6 n^2 + 2 for n = 3
  EXPECT_EQ(mesh.texcoords.size(), 96u);     // 6 (n + 1)^2
  ASSERT_EQ(mesh.face_texcoords.size(), mesh.faces.size());
  const fs::path copy = dir / "copy.obj";
  meshio::write_mesh(copy.string(), mesh);
  const meshio::Mesh back = meshio::read_mesh(copy.string());
  EXPECT_EQ(back.texcoords, mesh.texcoords);
  EXPECT_EQ(back.face_texcoords, mesh.face_texcoords);
  EXPECT_EQ(back.faces, mesh.faces);
  fs::remove_all(dir);
}

TEST(TexCoords, ObjWithSeamsRoundTripsWithinHalfAStepInEveryGom) {
  const fs::path dir = temp_dir("roundtrip");
  const std::vector<meshio::Mesh> frames = cube_frames(dir, 6, 7);
  for (bool preserve_order : {true, false}) {
    const enc::EncodeResult result = encode(frames, 3, preserve_order);
    ASSERT_EQ(result.stream[5], kTexCoordVersionMinor);
    const std::vector<dec::DecodedFrame> decoded = test::decode(result.stream, test::verifying());
    ASSERT_EQ(decoded.size(), frames.size());
    size_t uv_bytes = 0;
    for (const enc::MeshStats& m : result.meshes) uv_bytes += m.texcoord_bytes;
    EXPECT_GT(uv_bytes, 0u);
    // The lattice: 16 bits over the larger extent of the UVs.
    double lo = 1, hi = 0;
    for (const auto& uv : frames[0].texcoords) lo = std::min(lo, uv[0]), hi = std::max(hi, uv[0]);
    const double step = (hi - lo) / 65535.0;
    for (size_t i = 0; i < decoded.size(); ++i) {
      ASSERT_TRUE(decoded[i].frame.texcoords) << "frame " << i;
      EXPECT_NEAR(decoded[i].frame.texcoords->step, step, step * 1e-9);
      EXPECT_EQ(decoded[i].frame.texcoords->corners.size(), frames[i].faces.size());
      if (!preserve_order) continue;  // Draco's vertex order: the corners are matched in the next test
      size_t seams = 0;
      const double error = max_corner_error(frames[i], decoded[i], &seams);
      EXPECT_LE(error, 0.5 * step * (1 + 1e-6)) << "frame " << i;
      EXPECT_GT(seams, 8u) << "frame " << i << ": the cube's edges are seams";
    }
    // Every GOM has its own texcoord_data( ), so a decoder starting at the I-mesh of the last
    // GOM has them too.
    dec::DecoderOptions later = test::verifying();
    later.start_mesh_index = 6;
    const std::vector<dec::DecodedFrame> tail = test::decode(result.stream, later);
    ASSERT_EQ(tail.size(), 1u);
    ASSERT_TRUE(tail[0].frame.texcoords);
    EXPECT_EQ(tail[0].frame.texcoords->values, decoded[6].frame.texcoords->values);
  }
  fs::remove_all(dir);
}

TEST(TexCoords, DecodedOrderKeepsEachCornersTexCoordThroughTheDecodersObjOutput) {
  // Draco's vertex order: each output face corner keeps the UV of its input corner, which the
  // written OBJ (v, vt and f v/vt) gives back per corner.
  const fs::path dir = temp_dir("native");
  const std::vector<meshio::Mesh> frames = cube_frames(dir, 4, 2);
  const enc::EncodeResult result = encode(frames, 0, false);
  const std::vector<dec::DecodedFrame> decoded = test::decode(result.stream, test::verifying());
  ASSERT_EQ(decoded.size(), 2u);
  const TexCoordSet& t = *decoded[0].frame.texcoords;
  // Every decoded corner is a corner of the input: one at its position (within the error of an
  // I-mesh on a lattice up to 8 times coarser, intra_lattice_shift) with its UV (within half a
  // texture coordinate step).
  struct Corner {
    std::array<double, 3> p;
    std::array<double, 2> uv;
  };
  std::vector<Corner> input_corners;
  for (size_t f = 0; f < frames[0].faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      input_corners.push_back({frames[0].positions[frames[0].faces[f][k]], frames[0].texcoords[frames[0].face_texcoords[f][k]]});
  const double step = result.lattice_step;
  size_t matched = 0;
  for (size_t f = 0; f < decoded[0].frame.faces->size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const LatticePoint& q = decoded[0].frame.positions[(*decoded[0].frame.faces)[f][k]];
      const TexCoordPoint& value = t.values[t.corners[f][k]];
      bool found = false;
      for (const Corner& c : input_corners) {
        bool same = true;
        for (int a = 0; a < 3; ++a) same = same && std::fabs(result.lattice_origin[a] + step * q[a] - c.p[a]) <= 16 * step;
        for (int a = 0; a < 2; ++a) same = same && std::fabs(t.origin[a] + t.step * value[a] - c.uv[a]) <= 0.5 * t.step * (1 + 1e-6);
        found = found || same;
      }
      EXPECT_TRUE(found) << "face " << f << " corner " << k;
      matched += found;
    }
  EXPECT_EQ(matched, 3 * frames[0].faces.size());
  fs::remove_all(dir);
}

TEST(TexCoords, NoTexCoordsOptionLeavesAVersion17Stream) {
  const fs::path dir = temp_dir("drop");
  const std::vector<meshio::Mesh> frames = cube_frames(dir, 3, 3);
  enc::EncoderConfig config;
  config.texcoords = false;
  config.measure_quality = false;
  const enc::EncodeResult plain = enc::encode_sequence(frames, config);
  EXPECT_EQ(plain.stream[5], kAffineKeyGeometryVersionMinor);
  for (const dec::DecodedFrame& f : test::decode(plain.stream, test::verifying())) EXPECT_FALSE(f.frame.texcoords);
  const enc::EncodeResult with = encode(frames, 0);
  EXPECT_GT(with.stream.size(), plain.stream.size());
  fs::remove_all(dir);
}

// The first I-mesh of a stream with UVs, and where its texcoord_data( ) starts.
struct Edited {
  std::vector<uint8_t> stream;
  std::vector<test::Unit> units;
  size_t i_mesh = 0;
  size_t offset = 0;  // texcoord_bits in the I-mesh payload
};

Edited textured_stream() {
  const fs::path dir = temp_dir("edit");
  const std::vector<meshio::Mesh> frames = cube_frames(dir, 3, 2);
  fs::remove_all(dir);
  Edited e;
  e.stream = encode(frames, 0).stream;
  e.units = test::split_units(e.stream);
  while (e.units[e.i_mesh].type != int(UnitType::i_mesh)) ++e.i_mesh;
  enc::EncoderConfig config;
  config.texcoords = false;
  config.measure_quality = false;
  const std::vector<test::Unit> plain = test::split_units(enc::encode_sequence(frames, config).stream);
  e.offset = plain[e.i_mesh].payload.size();
  return e;
}

void expect_error(const std::vector<uint8_t>& stream, dec::ErrorClass error_class, const std::string& text) {
  try {
    test::decode(stream);
    ADD_FAILURE() << "decoded a stream that should be rejected (" << text << ")";
  } catch (const dec::DecodeError& error) {
    EXPECT_EQ(error.error_class(), error_class) << error.what();
    EXPECT_NE(std::string(error.what()).find(text), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("i_mesh"), std::string::npos) << "names the unit: " << error.what();
  }
}

TEST(TexCoords, MalformedTexCoordDataIsRejectedNamingTheElement) {
  const Edited e = textured_stream();
  ASSERT_EQ(e.units[e.i_mesh].payload.at(e.offset), 16) << "texcoord_bits of the default lattice";
  auto with = [&](auto edit) {
    std::vector<test::Unit> units = e.units;
    edit(units[e.i_mesh].payload);
    return test::join_units(e.stream, units);
  };
  expect_error(with([&](std::vector<uint8_t>& p) { p[e.offset] = 25; }), dec::ErrorClass::out_of_range,
               "texcoord_bits = 25");
  expect_error(with([&](std::vector<uint8_t>& p) { std::fill(p.begin() + long(e.offset) + 17, p.begin() + long(e.offset) + 25, 0); }),
               dec::ErrorClass::out_of_range, "texcoord_step is not positive");
  expect_error(with([&](std::vector<uint8_t>& p) { std::fill(p.begin() + long(e.offset) + 1, p.begin() + long(e.offset) + 3, 0xFF); }),
               dec::ErrorClass::out_of_range, "texcoord_origin[0] is not finite");
  expect_error(with([&](std::vector<uint8_t>& p) { p.resize(e.offset + 30); }), dec::ErrorClass::truncated,
               "unit ends inside texcoord_");
  expect_error(with([&](std::vector<uint8_t>& p) { p.resize(e.offset + 20); }), dec::ErrorClass::truncated,
               "unit ends inside texcoord_step");
  // The first corner's first delta made large: a value above 2^16 - 1. Its se(v) code starts
  // right after texcoord_step (bit 0 of byte offset + 25); 17 zero bits make it a magnitude of
  // at least 2^16 whatever the bits after them.
  expect_error(with([&](std::vector<uint8_t>& p) {
                 p[e.offset + 25] = 0;
                 p[e.offset + 26] = 0;
                 p[e.offset + 27] = 0x40;
               }),
               dec::ErrorClass::out_of_range, "texture coordinate[0][0][0]");
  // A byte after texcoord_data( ).
  expect_error(with([&](std::vector<uint8_t>& p) { p.push_back(0); }), dec::ErrorClass::trailing_data, "after");
}

}  // namespace
