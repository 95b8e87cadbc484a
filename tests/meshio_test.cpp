// Tests of mesh reading and writing, on small hand-written files (sequence listing and the shared
// real sequences: sequence_listing_test.cpp).

// OpenMesh's vector type leaves its members uninitialised on purpose; GCC reports that from
// standard library code inlined into this file, so only a pragma ahead of every include hides it.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "meshio_test_util.h"
#include "mesh_io.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using d3dmc::meshio::format_pattern;
using d3dmc::meshio::list_sequence;
using d3dmc::meshio::Mesh;
using d3dmc::meshio::MeshIoError;
using d3dmc::meshio::read_mesh;
using d3dmc::meshio::write_mesh;
using Face = std::array<uint32_t, 3>;
using Position = std::array<double, 3>;

using d3dmc::test::contains;
using d3dmc::test::error_of;

namespace {

const std::string shared_data = D3DMC_SHARED_DATA;

// Reads a hand-written mesh and returns the error it gives.
class MeshIoTest : public d3dmc::test::ScratchFolderTest {
 protected:
  std::string read_error(const std::string& name, const std::string& text) const {
    const std::string file = write_text(name, text);
    return error_of([&] { read_mesh(file); });
  }
};

// Doubles that are awkward to print and parse: non-terminating fractions, extremes, subnormals.
Mesh awkward_mesh() {
  Mesh mesh;
  mesh.positions = {
      {0.1, 1.0 / 3.0, -2.0 / 7.0},
      {1e300, -1e-300, 5e-324},
      {std::numeric_limits<double>::max(), std::numeric_limits<double>::min(), -0.0},
      {123456789.123456789, -0.000123456789, 3.141592653589793},
      {std::nextafter(1.0, 2.0), std::nextafter(1.0, 0.0), 42.0},
  };
  mesh.faces = {{0, 1, 2}, {4, 3, 1}, {2, 4, 0}};
  return mesh;
}

void expect_same_mesh(const Mesh& expected, const Mesh& actual) {
  ASSERT_EQ(expected.positions.size(), actual.positions.size());
  for (size_t v = 0; v < expected.positions.size(); ++v) {
    for (int axis = 0; axis < 3; ++axis) {
      const double want = expected.positions[v][axis];
      const double got = actual.positions[v][axis];
      // Bit equality, so that -0.0 and every last digit must survive.
      EXPECT_EQ(0, std::memcmp(&want, &got, sizeof want)) << "vertex " << v << " axis " << axis << ": " << want
                                                          << " became " << got;
    }
  }
  EXPECT_EQ(expected.faces, actual.faces);
}

// ---------------------------------------------------------------------------------------------
// Round trips

TEST_F(MeshIoTest, ObjRoundTripKeepsExactDoublesAndOrder) {
  const Mesh mesh = awkward_mesh();
  write_mesh(path("mesh.obj"), mesh);
  expect_same_mesh(mesh, read_mesh(path("mesh.obj")));
}

TEST_F(MeshIoTest, PlyRoundTripKeepsExactDoublesAndOrder) {
  const Mesh mesh = awkward_mesh();
  write_mesh(path("mesh.ply"), mesh);
  expect_same_mesh(mesh, read_mesh(path("mesh.ply")));
}

TEST_F(MeshIoTest, PlyIsWrittenAsBinaryLittleEndianDoubles) {
  write_mesh(path("mesh.ply"), awkward_mesh());
  std::ifstream file(path("mesh.ply"), std::ios::binary);
  std::string line;
  std::vector<std::string> header;
  while (std::getline(file, line) && line != "end_header") header.push_back(line);
  const std::vector<std::string> expected = {"ply",
                                             "format binary_little_endian 1.0",
                                             "element vertex 5",
                                             "property double x",
                                             "property double y",
                                             "property double z",
                                             "element face 3",
                                             "property list uchar uint vertex_indices"};
  EXPECT_EQ(expected, header);
}

TEST_F(MeshIoTest, UppercaseExtensionsAreRecognised) {
  const Mesh mesh = awkward_mesh();
  write_mesh(path("mesh.OBJ"), mesh);
  write_mesh(path("mesh.Ply"), mesh);
  expect_same_mesh(mesh, read_mesh(path("mesh.OBJ")));
  expect_same_mesh(mesh, read_mesh(path("mesh.Ply")));
}

// OpenMesh stands in for other PLY tools: what we write must be readable elsewhere, and what
// it writes (float coordinates) must be readable by us.
TEST_F(MeshIoTest, PlyInteroperatesWithOpenMesh) {
  using OpenMeshTriangles = OpenMesh::TriMesh_ArrayKernelT<>;
  Mesh small = awkward_mesh();
  small.positions = {{0.5, -1.25, 2}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {3.75, 2, -8}};

  write_mesh(path("ours.ply"), small);
  OpenMeshTriangles theirs;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(theirs, path("ours.ply")));
  ASSERT_EQ(small.positions.size(), theirs.n_vertices());
  ASSERT_EQ(small.faces.size(), theirs.n_faces());
  for (const auto vertex : theirs.vertices()) {
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_EQ(static_cast<float>(small.positions[vertex.idx()][axis]), theirs.point(vertex)[axis]);
    }
  }

  OpenMesh::IO::Options binary = OpenMesh::IO::Options::Binary | OpenMesh::IO::Options::LSB;
  ASSERT_TRUE(OpenMesh::IO::write_mesh(theirs, path("theirs.ply"), binary));
  const Mesh back = read_mesh(path("theirs.ply"));
  expect_same_mesh(small, back);
}

// ---------------------------------------------------------------------------------------------
// OBJ parsing

TEST_F(MeshIoTest, ObjPolygonsAreFanTriangulatedFromTheFirstCorner) {
  const Mesh mesh = read_mesh(write_text("poly.obj",
                                         "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 2 0\n"
                                         "f 1 2 3 4\n"
                                         "f 4 1 2 3\n"
                                         "f 1 2 3 5 4\n"
                                         "f 3 2 1\n"));
  const std::vector<Face> expected = {{0, 1, 2}, {0, 2, 3},             // quad
                                      {3, 0, 1}, {3, 1, 2},             // quad starting elsewhere
                                      {0, 1, 2}, {0, 2, 4}, {0, 4, 3},  // pentagon
                                      {2, 1, 0}};                       // triangle unchanged
  EXPECT_EQ(expected, mesh.faces);
}

TEST_F(MeshIoTest, ObjAcceptsAllCornerFormsAndIgnoresAttributes) {
  const Mesh mesh = read_mesh(write_text("forms.obj",
                                         "# header comment\r\n"
                                         "mtllib scene.mtl\r\n"
                                         "o thing\r\n"
                                         "g group\r\n"
                                         "\r\n"
                                         "v 1 2 3\r\n"
                                         "v 4 5 6 1.0\r\n"
                                         "v\t7   8\t9 0.1 0.2 0.3\r\n"
                                         "v +1e2 -2.5E-1 .5  # trailing comment\r\n"
                                         "vt 0 0\r\nvt 1 0\r\nvt 1 1\r\n"
                                         "vn 0 0 1\r\n"
                                         "vp 0.5\r\n"
                                         "usemtl red\r\n"
                                         "s off\r\n"
                                         "l 1 2\r\n"
                                         "f 1/1 2/2 3/3\r\n"
                                         "f 1//1 2//1 4//1\r\n"
                                         "f 2/3/1 3/2/1 4/1/1\r\n"
                                         "   \t\r\n"));
  const std::vector<Position> positions = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {100, -0.25, 0.5}};
  EXPECT_EQ(positions, mesh.positions);
  const std::vector<Face> faces = {{0, 1, 2}, {0, 1, 3}, {1, 2, 3}};
  EXPECT_EQ(faces, mesh.faces);
}

TEST_F(MeshIoTest, ObjNegativeIndicesCountBackFromTheLastVertexSoFar) {
  const Mesh mesh = read_mesh(write_text("relative.obj",
                                         "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                         "f -3 -2 -1\n"
                                         "v 0 0 1\n"
                                         "f -1 -4/1 -2//1\n"
                                         "f 1 -1 2\n"));
  const std::vector<Face> expected = {{0, 1, 2}, {3, 0, 2}, {0, 3, 1}};
  EXPECT_EQ(expected, mesh.faces);
}

TEST_F(MeshIoTest, ObjKeepsUnreferencedVerticesAndAllowsNoFaces) {
  const Mesh mesh = read_mesh(write_text("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 9 9 9\nf 1 2 3\n"));
  EXPECT_EQ(4u, mesh.positions.size());
  EXPECT_EQ(1u, mesh.faces.size());
  const Mesh cloud = read_mesh(write_text("cloud.obj", "v 0 0 0\n"));
  EXPECT_EQ(1u, cloud.positions.size());
  EXPECT_TRUE(cloud.faces.empty());
}

TEST_F(MeshIoTest, ObjFacesMayReferToVerticesDefinedLater) {
  const Mesh mesh = read_mesh(write_text("forward.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"));
  EXPECT_EQ((std::vector<Face>{{0, 1, 2}}), mesh.faces);
}

// Frames of one connectivity read one after the other: the faces a repeated line gave are not
// taken again where the line, what came before it or the file's faces differ.
TEST_F(MeshIoTest, ObjFramesReadInTurnEachGetTheirOwnFaces) {
  const std::string vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n";
  const std::string faces = "f 1 2 3\nf -1 -2 -3\nf 2/1 3/2 4/3\n";
  const std::string uv = "vt 0 0\nvt 1 0\nvt 1 1\n";
  const Mesh first = read_mesh(write_text("frame1.obj", vertices + uv + faces));
  const Mesh same = read_mesh(write_text("frame2.obj", vertices + uv + faces));
  const std::vector<Face> expected = {{0, 1, 2}, {3, 2, 1}, {1, 2, 3}};
  EXPECT_EQ(expected, first.faces);
  EXPECT_EQ(expected, same.faces);
  EXPECT_TRUE(same.texcoords.empty());  // the first two faces have none
  // One vertex more before the faces: the relative indices name other vertices.
  const Mesh more = read_mesh(write_text("frame3.obj", vertices + "v 2 2 2\n" + uv + faces));
  EXPECT_EQ((std::vector<Face>{{0, 1, 2}, {4, 3, 2}, {1, 2, 3}}), more.faces);
  // Every face textured, in the file read after one with the same face lines.
  const std::string textured = "f 1/1 2/2 3/3\nf 2/1 3/2 4/3\n";
  read_mesh(write_text("frame4.obj", vertices + uv + textured));
  const Mesh again = read_mesh(write_text("frame5.obj", vertices + uv + textured));
  EXPECT_EQ((std::vector<Face>{{0, 1, 2}, {1, 2, 3}}), again.faces);
  EXPECT_EQ((std::vector<Face>{{0, 1, 2}, {0, 1, 2}}), again.face_texcoords);
  EXPECT_EQ(3u, again.texcoords.size());
  // A line changed in a later frame is read as written.
  const Mesh changed = read_mesh(write_text("frame6.obj", vertices + uv + "f 1/1 2/2 3/3\nf 4/1 3/2 2/3\n"));
  EXPECT_EQ((std::vector<Face>{{0, 1, 2}, {3, 2, 1}}), changed.faces);
}

TEST_F(MeshIoTest, ObjMalformedFaceInALaterFrameNamesFileAndLine) {
  const std::string vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n";
  read_mesh(write_text("good.obj", vertices + "f 1 2 3\nf 2 3 4\nf 1 2 4\n"));
  read_mesh(write_text("good2.obj", vertices + "f 1 2 3\nf 2 3 4\nf 1 2 4\n"));
  const std::string message = read_error("bad.obj", vertices + "f 1 2 3\nf 2 3 x\nf 1 2 4\n");
  EXPECT_TRUE(contains(message, path("bad.obj") + ":6: unparsable vertex index")) << message;
  // A face that refers to a vertex the next frame does not have.
  const std::string range = read_error("short.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 2 3 4\nf 1 2 4\n");
  EXPECT_TRUE(contains(range, path("short.obj") + ":5: vertex index 4 out of range")) << range;
  // Vertices after the faces, so that each face refers forward; then one fewer.
  read_mesh(write_text("late.obj", "f 1 2 3\nf 2 3 4\n" + vertices));
  const std::string late = read_error("late2.obj", "f 1 2 3\nf 2 3 4\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_TRUE(contains(late, path("late2.obj") + ":2: vertex index 4 out of range")) << late;
  // The frame after a failed one is read against the last good one.
  const Mesh after = read_mesh(write_text("after.obj", vertices + "f 1 2 3\nf 2 3 4\nf 1 2 4\n"));
  EXPECT_EQ((std::vector<Face>{{0, 1, 2}, {1, 2, 3}, {0, 1, 3}}), after.faces);
}

// Vertex lines of three numbers, however spaced and ended, against what the numbers are; a
// number glued to anything is still an error with its line.
TEST_F(MeshIoTest, ObjPlainVertexLinesReadAsTheirNumbers) {
  const Mesh mesh = read_mesh(write_text("plain.obj",
                                         "v 0.1 -2 3e0\n"
                                         "  v\t1.5   -0.25\t7 \r\n"
                                         "v -0.013560300    0.583864000   -0.379364000\n"
                                         "v 1e-310 -5e-324 123456789.123456789\f\n"
                                         "v 0 0 0"));
  const std::vector<Position> expected = {{0.1, -2, 3}, {1.5, -0.25, 7}, {-0.013560300, 0.583864000, -0.379364000},
                                          {1e-310, -5e-324, 123456789.123456789}, {0, 0, 0}};
  ASSERT_EQ(expected.size(), mesh.positions.size());
  for (size_t v = 0; v < expected.size(); ++v)
    for (int axis = 0; axis < 3; ++axis)
      EXPECT_EQ(0, std::memcmp(&expected[v][axis], &mesh.positions[v][axis], sizeof(double))) << v << " " << axis;
  EXPECT_TRUE(contains(read_error("slash.obj", "v 0 0 0\nv 1 2 3/4\n"), ":2: unparsable number '3/4'"));
  EXPECT_TRUE(contains(read_error("comma.obj", "v 1, 2 3\n"), ":1: unparsable number '1,'"));
  // Glued numbers that would each parse on their own.
  EXPECT_TRUE(contains(read_error("glued_sign.obj", "v 0 0 0\nv 1-2 3\n"), ":2: unparsable number '1-2'"));
  EXPECT_TRUE(contains(read_error("glued_dot.obj", "v 1.5.5 2\n"), ":1: unparsable number '1.5.5'"));
  EXPECT_TRUE(contains(read_error("plus.obj", "v 1 +-2 3\n"), ":1: unparsable number '+-2'"));
  EXPECT_TRUE(contains(read_error("four.obj", "v 1 2 3 x\n"), ":1: unparsable number 'x'"));
  EXPECT_TRUE(contains(read_error("two.obj", "v 1 2\n"), ":1: vertex needs 3 coordinates, found 2"));
  EXPECT_EQ(100.0, read_mesh(write_text("signed.obj", "v +1e2 0 0\n")).positions[0][0]);
}

TEST_F(MeshIoTest, ObjUnparsableCoordinateNamesFileAndLine) {
  const std::string file = path("bad_number.obj");
  const std::string message = read_error("bad_number.obj", "v 0 0 0\nv 1 abc 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_TRUE(contains(message, file + ":2:")) << message;
  EXPECT_TRUE(contains(message, "abc")) << message;
}

TEST_F(MeshIoTest, ObjRejectsMalformedVertices) {
  EXPECT_TRUE(contains(read_error("nan.obj", "v 0 0 0\nv nan 0 0\n"), ":2: non-finite"));
  EXPECT_TRUE(contains(read_error("inf.obj", "v 0 -inf 0\n"), ":1: non-finite"));
  EXPECT_TRUE(contains(read_error("huge.obj", "v 0 1e999 0\n"), ":1: number out of range"));
  EXPECT_TRUE(contains(read_error("short.obj", "v 0 0 0\n\nv 1 2\n"), ":3: vertex needs 3 coordinates"));
  EXPECT_TRUE(contains(read_error("junk_w.obj", "v 0 0 0 w\n"), ":1: unparsable number 'w'"));
  EXPECT_TRUE(contains(read_error("glued.obj", "v 1 2 3x\n"), "'3x'"));
  // Underflow to a subnormal or zero is not an error.
  EXPECT_EQ(0.0, read_mesh(write_text("tiny.obj", "v 1e-400 0 0\n")).positions[0][0]);
}

TEST_F(MeshIoTest, ObjRejectsOutOfRangeIndex) {
  const std::string message = read_error("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n");
  EXPECT_TRUE(contains(message, ":5: vertex index 4 out of range (file has 3 vertices)")) << message;
  const std::string relative = read_error("relative.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n");
  EXPECT_TRUE(contains(relative, ":3: relative vertex index -3")) << relative;
}

TEST_F(MeshIoTest, ObjRejectsIndexZero) {
  const std::string message = read_error("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  EXPECT_TRUE(contains(message, ":4: vertex index 0")) << message;
  EXPECT_TRUE(contains(read_error("zero_uv.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/0 2/1 3/1\n"), ":4: texture index 0"));
}

TEST_F(MeshIoTest, ObjRejectsDegenerateFaces) {
  const std::string message = read_error("degenerate.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 1 4\n");
  EXPECT_TRUE(contains(message, ":5: degenerate face: vertex 1 appears more than once")) << message;
  // The same vertex through a relative and an absolute index.
  EXPECT_TRUE(contains(read_error("mixed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 -1\n"), ":4: degenerate face"));
}

TEST_F(MeshIoTest, ObjLargePolygonsAreTriangulatedAndChecked) {
  std::string vertices;
  std::string polygon = "f";
  for (int corner = 1; corner <= 40; ++corner) {
    vertices += "v " + std::to_string(corner) + " 0 0\n";
    polygon += " " + std::to_string(corner);
  }
  const Mesh mesh = read_mesh(write_text("big.obj", vertices + polygon + "\n"));
  ASSERT_EQ(38u, mesh.faces.size());
  EXPECT_EQ((Face{0, 38, 39}), mesh.faces.back());
  EXPECT_TRUE(contains(read_error("big_degenerate.obj", vertices + polygon + " 17\n"),
                       ":41: degenerate face: vertex 17 appears more than once"));
}

TEST_F(MeshIoTest, ObjRejectsMalformedFaces) {
  const std::string vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_TRUE(contains(read_error("two.obj", vertices + "f 1 2\n"), ":4: face needs at least 3 vertices, found 2"));
  EXPECT_TRUE(contains(read_error("empty.obj", vertices + "f\n"), ":4: face needs at least 3 vertices, found 0"));
  EXPECT_TRUE(contains(read_error("word.obj", vertices + "f 1 2 x\n"), ":4: unparsable vertex index in face corner 'x'"));
  EXPECT_TRUE(contains(read_error("float.obj", vertices + "f 1 2 3.0\n"), "'3.0'"));
  EXPECT_TRUE(contains(read_error("slashes.obj", vertices + "f 1/1/1/1 2 3\n"), "'1/1/1/1'"));
  EXPECT_TRUE(contains(read_error("trailing.obj", vertices + "f 1/ 2 3\n"), "'1/'"));
  EXPECT_TRUE(contains(read_error("only_uv.obj", vertices + "f /1 2 3\n"), "'/1'"));
}

TEST_F(MeshIoTest, ObjRejectsUnknownKeywords) {
  const std::string message = read_error("keyword.obj", "v 0 0 0\ncurv 0 1 1 2\n");
  EXPECT_TRUE(contains(message, ":2: unknown keyword 'curv'")) << message;
}

TEST_F(MeshIoTest, ObjWithoutVerticesIsAnError) {
  const std::string file = path("empty.obj");
  EXPECT_EQ(file + ": no vertices", read_error("empty.obj", ""));
  EXPECT_TRUE(contains(read_error("comments.obj", "# nothing\ng group\n"), ": no vertices"));
}

// ---------------------------------------------------------------------------------------------
// PLY parsing

const std::string ply_ascii_header =
    "ply\n"
    "format ascii 1.0\n"
    "comment made by hand\n"
    "element vertex 4\n"
    "property float x\n"
    "property float y\n"
    "property float z\n"
    "property uchar red\n"
    "element face 2\n"
    "property list uchar int vertex_indices\n"
    "property float quality\n"
    "end_header\n";

TEST_F(MeshIoTest, PlyAsciiWithExtraPropertiesAndPolygons) {
  const Mesh mesh = read_mesh(write_text("ascii.ply", ply_ascii_header +
                                                          "0 0 0 255\n1 0 0 0\n1 1 0 7\n0.5 1 -2 9\n"
                                                          "4 3 0 1 2 0.5\n"
                                                          "3 2 1 0 1\n"));
  const std::vector<Position> positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0.5, 1, -2}};
  EXPECT_EQ(positions, mesh.positions);
  const std::vector<Face> faces = {{3, 0, 1}, {3, 1, 2}, {2, 1, 0}};
  EXPECT_EQ(faces, mesh.faces);
}

TEST_F(MeshIoTest, PlyBigEndianIsRead) {
  std::string body;
  auto put = [&](uint64_t bits, int size) {
    for (int i = size - 1; i >= 0; --i) body += static_cast<char>((bits >> (8 * i)) & 0xff);
  };
  auto put_float = [&](float value) {
    uint32_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    put(bits, 4);
  };
  for (float value : {0.0f, 0.0f, 0.0f, 1.5f, 0.0f, 0.0f, 0.0f, -2.25f, 0.0f}) put_float(value);
  put(3, 1);
  for (uint32_t index : {2u, 0u, 1u}) put(index, 4);
  const Mesh mesh = read_mesh(write_text("big.ply",
                                         "ply\nformat binary_big_endian 1.0\nelement vertex 3\n"
                                         "property float x\nproperty float y\nproperty float z\n"
                                         "element face 1\nproperty list uchar uint vertex_indices\nend_header\n" +
                                             body));
  EXPECT_EQ((std::vector<Position>{{0, 0, 0}, {1.5, 0, 0}, {0, -2.25, 0}}), mesh.positions);
  EXPECT_EQ((std::vector<Face>{{2, 0, 1}}), mesh.faces);
}

TEST_F(MeshIoTest, PlyAsciiErrorsNameTheLine) {
  const std::string vertices = "0 0 0 1\n1 abc 0 1\n1 1 0 1\n0 1 0 1\n";
  const std::string file = path("bad_number.ply");
  const std::string message = read_error("bad_number.ply", ply_ascii_header + vertices + "3 0 1 2 0\n3 0 2 3 0\n");
  EXPECT_TRUE(contains(message, file + ":14: vertex 1: unparsable number 'abc'")) << message;

  const std::string good_vertices = "0 0 0 1\n1 0 0 1\n1 1 0 1\n0 1 0 1\n";
  EXPECT_TRUE(contains(read_error("range.ply", ply_ascii_header + good_vertices + "3 0 1 2 0\n3 0 2 4 0\n"),
                       ":18: face 1: vertex index 4 out of range (file has 4 vertices)"));
  EXPECT_TRUE(contains(read_error("negative.ply", ply_ascii_header + good_vertices + "3 0 1 -1 0\n3 0 2 3 0\n"),
                       ":17: face 0: vertex index -1 out of range"));
  EXPECT_TRUE(contains(read_error("degenerate.ply", ply_ascii_header + good_vertices + "3 0 1 2 0\n3 3 2 3 0\n"),
                       ":18: face 1: degenerate face: vertex 3 appears more than once"));
  EXPECT_TRUE(contains(read_error("two.ply", ply_ascii_header + good_vertices + "3 0 1 2 0\n2 0 1 0\n"),
                       ":18: face 1: face needs at least 3 vertices, found 2"));
  EXPECT_TRUE(contains(read_error("nan.ply", ply_ascii_header + "0 0 0 1\n1 nan 0 1\n1 1 0 1\n0 1 0 1\n"),
                       ":14: vertex 1: non-finite coordinate"));
  EXPECT_TRUE(contains(read_error("short.ply", ply_ascii_header + good_vertices + "3 0 1 2 0\n"),
                       ": face 1: file ends early"));
  EXPECT_TRUE(contains(read_error("extra.ply", ply_ascii_header + good_vertices + "3 0 1 2 0 9\n3 0 2 3 0\n"),
                       ":17: face 0: unexpected value '9'"));
  EXPECT_TRUE(contains(read_error("few.ply", ply_ascii_header + "0 0 0\n1 0 0 1\n1 1 0 1\n0 1 0 1\n"),
                       ":13: vertex 0: record has too few values"));
  EXPECT_TRUE(contains(read_error("trailing.ply", ply_ascii_header + good_vertices + "3 0 1 2 0\n3 0 2 3 0\n1 2 3\n"),
                       ":19: unexpected data after the last element"));
  EXPECT_TRUE(contains(read_error("uchar.ply", ply_ascii_header + "0 0 0 256\n1 0 0 1\n1 1 0 1\n0 1 0 1\n"),
                       ":13: vertex 0: value '256' out of range"));
}

TEST_F(MeshIoTest, PlyHeaderErrors) {
  EXPECT_TRUE(contains(read_error("magic.ply", "plyx\nformat ascii 1.0\nend_header\n"), ":1: not a PLY file"));
  EXPECT_TRUE(contains(read_error("open.ply", "ply\nformat ascii 1.0\nelement vertex 1\n"), "no end_header"));
  EXPECT_TRUE(contains(read_error("format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n"),
                       ":2: unknown PLY format"));
  EXPECT_TRUE(contains(read_error("type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\nend_header\n"),
                       ":4: unknown property type 'real'"));
  EXPECT_TRUE(contains(read_error("no_z.ply",
                                  "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                  "end_header\n0 0\n"),
                       "vertex element has no 'z' property"));
  EXPECT_TRUE(contains(read_error("no_vertices.ply",
                                  "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                                  "property float z\nend_header\n"),
                       ": no vertices"));
  EXPECT_TRUE(contains(read_error("float_index.ply",
                                  "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                  "property float z\nelement face 1\nproperty list uchar float vertex_indices\n"
                                  "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                       "is not a list of integers"));
}

TEST_F(MeshIoTest, PlyBinaryTruncationAndTrailingBytesAreErrors) {
  write_mesh(path("whole.ply"), awkward_mesh());
  std::ifstream in(path("whole.ply"), std::ios::binary);
  const std::string whole((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cut = read_error("cut.ply", whole.substr(0, whole.size() - 1));
  EXPECT_TRUE(contains(cut, ": face 2: file ends early")) << cut;
  const std::string cut_in_vertices = read_error("cut_vertices.ply", whole.substr(0, whole.find("end_header") + 20));
  EXPECT_TRUE(contains(cut_in_vertices, ": vertex 0: file ends early")) << cut_in_vertices;
  EXPECT_TRUE(contains(read_error("long.ply", whole + "x"), "1 unexpected bytes after the last element"));
}

// ---------------------------------------------------------------------------------------------
// PLY texture coordinates

using TexCoord = std::array<double, 2>;

// A quad and a triangle over five vertices, each vertex with the texture coordinate (x / 4, y / 8)
// under the given pair of property names and type.
std::string ply_with_vertex_uv(const std::string& u, const std::string& v, const std::string& type) {
  return "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
         "property " + type + " " + u + "\nproperty " + type + " " + v + "\n"
         "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
         "0 0 0 0 0\n1 0 0 0.25 0\n1 1 0 0.25 0.125\n0 1 0 0 0.125\n2 3 0 0.5 0.375\n"
         "4 0 1 2 3\n3 2 1 4\n";
}

const std::vector<TexCoord> quad_and_triangle_uv = {{0, 0}, {0.25, 0}, {0.25, 0.125}, {0, 0.125}, {0.5, 0.375}};
const std::vector<Face> quad_and_triangle_faces = {{0, 1, 2}, {0, 2, 3}, {2, 1, 4}};

TEST_F(MeshIoTest, PlyVertexTexcoordsAreReadUnderEachPairOfNames) {
  const std::pair<std::string, std::string> names[] = {
      {"s", "t"}, {"u", "v"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
  for (const auto& [u, v] : names) {
    for (const std::string type : {"float", "double", "float32", "float64"}) {
      SCOPED_TRACE(u + " " + v + " as " + type);
      const Mesh mesh = read_mesh(write_text(u + "_" + type + ".ply", ply_with_vertex_uv(u, v, type)));
      EXPECT_EQ(quad_and_triangle_faces, mesh.faces);
      EXPECT_EQ(quad_and_triangle_uv, mesh.texcoords);
      EXPECT_EQ(mesh.faces, mesh.face_texcoords) << "each corner takes its vertex's texture coordinate";
    }
  }
  // Integer types are numbers too (a texture of whole-texel coordinates).
  const Mesh whole = read_mesh(write_text("uchar.ply",
                                          "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                          "property float z\nproperty uchar s\nproperty ushort t\nelement face 1\n"
                                          "property list uchar int vertex_indices\nend_header\n"
                                          "0 0 0 0 0\n1 0 0 255 0\n0 1 0 0 65535\n3 0 1 2\n"));
  EXPECT_EQ((std::vector<TexCoord>{{0, 0}, {255, 0}, {0, 65535}}), whole.texcoords);
}

// Binary little- and big-endian bodies: s t in floats, u v in doubles, between other properties.
TEST_F(MeshIoTest, PlyBinaryVertexTexcoordsAreRead) {
  for (const bool little : {true, false}) {
    SCOPED_TRACE(little ? "little-endian" : "big-endian");
    std::string body;
    auto put = [&](uint64_t bits, int size) {
      for (int i = 0; i < size; ++i) body += static_cast<char>((bits >> (8 * (little ? i : size - 1 - i))) & 0xff);
    };
    auto put_float = [&](float value) {
      uint32_t bits = 0;
      std::memcpy(&bits, &value, sizeof bits);
      put(bits, 4);
    };
    auto put_double = [&](double value) {
      uint64_t bits = 0;
      std::memcpy(&bits, &value, sizeof bits);
      put(bits, 8);
    };
    const std::vector<Position> positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    const std::vector<TexCoord> uv = {{0.1, 0.2}, {0.9, 1.0 / 3.0}, {-0.5, 1e-3}, {2.75, 0.5}};
    for (const bool doubles : {false, true}) {
      SCOPED_TRACE(doubles ? "u v doubles" : "s t floats");
      body.clear();
      for (size_t v = 0; v < positions.size(); ++v) {
        for (double coordinate : positions[v]) put_float(static_cast<float>(coordinate));
        put(7, 1);  // a colour between the coordinates and the texture coordinates
        for (double coordinate : uv[v]) doubles ? put_double(coordinate) : put_float(static_cast<float>(coordinate));
      }
      for (const Face& face : std::vector<Face>{{0, 1, 3}, {0, 3, 2}}) {
        put(3, 1);
        for (uint32_t corner : face) put(corner, 4);
      }
      const std::string type = doubles ? "double" : "float";
      const std::string names[2] = {doubles ? "u" : "s", doubles ? "v" : "t"};
      const Mesh mesh = read_mesh(write_text(
          "binary.ply", std::string("ply\nformat ") + (little ? "binary_little_endian" : "binary_big_endian") +
                            " 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                            "property uchar red\nproperty " + type + " " + names[0] + "\nproperty " + type + " " +
                            names[1] + "\nelement face 2\nproperty list uchar uint vertex_indices\nend_header\n" + body));
      ASSERT_EQ(uv.size(), mesh.texcoords.size());
      for (size_t v = 0; v < uv.size(); ++v)
        for (int c = 0; c < 2; ++c)
          EXPECT_EQ(doubles ? uv[v][c] : double(float(uv[v][c])), mesh.texcoords[v][c]) << "vertex " << v;
      EXPECT_EQ(mesh.faces, mesh.face_texcoords);
    }
  }
}

TEST_F(MeshIoTest, PlyTexcoordPairHalfPresentOrAListIsAnError) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string tail = "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 0\n1 0 0 0\n0 1 0 0\n3 0 1 2\n";
  std::string file = path("s_alone.ply");
  std::string message = read_error("s_alone.ply", head + "property float s\n" + tail);
  EXPECT_EQ(file + ":7: vertex property 's' without 't' (texture coordinates need both)", message);
  message = read_error("v_alone.ply", head + "property double v\n" + tail);
  EXPECT_TRUE(contains(message, path("v_alone.ply") + ":7: vertex property 'v' without 'u'")) << message;
  message = read_error("texture_u_alone.ply", head + "property float texture_u\n" + tail);
  EXPECT_TRUE(contains(message, ":7: vertex property 'texture_u' without 'texture_v'")) << message;
  message = read_error("texture_t_alone.ply", head + "property float texture_t\n" + tail);
  EXPECT_TRUE(contains(message, ":7: vertex property 'texture_t' without 'texture_s'")) << message;
  message = read_error("list.ply", head + "property float s\nproperty list uchar float t\n" + tail);
  EXPECT_TRUE(contains(message, ":8: vertex property 't' is a list")) << message;
  message = read_error("scalar.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                     "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                     "property float texcoord\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 0\n");
  EXPECT_TRUE(contains(message, ":9: face property 'texcoord' is not a list")) << message;
}

TEST_F(MeshIoTest, PlyMalformedTexcoordValuesNameTheRecord) {
  std::string text = ply_with_vertex_uv("s", "t", "float");
  text.replace(text.find("0.25 0.125"), 10, "0.25 abc");
  std::string message = read_error("abc.ply", text);
  EXPECT_TRUE(contains(message, path("abc.ply") + ":14: vertex 2: unparsable number 'abc'")) << message;
  text = ply_with_vertex_uv("u", "v", "double");
  text.replace(text.find("0.5 0.375"), 9, "inf 0.375");
  message = read_error("inf.ply", text);
  EXPECT_TRUE(contains(message, ":16: vertex 4: non-finite texture coordinate")) << message;
  text = ply_with_vertex_uv("s", "t", "float");
  text.replace(text.find("0 0.125\n"), 8, "0\n");
  message = read_error("short.ply", text);
  EXPECT_TRUE(contains(message, ":15: vertex 3: record has too few values")) << message;
}

// MeshLab's per-corner texture coordinates: a face list of 2 values per corner, which carries
// seams and is taken over vertex s t.
const std::string ply_corner_uv_header =
    "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
    "property float s\nproperty float t\nelement face 2\nproperty list uchar int vertex_indices\n"
    "property list uchar float texcoord\nproperty int texnumber\nend_header\n"
    "0 0 0 9 9\n1 0 0 9 9\n1 1 0 9 9\n0 1 0 9 9\n2 3 0 9 9\n";

TEST_F(MeshIoTest, PlyFaceTexcoordListsArePerCorner) {
  const Mesh mesh = read_mesh(write_text("corners.ply", ply_corner_uv_header +
                                                            "4 0 1 2 3 8 0 0 0.5 0 0.5 0.5 0 0.5 0\n"
                                                            "3 2 1 4 6 0.75 0.5 0.75 0 1 1 0\n"));
  EXPECT_EQ(quad_and_triangle_faces, mesh.faces);
  const std::vector<TexCoord> uv = {{0, 0}, {0.5, 0}, {0.5, 0.5}, {0, 0.5}, {0.75, 0.5}, {0.75, 0}, {1, 1}};
  EXPECT_EQ(uv, mesh.texcoords);
  // Fanned as the faces are; vertices 1 and 2 have a texture coordinate on each side of a seam.
  EXPECT_EQ((std::vector<Face>{{0, 1, 2}, {0, 2, 3}, {4, 5, 6}}), mesh.face_texcoords);

  // The list may come before vertex_indices.
  const Mesh before = read_mesh(write_text(
      "before.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 1\nproperty list uchar double texcoord\nproperty list uchar int vertex_indices\n"
                    "end_header\n0 0 0\n1 0 0\n0 1 0\n6 0.1 0.2 0.3 0.4 0.5 0.6 3 2 0 1\n"));
  EXPECT_EQ((std::vector<Face>{{2, 0, 1}}), before.faces);
  EXPECT_EQ((std::vector<TexCoord>{{0.1, 0.2}, {0.3, 0.4}, {0.5, 0.6}}), before.texcoords);
  EXPECT_EQ((std::vector<Face>{{0, 1, 2}}), before.face_texcoords);
}

TEST_F(MeshIoTest, PlyFaceTexcoordListOfTheWrongLengthNamesTheFace) {
  const std::string file = path("length.ply");
  std::string message = read_error("length.ply", ply_corner_uv_header +
                                                     "4 0 1 2 3 8 0 0 0.5 0 0.5 0.5 0 0.5 0\n"
                                                     "3 2 1 4 4 0.75 0.5 0.75 0 1\n");
  EXPECT_EQ(file + ":20: face 1: texcoord list has 4 values, not 2 for each of its 3 corners", message);
  message = read_error("empty.ply", ply_corner_uv_header + "4 0 1 2 3 0 0\n3 2 1 4 6 0.75 0.5 0.75 0 1 1 0\n");
  EXPECT_TRUE(contains(message, ":19: face 0: texcoord list has 0 values, not 2 for each of its 4 corners")) << message;
  message = read_error("nan.ply", ply_corner_uv_header + "4 0 1 2 3 8 0 0 0.5 0 0.5 nan 0 0.5 0\n"
                                                         "3 2 1 4 6 0.75 0.5 0.75 0 1 1 0\n");
  EXPECT_TRUE(contains(message, ":19: face 0: non-finite texture coordinate")) << message;
}

TEST_F(MeshIoTest, PlyWithoutFacesOrTexcoordsHasNone) {
  const Mesh points = read_mesh(write_text(
      "points.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
                    "property float s\nproperty float t\nend_header\n0 0 0 0.5 0.5\n1 0 0 1 1\n"));
  EXPECT_TRUE(points.texcoords.empty());
  EXPECT_TRUE(points.face_texcoords.empty());
  const Mesh no_faces = read_mesh(write_text(
      "no_faces.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
                      "property float s\nproperty float t\nelement face 0\nproperty list uchar int vertex_indices\n"
                      "end_header\n0 0 0 0.5 0.5\n1 0 0 1 1\n"));
  EXPECT_TRUE(no_faces.faces.empty());
  EXPECT_TRUE(no_faces.texcoords.empty()) << "no texture coordinates without faces, as from OBJ";
  const Mesh plain = read_mesh(write_text("plain.ply", ply_ascii_header + "0 0 0 255\n1 0 0 0\n1 1 0 7\n0.5 1 -2 9\n"
                                                                          "4 3 0 1 2 0.5\n3 2 1 0 1\n"));
  EXPECT_TRUE(plain.texcoords.empty());
  EXPECT_TRUE(plain.face_texcoords.empty());
}

// What the writer puts in s t (a mesh without seams) reads back as it was, in each encoding.
TEST_F(MeshIoTest, PlyVertexTexcoordsRoundTrip) {
  Mesh mesh = awkward_mesh();
  mesh.texcoords = {{0.1, 1.0 / 3.0}, {-0.0, 1e-300}, {0.5, 0.75}, {std::nextafter(1.0, 2.0), 2.0 / 7.0}, {42, -1}};
  mesh.face_texcoords = mesh.faces;
  write_mesh(path("uv.ply"), mesh);
  Mesh back = read_mesh(path("uv.ply"));
  expect_same_mesh(mesh, back);
  ASSERT_EQ(mesh.texcoords.size(), back.texcoords.size());
  for (size_t v = 0; v < mesh.texcoords.size(); ++v)
    EXPECT_EQ(0, std::memcmp(mesh.texcoords[v].data(), back.texcoords[v].data(), sizeof(TexCoord))) << "vertex " << v;
  EXPECT_EQ(mesh.face_texcoords, back.face_texcoords);

  d3dmc::meshio::WriteOptions ascii;
  ascii.ply = d3dmc::meshio::PlyEncoding::ascii;
  ascii.normals = true;
  write_mesh(path("uv_ascii.ply"), mesh, ascii);
  back = read_mesh(path("uv_ascii.ply"));
  EXPECT_EQ(mesh.texcoords, back.texcoords);
  EXPECT_EQ(mesh.face_texcoords, back.face_texcoords);

  // Floats: values a float holds exactly come back exactly.
  mesh.positions = {{0.5, -1.25, 2}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {3.75, 2, -8}};
  mesh.texcoords = {{0.5, 0.25}, {0.125, 1}, {0, 0.0625}, {0.75, 0.375}, {1, 0.5}};
  d3dmc::meshio::WriteOptions floats;
  floats.ply = d3dmc::meshio::PlyEncoding::binary_float;
  write_mesh(path("uv_float.ply"), mesh, floats);
  back = read_mesh(path("uv_float.ply"));
  EXPECT_EQ(mesh.positions, back.positions);
  EXPECT_EQ(mesh.texcoords, back.texcoords);
  EXPECT_EQ(mesh.face_texcoords, back.face_texcoords);
}

// OpenMesh stands in for other PLY tools that write vertex texture coordinates.
TEST_F(MeshIoTest, PlyTexcoordsWrittenByOpenMeshAreRead) {
  using OpenMeshTriangles = OpenMesh::TriMesh_ArrayKernelT<>;
  OpenMeshTriangles theirs;
  theirs.request_vertex_texcoords2D();
  const std::vector<Position> positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  const std::vector<TexCoord> uv = {{0.5, 0.25}, {0.125, 1}, {0, 0.0625}, {0.75, 0.375}};
  std::vector<OpenMeshTriangles::VertexHandle> handles;
  for (size_t v = 0; v < positions.size(); ++v) {
    handles.push_back(theirs.add_vertex({float(positions[v][0]), float(positions[v][1]), float(positions[v][2])}));
    theirs.set_texcoord2D(handles.back(), {float(uv[v][0]), float(uv[v][1])});
  }
  theirs.add_face(handles[0], handles[1], handles[3]);
  theirs.add_face(handles[0], handles[3], handles[2]);
  for (const bool binary : {false, true}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    OpenMesh::IO::Options options = OpenMesh::IO::Options::VertexTexCoord;
    if (binary) options += OpenMesh::IO::Options::Binary;
    const std::string file = path(binary ? "theirs_binary.ply" : "theirs_ascii.ply");
    ASSERT_TRUE(OpenMesh::IO::write_mesh(theirs, file, options));
    const Mesh back = read_mesh(file);
    EXPECT_EQ(positions, back.positions);
    EXPECT_EQ(uv, back.texcoords);
    EXPECT_EQ(back.faces, back.face_texcoords);
  }
}

// ---------------------------------------------------------------------------------------------
// Files

TEST_F(MeshIoTest, MissingFileErrorNamesThePathAndReason) {
  const std::string file = path("does_not_exist.obj");
  const std::string message = error_of([&] { read_mesh(file); });
  EXPECT_TRUE(contains(message, file)) << message;
  EXPECT_TRUE(contains(message, std::strerror(ENOENT))) << message;
  EXPECT_TRUE(contains(error_of([&] { read_mesh(path("does_not_exist.ply")); }), "does_not_exist.ply"));
}

TEST_F(MeshIoTest, FolderIsNotReadableAsMesh) {
  fs::create_directories(path("folder.obj"));
  EXPECT_TRUE(contains(error_of([&] { read_mesh(path("folder.obj")); }), path("folder.obj")));
}

TEST_F(MeshIoTest, UnknownExtensionIsAnError) {
  const std::string file = write_text("mesh.stl", "solid\n");
  EXPECT_TRUE(contains(error_of([&] { read_mesh(file); }), file + ": unknown mesh file extension"));
  EXPECT_TRUE(contains(error_of([&] { write_mesh(path("mesh.off"), awkward_mesh()); }), "unknown mesh file extension"));
  EXPECT_TRUE(contains(error_of([&] { read_mesh(path("no_extension")); }), "unknown mesh file extension"));
}

TEST_F(MeshIoTest, WriteErrorsNameThePath) {
  const std::string unopenable = path("missing_folder/mesh.obj");
  const std::string message = error_of([&] { write_mesh(unopenable, awkward_mesh()); });
  EXPECT_TRUE(contains(message, unopenable + ": cannot open for writing")) << message;
  EXPECT_TRUE(contains(error_of([&] { write_mesh(path("missing_folder/mesh.ply"), awkward_mesh()); }),
                       "missing_folder/mesh.ply"));
}

TEST_F(MeshIoTest, FullDiskIsReportedOnWrite) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  for (const std::string name : {"full.obj", "full.ply"}) {
    fs::create_symlink("/dev/full", path(name));
    const std::string message = error_of([&] { write_mesh(path(name), awkward_mesh()); });
    EXPECT_TRUE(contains(message, path(name) + ": write failed")) << message;
    EXPECT_TRUE(fs::exists("/dev/full"));
  }
}

TEST_F(MeshIoTest, MeshesTheReadersWouldRejectAreNotWritten) {
  Mesh mesh = awkward_mesh();
  mesh.faces.push_back({0, 1, 5});
  EXPECT_TRUE(contains(error_of([&] { write_mesh(path("range.obj"), mesh); }), "face 3 refers to vertex 5"));
  EXPECT_FALSE(fs::exists(path("range.obj")));
  mesh.faces.back() = {0, 1, 1};
  EXPECT_TRUE(contains(error_of([&] { write_mesh(path("degenerate.ply"), mesh); }), "face 3 is degenerate"));
  mesh = awkward_mesh();
  mesh.positions[1][2] = std::nan("");
  EXPECT_TRUE(contains(error_of([&] { write_mesh(path("nan.obj"), mesh); }), "vertex 1 has a non-finite coordinate"));
  EXPECT_TRUE(contains(error_of([&] { write_mesh(path("empty.obj"), Mesh{}); }), "no vertices"));
}

}  // namespace

// A fuzz finding: an element without properties counted in billions takes no byte of a binary
// body; the reader must not loop over its records.
TEST(PlyReader, AnElementWithoutPropertiesCountedInBillionsIsNotLoopedOver) {
  std::string data =
      "ply\nformat binary_little_endian 1.0\nelement extra 4000000000\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  data.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  data.push_back('\3');
  for (int32_t v : {0, 1, 2}) data.append(reinterpret_cast<const char*>(&v), sizeof v);
  const d3dmc::meshio::Mesh mesh = d3dmc::meshio::parse_mesh("extra.ply", data);
  EXPECT_EQ(mesh.positions.size(), 3u);
  EXPECT_EQ(mesh.faces.size(), 1u);
}
