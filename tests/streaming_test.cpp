// Streaming encode: the sequence analysed and coded a frame at a time gives the bytes of the
// whole-sequence encode, and the outlier search over passes finds what the search over every
// value at once finds.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "encoder.h"
#include "lattice.h"
#include "outliers.h"
#include "test_sequences.h"

using namespace d3dmc;

namespace {

std::vector<meshio::Mesh> fox(size_t frames = 12) {
  return test::load_frames(std::string(D3DMC_SAMPLE_DIR) + "/fox-walk", frames);
}

// The report of the search in passes.
enc::OutlierReport passes(const std::vector<meshio::Mesh>& frames, double lo[3], double hi[3], int* pass_count) {
  enc::OutlierFinder finder;
  for (const meshio::Mesh& frame : frames) finder.add(frame);
  *pass_count = 1;
  while (finder.needs_pass()) {
    for (size_t i = 0; i < frames.size(); ++i) finder.pass_frame(i, frames[i]);
    finder.end_pass();
    ++*pass_count;
  }
  finder.inside_box(lo, hi);
  return finder.report();
}

void expect_same(const std::vector<meshio::Mesh>& frames, const std::string& what) {
  const enc::OutlierReport whole = enc::find_outliers(frames);
  double lo[3], hi[3];
  int pass_count = 0;
  const enc::OutlierReport report = passes(frames, lo, hi, &pass_count);
  ASSERT_EQ(whole.any(), report.any()) << what;
  // The lattice fitted to the vertices inside the bounds is the same either way.
  const enc::Lattice fitted = enc::Lattice::fit(frames, 16, &whole);
  const enc::Lattice boxed = enc::Lattice::from_box(lo, hi, 16);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(fitted.origin[c], boxed.origin[c]) << what;
  EXPECT_EQ(fitted.step, boxed.step) << what;
  if (!whole.any()) return;
  EXPECT_EQ(whole.count, report.count) << what;
  EXPECT_EQ(whole.vertices, report.vertices) << what;
  EXPECT_EQ(whole.spread, report.spread) << what;
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(whole.median[c], report.median[c]) << what;
    EXPECT_EQ(whole.low[c], report.low[c]) << what;
    EXPECT_EQ(whole.high[c], report.high[c]) << what;
  }
  ASSERT_EQ(whole.first.size(), report.first.size()) << what;
  for (size_t k = 0; k < whole.first.size(); ++k) {
    EXPECT_EQ(whole.first[k].frame, report.first[k].frame) << what;
    EXPECT_EQ(whole.first[k].vertex, report.first[k].vertex) << what;
    EXPECT_EQ(whole.first[k].axis, report.first[k].axis) << what;
    EXPECT_EQ(whole.first[k].value, report.first[k].value) << what;
  }
  EXPECT_EQ(enc::describe_outliers(whole), enc::describe_outliers(report)) << what;
}

std::vector<meshio::Mesh> random_frames(size_t frames, size_t vertices, double offset, double scale, unsigned seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal(0, 1);
  std::vector<meshio::Mesh> out(frames);
  for (meshio::Mesh& frame : out)
    for (size_t v = 0; v < vertices; ++v)
      frame.positions.push_back({offset + scale * normal(random), -offset + scale * normal(random), 0.5 * offset + scale * normal(random)});
  return out;
}

TEST(OutlierPasses, AgreeWithTheSearchOverEveryValue) {
  expect_same(fox(), "fox");
  std::vector<meshio::Mesh> frames = random_frames(5, 2000, 0, 1, 1);
  expect_same(frames, "normal");
  frames[3].positions[7][1] = 1e30;
  frames[4].positions[9][0] = -5e4;
  frames[0].positions[0][2] = 2e4;
  expect_same(frames, "normal with outliers");
  // Far from the origin, the coarse bins hold every value: further passes narrow them.
  std::vector<meshio::Mesh> offset = random_frames(4, 3000, 1e6, 0.01, 2);
  expect_same(offset, "offset");
  double lo[3], hi[3];
  int pass_count = 0;
  EXPECT_FALSE(passes(offset, lo, hi, &pass_count).any());
  EXPECT_GT(pass_count, 1);  // the first pass cannot tell
  offset[2].positions[5][0] = 1e6 + 1e3;
  expect_same(offset, "offset with an outlier");
  // Many equal values: a bin that no pass can split, decided at full resolution.
  std::vector<meshio::Mesh> flat = random_frames(3, 30000, 0, 1, 3);
  for (meshio::Mesh& frame : flat)
    for (size_t v = 0; v < frame.positions.size(); v += 4) frame.positions[v] = {0.25, 0.5, 0.75};
  flat[1].positions[1] = {1e9, 0, 0};
  expect_same(flat, "repeated values with an outlier");
  // A grid's integer coordinates, each held by more values than the search collects (80,000 and
  // about 107,000 of each in x and y): a bin of one repeated value is decided in the pass that
  // sees it, not narrowed to the last bit over three more passes.
  std::vector<meshio::Mesh> grid(8);
  for (meshio::Mesh& frame : grid)
    for (int v = 0; v < 40000; ++v) frame.positions.push_back({double(v % 4), double(v / 4 % 3), 0.001 * double(v % 97)});
  expect_same(grid, "grid");
  grid[5].positions[11] = {1e9, 0, 0};
  expect_same(grid, "grid with an outlier");
  // With an outlier the quantiles must be exact: the first pass, one that decides them, the count.
  EXPECT_TRUE(passes(grid, lo, hi, &pass_count).any());
  EXPECT_EQ(pass_count, 3);
  // No spread: no outliers.
  std::vector<meshio::Mesh> point(2);
  for (meshio::Mesh& frame : point) frame.positions.assign(10, {1, 2, 3});
  point[1].positions[3] = {1e20, 2, 3};
  expect_same(point, "one point");
}

TEST(OutlierPasses, ASequenceWithoutOutliersNeedsNoSecondPass) {
  double lo[3], hi[3];
  int pass_count = 0;
  EXPECT_FALSE(passes(fox(), lo, hi, &pass_count).any());
  EXPECT_EQ(pass_count, 1);
}

// Records what a streaming encode hands out.
struct Collected {
  std::vector<uint8_t> bytes;
  std::vector<LatticeFrame> frames;
  size_t deliveries = 0;
  enc::EncodeOutput output() {
    enc::EncodeOutput out;
    out.bytes = [this](const std::vector<uint8_t>& b) {
      bytes.insert(bytes.end(), b.begin(), b.end());
      ++deliveries;
    };
    out.reconstruction = [this](const LatticeFrame& f) { frames.push_back(f); };
    return out;
  }
};

void expect_same_frames(const std::vector<LatticeFrame>& a, const std::vector<LatticeFrame>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].mesh_index, b[i].mesh_index);
    EXPECT_EQ(a[i].mesh_time, b[i].mesh_time);
    EXPECT_EQ(a[i].positions, b[i].positions);
    EXPECT_EQ(*a[i].faces, *b[i].faces);
  }
}

TEST(StreamingEncode, FrameByFrameGivesTheWholeSequenceBytes) {
  std::vector<meshio::Mesh> frames = fox(14);
  // A connectivity change starts a GOM; the GOM length forces another.
  frames[9].faces.pop_back();
  for (size_t i = 10; i < frames.size(); ++i) frames[i].faces = frames[9].faces;
  for (const char* tools : {"all", "paper"}) {
    enc::EncoderConfig config;
    std::string error;
    ASSERT_TRUE(enc::parse_tools(tools, &config.tools, &error));
    config.gom_length = 4;
    config.threads = 2;
    const enc::EncodeResult whole = enc::encode_sequence(frames, config);
    // Frames read one at a time through a source.
    enc::VectorFrameSource source(frames);
    Collected collected;
    const enc::EncodeResult streamed = enc::encode_frames(source, config, collected.output());
    EXPECT_EQ(collected.bytes, whole.stream) << tools;
    EXPECT_TRUE(streamed.stream.empty());
    EXPECT_TRUE(streamed.reconstruction.empty());
    EXPECT_EQ(streamed.stream_bytes, whole.stream.size());
    EXPECT_GT(collected.deliveries, frames.size());  // the header, each mesh's units, the end
    expect_same_frames(collected.frames, whole.reconstruction);
    ASSERT_EQ(streamed.meshes.size(), whole.meshes.size());
    for (size_t i = 0; i < whole.meshes.size(); ++i) {
      EXPECT_EQ(streamed.meshes[i].bytes, whole.meshes[i].bytes);
      EXPECT_EQ(streamed.meshes[i].intra_reason, whole.meshes[i].intra_reason);
    }
    EXPECT_EQ(enc::result_bpvf(streamed), enc::result_bpvf(whole));
    EXPECT_EQ(streamed.quality.d_max, whole.quality.d_max);
  }
}

TEST(StreamingEncode, TheUnitsOfAMeshGoOutWhenTheNextFrameArrives) {
  const std::vector<meshio::Mesh> frames = fox(6);
  enc::EncoderConfig config;
  config.threads = 2;
  const enc::EncodeResult whole = enc::encode_sequence(frames, config);
  enc::VectorFrameSource source(frames);
  const enc::SequenceLayout layout = enc::analyse_sequence(source, config);
  Collected collected;
  enc::SequenceEncoder encoder(config, layout, collected.output());
  encoder.push(frames[0]);
  EXPECT_TRUE(collected.frames.empty());  // the intra switch looks one mesh ahead
  const size_t header = collected.bytes.size();
  EXPECT_GT(header, 0u);
  for (size_t i = 1; i < frames.size(); ++i) {
    encoder.push(frames[i]);
    EXPECT_EQ(collected.frames.size(), i);
    // The bytes so far are the whole encode's first bytes.
    EXPECT_TRUE(std::equal(collected.bytes.begin(), collected.bytes.end(), whole.stream.begin()));
  }
  EXPECT_THROW(encoder.push(frames[0]), enc::EncodeError);  // one more than the layout's
  encoder.finish();
  EXPECT_EQ(collected.bytes, whole.stream);
}

TEST(StreamingEncode, ADeclaredBoxGivesTheSameBytesAndRefusesAVertexOutsideIt) {
  const std::vector<meshio::Mesh> frames = fox(8);
  enc::EncoderConfig config;
  config.threads = 2;
  const enc::EncodeResult whole = enc::encode_sequence(frames, config);
  double lo[3], hi[3];
  for (int c = 0; c < 3; ++c) lo[c] = hi[c] = frames[0].positions[0][c];
  for (const meshio::Mesh& f : frames)
    for (const auto& x : f.positions)
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], x[c]);
        hi[c] = std::max(hi[c], x[c]);
      }
  {
    Collected collected;
    enc::SequenceEncoder encoder(config, enc::declared_layout(frames.size(), lo, hi, config), collected.output());
    for (const meshio::Mesh& f : frames) encoder.push(f);
    encoder.finish();
    EXPECT_EQ(collected.bytes, whole.stream);
  }
  enc::SequenceEncoder encoder(config, enc::declared_layout(frames.size(), lo, hi, config));
  encoder.push(frames[0]);
  meshio::Mesh outside = frames[1];
  outside.positions[5][1] = hi[1] + 1;
  try {
    encoder.push(outside);
    FAIL() << "a vertex outside the box was taken";
  } catch (const enc::EncodeError& error) {
    EXPECT_NE(std::string(error.what()).find("frame 1 vertex 5"), std::string::npos) << error.what();
  }
  enc::SequenceEncoder short_of_frames(config, enc::declared_layout(frames.size(), lo, hi, config));
  short_of_frames.push(frames[0]);
  EXPECT_THROW(short_of_frames.finish(), enc::EncodeError);
}

}  // namespace
