// Tests of the animation readers and writers (glTF, MD2, PC2, MDD), compressed frames, the folder
// rule and the output encodings, on the real files in tests/data and the shared sequences.
#include "meshio_test_util.h"
#include "animation_io.h"
#include "mesh_io.h"

#include <gtest/gtest.h>
#include <lzma.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace d3dmc::meshio;

using d3dmc::test::contains;
using d3dmc::test::error_of;

namespace {

const std::string kData = std::string(D3DMC_SOURCE_DIR) + "/tests/data";
const std::string kFox = kData + "/Fox.glb";
const std::string kFaerie = kData + "/faerie.md2";
const std::string kShared = D3DMC_SHARED_DATA;
const std::string kSamples = D3DMC_SAMPLE_DIR;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The largest coordinate difference between two frame lists of one vertex count.
double worst_difference(const std::vector<Mesh>& a, const std::vector<Mesh>& b) {
  double worst = 0;
  EXPECT_EQ(a.size(), b.size());
  for (size_t f = 0; f < std::min(a.size(), b.size()); ++f) {
    EXPECT_EQ(a[f].positions.size(), b[f].positions.size()) << "frame " << f;
    EXPECT_EQ(a[f].faces, b[f].faces) << "frame " << f;
    if (a[f].positions.size() != b[f].positions.size()) return INFINITY;
    for (size_t v = 0; v < a[f].positions.size(); ++v)
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(a[f].positions[v][k] - b[f].positions[v][k]));
  }
  return worst;
}

std::vector<Mesh> read_folder(const std::string& folder, size_t limit = SIZE_MAX) {
  std::vector<Mesh> frames;
  for (const std::string& file : list_sequence(folder)) {
    if (frames.size() == limit) break;
    frames.push_back(read_mesh(file));
  }
  return frames;
}

// fox-walk from the shared data, else the bundled copy of the same bake.
std::string fox_walk_folder() {
  return fs::is_directory(kShared + "/fox-walk") ? kShared + "/fox-walk" : kSamples + "/fox-walk";
}

class FormatsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device random;
    folder_ = fs::temp_directory_path() / ("d3dmc_formats_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                                           "_" + std::to_string(getpid()));
    fs::create_directories(folder_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(folder_, ignored);
  }
  std::string path(const std::string& name) const { return (folder_ / name).string(); }
  std::string write_bytes(const std::string& name, const std::string& bytes) const {
    std::ofstream(path(name), std::ios::binary) << bytes;
    return path(name);
  }
  fs::path folder_;
};

std::string gzip(const std::string& data) {
  z_stream s{};
  deflateInit2(&s, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&s, uLong(data.size())) + 64, '\0');
  s.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  s.avail_in = uInt(data.size());
  s.next_out = reinterpret_cast<Bytef*>(out.data());
  s.avail_out = uInt(out.size());
  deflate(&s, Z_FINISH);
  out.resize(s.total_out);
  deflateEnd(&s);
  return out;
}

std::string xz(const std::string& data) {
  std::string out(lzma_stream_buffer_bound(data.size()), '\0');
  size_t used = 0;
  lzma_easy_buffer_encode(6, LZMA_CHECK_CRC64, nullptr, reinterpret_cast<const uint8_t*>(data.data()), data.size(),
                          reinterpret_cast<uint8_t*>(out.data()), &used, out.size());
  out.resize(used);
  return out;
}

// ---------------------------------------------------------------------------------------------
// glTF

TEST(Gltf, FoxWalkBakeMatchesTheWeldedSequence) {
  AnimationOptions options;
  options.clip = "Walk";
  const Animation animation = read_gltf(kFox, options);
  ASSERT_EQ(22u, animation.frames.size());
  EXPECT_EQ(290u, animation.frames[0].positions.size());
  EXPECT_EQ(576u, animation.frames[0].faces.size());
  ASSERT_EQ(22u, animation.times.size());
  EXPECT_DOUBLE_EQ(21.0 / 30.0, animation.times.back());
  // The reference folder holds 6 decimals of a float bake; the model is about 150 units across.
  EXPECT_LT(worst_difference(read_folder(fox_walk_folder()), animation.frames), 1e-4);
}

TEST(Gltf, ClipsAreChosenByNameOrIndexAndAnUnknownOneIsNamed) {
  AnimationOptions by_index;
  by_index.clip = "1";
  AnimationOptions by_name;
  by_name.clip = "Walk";
  EXPECT_EQ(0.0, worst_difference(read_gltf(kFox, by_index).frames, read_gltf(kFox, by_name).frames));
  AnimationOptions first;
  EXPECT_EQ(103u, read_gltf(kFox, first).frames.size());  // Survey, 3.42 s
  AnimationOptions unknown;
  unknown.clip = "Swim";
  const std::string message = error_of([&] { read_gltf(kFox, unknown); });
  EXPECT_TRUE(contains(message, "Fox.glb")) << message;
  EXPECT_TRUE(contains(message, "'Swim'")) << message;
  EXPECT_TRUE(contains(message, "2 'Run'")) << message;
}

TEST(Gltf, TheRateSetsTheFrameTimes) {
  AnimationOptions options;
  options.clip = "Walk";
  options.fps = 60;
  const Animation animation = read_gltf(kFox, options);
  EXPECT_EQ(43u, animation.frames.size());  // 0.7083 s
  AnimationOptions thirty;
  thirty.clip = "Walk";
  const Animation half = read_gltf(kFox, thirty);
  // Every second frame at 60 fps is the frame at 30 fps.
  for (size_t f = 0; f < half.frames.size(); ++f)
    EXPECT_EQ(half.frames[f].positions, animation.frames[2 * f].positions) << f;
}

TEST(Gltf, WeldingKeepsAMapBackToTheFileVertices) {
  AnimationOptions welded;
  welded.clip = "Walk";
  AnimationOptions raw = welded;
  raw.weld = false;
  const Animation a = read_gltf(kFox, welded);
  const Animation b = read_gltf(kFox, raw);
  ASSERT_EQ(1728u, b.frames[0].positions.size());
  ASSERT_EQ(1728u, a.weld.welded.size());
  EXPECT_EQ(b.frames[0].faces, a.weld.faces);
  for (size_t f = 0; f < a.frames.size(); ++f) {
    const Mesh back = unweld(a.frames[f], a.weld);
    EXPECT_EQ(b.frames[f].positions, back.positions) << f;
    EXPECT_EQ(b.frames[f].faces, back.faces) << f;
  }
}

TEST_F(FormatsTest, WeldMapsRoundTripAndBadOnesNameTheLine) {
  AnimationOptions options;
  options.clip = "Walk";
  const Animation a = read_gltf(kFox, options);
  write_weld_map(path("fox.weld"), a.weld);
  const WeldMap back = read_weld_map(path("fox.weld"));
  EXPECT_EQ(a.weld.welded, back.welded);
  EXPECT_EQ(a.weld.faces, back.faces);
  write_bytes("bad.weld", "d3dmc-weld-map 1\n3 2 1\n0\n1\n7\n0 1 2\n");
  const std::string message = error_of([&] { read_weld_map(path("bad.weld")); });
  EXPECT_TRUE(contains(message, "bad.weld:5:")) << message;
}

TEST_F(FormatsTest, GltfOutputReadsBackAsTheFrames) {
  const std::vector<Mesh> frames = read_folder(fox_walk_folder());
  std::vector<double> times;
  for (size_t f = 0; f < frames.size(); ++f) times.push_back(double(f) / 30.0);
  for (const std::string name : {"walk.glb", "walk.gltf"}) {
    write_animation(path(name), frames, times);
    AnimationOptions options;
    options.weld = false;
    const Animation back = read_gltf(path(name), options);
    EXPECT_EQ(frames.size(), back.frames.size()) << name;
    // Floats: a coordinate near 100 is within about 1e-5 of itself.
    EXPECT_LT(worst_difference(frames, back.frames), 2e-5) << name;
  }
  EXPECT_TRUE(slurp(path("walk.glb")).compare(0, 4, "glTF") == 0);
}

TEST_F(FormatsTest, BrokenGltfNamesTheFile) {
  std::string bytes = slurp(kFox);
  write_bytes("cut.glb", bytes.substr(0, bytes.size() / 2));
  std::string message = error_of([&] { read_gltf(path("cut.glb"), {}); });
  EXPECT_TRUE(contains(message, "cut.glb: byte offset 8: the header gives a length of 162852 bytes, the file has 81426"))
      << message;
  bytes[20] = '!';  // the JSON chunk's opening brace
  write_bytes("json.glb", bytes);
  message = error_of([&] { read_gltf(path("json.glb"), {}); });
  EXPECT_TRUE(contains(message, "json.glb: not a readable glTF 2.0 file")) << message;
  write_bytes("text.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [}");
  message = error_of([&] { read_gltf(path("text.gltf"), {}); });
  EXPECT_TRUE(contains(message, "text.gltf")) << message;
}

// ---------------------------------------------------------------------------------------------
// MD2

TEST(Md2, FaerieFramesInFileOrderMatchTheBake) {
  const Animation animation = read_md2(kFaerie);
  ASSERT_EQ(198u, animation.frames.size());
  EXPECT_EQ(366u, animation.frames[0].positions.size());
  EXPECT_EQ(654u, animation.frames[0].faces.size());
  EXPECT_EQ("stand01", animation.frame_names[0]);
  const bool shared = fs::is_directory(kShared + "/faerie-md2");
  const std::vector<Mesh> reference = read_folder(shared ? kShared + "/faerie-md2" : kSamples + "/faerie-md2");
  const std::vector<Mesh> frames(animation.frames.begin(), animation.frames.begin() + long(reference.size()));
  // The bake was written with 6 decimals.
  EXPECT_LT(worst_difference(reference, frames), 1e-6);
}

TEST_F(FormatsTest, BrokenMd2NamesTheByteOffset) {
  const std::string bytes = slurp(kFaerie);
  write_bytes("cut.md2", bytes.substr(0, 5000));
  std::string message = error_of([&] { read_md2(path("cut.md2")); });
  EXPECT_TRUE(contains(message, "cut.md2: byte offset 2016: the triangles (654 x 12 bytes)")) << message;
  write_bytes("cut.md2", bytes.substr(0, 20000));
  message = error_of([&] { read_md2(path("cut.md2")); });
  EXPECT_TRUE(contains(message, "cut.md2: byte offset 9864: the frames (198 x 1504 bytes)")) << message;
  std::string bad = bytes;
  bad[2016] = char(0xff);  // first triangle's first vertex index: 0x..ff > 366
  bad[2017] = char(0x7f);
  write_bytes("bad.md2", bad);
  message = error_of([&] { read_md2(path("bad.md2")); });
  EXPECT_TRUE(contains(message, "byte offset 2016: triangle 0 refers to vertex 32767 of 366")) << message;
  write_bytes("not.md2", "IDP3" + bytes.substr(4));
  EXPECT_TRUE(contains(error_of([&] { read_md2(path("not.md2")); }), "no IDP2 magic"));
}

// ---------------------------------------------------------------------------------------------
// Point caches

TEST_F(FormatsTest, PointCachesRoundTripOverTheirBaseMesh) {
  const std::vector<Mesh> frames = read_folder(fox_walk_folder());
  std::vector<double> times;
  for (size_t f = 0; f < frames.size(); ++f) times.push_back(0.5 + double(f) / 24.0);
  for (const std::string name : {"walk.pc2", "walk.mdd"}) {
    write_animation(path(name), frames, times);
    AnimationOptions options;
    options.base_mesh = list_sequence(fox_walk_folder()).front();
    const Animation back = read_animation(path(name), options);
    EXPECT_LT(worst_difference(frames, back.frames), 1e-5) << name;
    if (name == "walk.mdd") {
      ASSERT_EQ(times.size(), back.times.size());
      EXPECT_NEAR(times.back(), back.times.back(), 1e-6);
    } else {
      EXPECT_TRUE(back.times.empty());
    }
  }
  EXPECT_EQ(32u + frames.size() * 290 * 12, fs::file_size(path("walk.pc2")));
}

TEST_F(FormatsTest, PointCacheErrorsNameTheCountsAndOffsets) {
  const std::vector<Mesh> frames = read_folder(fox_walk_folder(), 3);
  write_animation(path("walk.pc2"), frames, {0, 1, 2});
  Mesh other = frames[0];
  other.positions.pop_back();
  other.faces.clear();
  write_mesh(path("other.obj"), other);
  AnimationOptions options;
  options.base_mesh = path("other.obj");
  std::string message = error_of([&] { read_animation(path("walk.pc2"), options); });
  EXPECT_TRUE(contains(message, "walk.pc2: byte offset 16: 290 points, but the base mesh has 289 vertices")) << message;
  options.base_mesh.clear();
  EXPECT_TRUE(contains(error_of([&] { read_animation(path("walk.pc2"), options); }), "--base"));
  options.base_mesh = list_sequence(fox_walk_folder()).front();
  const std::string bytes = slurp(path("walk.pc2"));
  write_bytes("cut.pc2", bytes.substr(0, bytes.size() - 1));
  message = error_of([&] { read_animation(path("cut.pc2"), options); });
  EXPECT_TRUE(contains(message, "cut.pc2: byte offset 32: the samples")) << message;
}

// ---------------------------------------------------------------------------------------------
// VRML97

TEST_F(FormatsTest, VrmlInterpolatorRoundTripsWithItsKeyTimes) {
  const std::vector<Mesh> frames = read_folder(fox_walk_folder());
  std::vector<double> times;
  for (size_t f = 0; f < frames.size(); ++f) times.push_back(2.0 + double(f) / 30.0);
  write_animation(path("walk.wrl"), frames, times);
  const Animation back = read_animation(path("walk.wrl"));
  // 9 significant digits: float precision.
  EXPECT_LT(worst_difference(frames, back.frames), 1e-5);
  ASSERT_EQ(frames.size(), back.times.size());
  // Key times are fractions of the cycle, which starts at 0.
  EXPECT_NEAR(0.0, back.times.front(), 1e-12);
  EXPECT_NEAR(21.0 / 30.0, back.times.back(), 1e-12);
  EXPECT_NEAR(10.0 / 30.0, back.times[10], 1e-12);
}

TEST_F(FormatsTest, VrmlPolygonsRoutesAndErrorsNamingTheLine) {
  const std::string head = "#VRML V2.0 utf8\n";
  const std::string face_set =
      "Shape { geometry IndexedFaceSet {\n coord DEF C Coordinate { point [ 0 0 0, 1 0 0, 1 1 0, 0 1 0 ] }\n"
      " coordIndex [ 0 1 2 3 -1 ] } }\n";
  const std::string other = "Shape { geometry IndexedFaceSet { coord Coordinate { point [ 5 5 5, 6 5 5, 6 6 5 ] } coordIndex [ 0 1 2 ] } }\n";
  const std::string interpolator =
      "DEF T TimeSensor { cycleInterval 4 }\nDEF I CoordinateInterpolator {\n key [ 0 0.5 ]\n"
      " keyValue [ 0 0 0, 1 0 0, 1 1 0, 0 1 0,  0 0 1, 1 0 1, 1 1 1, 0 1 1 ] }\n"
      "ROUTE T.fraction_changed TO I.set_fraction\nROUTE I.value_changed TO C.set_point\n";
  write_bytes("quad.wrl", head + other + face_set + interpolator);
  const Animation a = read_animation(path("quad.wrl"));
  ASSERT_EQ(2u, a.frames.size());
  EXPECT_EQ((std::vector<std::array<uint32_t, 3>>{{0, 1, 2}, {0, 2, 3}}), a.frames[0].faces);
  EXPECT_EQ(1.0, a.frames[1].positions[3][2]);
  EXPECT_EQ(2.0, a.times[1]);  // key 0.5 of a 4 s cycle
  std::string bad = head + face_set + interpolator;
  bad.replace(bad.find("0.5"), 3, "0.x");
  write_bytes("bad.wrl", bad);
  std::string message = error_of([&] { read_animation(path("bad.wrl")); });
  EXPECT_TRUE(contains(message, "bad.wrl:7: unparsable number '0.x' in key")) << message;
  bad = head + face_set + interpolator;
  bad.replace(bad.find("0 1 2 3 -1"), 10, "0 1 2 9 -1");
  write_bytes("index.wrl", bad);
  message = error_of([&] { read_animation(path("index.wrl")); });
  EXPECT_TRUE(contains(message, "index.wrl:4: coordIndex polygon 0 refers to vertex 9 of 4")) << message;
  write_bytes("static.wrl", head + face_set);
  EXPECT_TRUE(contains(error_of([&] { read_animation(path("static.wrl")); }), "no CoordinateInterpolator"));
}

// ---------------------------------------------------------------------------------------------
// Compressed frames

TEST_F(FormatsTest, GzipAndXzFramesReadAsTheirContents) {
  const std::string frame = list_sequence(fox_walk_folder()).front();
  const Mesh plain = read_mesh(frame);
  const std::string text = slurp(frame);
  write_bytes("a.obj.gz", gzip(text));
  write_bytes("a.obj.xz", xz(text));
  write_mesh(path("b.ply"), plain);
  write_bytes("b.ply.gz", gzip(slurp(path("b.ply"))));
  for (const std::string name : {"a.obj.gz", "a.obj.xz", "b.ply.gz"}) {
    const Mesh mesh = read_mesh(path(name));
    EXPECT_EQ(plain.positions, mesh.positions) << name;
    EXPECT_EQ(plain.faces, mesh.faces) << name;
  }
}

TEST_F(FormatsTest, BrokenCompressedFramesNameFileAndOffset) {
  const std::string text = slurp(list_sequence(fox_walk_folder()).front());
  const std::string gz = gzip(text);
  write_bytes("cut.obj.gz", gz.substr(0, gz.size() / 2));
  std::string message = error_of([&] { read_mesh(path("cut.obj.gz")); });
  EXPECT_TRUE(contains(message, "cut.obj.gz: gzip data truncated at byte offset")) << message;
  write_bytes("plain.obj.gz", text);
  EXPECT_TRUE(contains(error_of([&] { read_mesh(path("plain.obj.gz")); }), "not gzip data"));
  const std::string x = xz(text);
  std::string corrupt = x;
  corrupt[x.size() / 2] = char(corrupt[x.size() / 2] ^ 0x55);
  write_bytes("bad.obj.xz", corrupt);
  message = error_of([&] { read_mesh(path("bad.obj.xz")); });
  EXPECT_TRUE(contains(message, "bad.obj.xz: corrupt xz data near byte offset")) << message;
  // The limit holds for the decompressed size.
  ReadOptions small;
  small.max_file_bytes = text.size() - 1;
  write_bytes("big.obj.gz", gz);
  EXPECT_TRUE(contains(error_of([&] { read_mesh(path("big.obj.gz"), small); }), "decompresses to more than"));
  // An error inside the decompressed text names its line.
  write_bytes("line.obj.gz", gzip("v 1 2 3\nv 1 2 x\n"));
  EXPECT_TRUE(contains(error_of([&] { read_mesh(path("line.obj.gz")); }), "line.obj.gz:2: unparsable number"));
}

// ---------------------------------------------------------------------------------------------
// Folders: which files are frames

TEST_F(FormatsTest, FolderSkipsMeshFilesThatAreNotNumberedAsTheFrames) {
  const std::string frame = list_sequence(fox_walk_folder()).front();
  const std::string text = slurp(frame);
  for (int i = 0; i < 3; ++i) write_bytes("frame_000" + std::to_string(i) + ".obj", text);
  write_bytes("head-reference.obj", text);
  write_bytes("other_7.obj", text);
  write_bytes("notes.txt", "");
  const SequenceListing listing = scan_sequence(folder_.string());
  ASSERT_EQ(3u, listing.frames.size());
  EXPECT_EQ(path("frame_0002.obj"), listing.frames.back());
  ASSERT_EQ(2u, listing.skipped.size());
  EXPECT_EQ(path("head-reference.obj"), listing.skipped[0].file);
  EXPECT_TRUE(contains(listing.skipped[0].reason, "no frame number")) << listing.skipped[0].reason;
  EXPECT_TRUE(contains(listing.skipped[1].reason, "other_<N>")) << listing.skipped[1].reason;
  ASSERT_EQ(1u, listing.ignored.size());
  // Compressed frames are frames too.
  write_bytes("frame_0003.obj.gz", gzip(text));
  EXPECT_EQ(path("frame_0003.obj.gz"), scan_sequence(folder_.string()).frames.back());
}

TEST_F(FormatsTest, FolderWithTwoEqualFrameSetsIsAnError) {
  for (const std::string name : {"a_1.obj", "a_2.obj", "b_1.obj", "b_2.obj"}) write_bytes(name, "v 0 0 0\n");
  const std::string message = error_of([&] { scan_sequence(folder_.string()); });
  EXPECT_TRUE(contains(message, "two sets of 2 numbered frames, a_<N> and b_<N>")) << message;
}

// ---------------------------------------------------------------------------------------------
// Output encodings

TEST_F(FormatsTest, PlyEncodingsAndNormalsReadBack) {
  const Mesh mesh = read_mesh(list_sequence(fox_walk_folder()).front());
  WriteOptions ascii;
  ascii.ply = PlyEncoding::ascii;
  ascii.normals = true;
  write_mesh(path("a.ply"), mesh, ascii);
  EXPECT_EQ(mesh.positions, read_mesh(path("a.ply")).positions);  // shortest exact text
  EXPECT_TRUE(contains(slurp(path("a.ply")), "format ascii 1.0\nelement vertex 290\n"));
  EXPECT_TRUE(contains(slurp(path("a.ply")), "property float nz\n"));
  WriteOptions single;
  single.ply = PlyEncoding::binary_float;
  write_mesh(path("f.ply"), mesh, single);
  const Mesh f = read_mesh(path("f.ply"));
  for (size_t v = 0; v < mesh.positions.size(); ++v)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(double(float(mesh.positions[v][k])), f.positions[v][k]);
  write_mesh(path("d.ply"), mesh);
  // 4 bytes less per coordinate, and "float" one letter shorter than "double" in each of 3 lines.
  EXPECT_EQ(fs::file_size(path("d.ply")) - 290 * 12, fs::file_size(path("f.ply")) + 3);
  WriteOptions normals;
  normals.normals = true;
  write_mesh(path("n.obj"), mesh, normals);
  EXPECT_EQ(mesh.positions, read_mesh(path("n.obj")).positions);
  EXPECT_EQ(mesh.faces, read_mesh(path("n.obj")).faces);
  const std::string text = slurp(path("n.obj"));
  EXPECT_EQ(290, std::count(text.begin(), text.end(), 'n'));  // one "vn" line per vertex
  EXPECT_TRUE(contains(text, "f 1//1 "));
  const auto n = compute_normals(mesh);
  for (const auto& x : n) EXPECT_NEAR(1.0, std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]), 1e-12);
}

}  // namespace
