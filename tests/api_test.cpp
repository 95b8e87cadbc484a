// The public library API (api/include/d3dmc): the header before any frame, frames pulled one by
// one as the stream's bytes arrive, errors with the specification's class, the encoder, and the
// C API.
#include <gtest/gtest.h>

#include <d3dmc/d3dmc.h>
#include <d3dmc/decoder.h>
#include <d3dmc/encoder.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {

const std::string kStream = std::string(D3DMC_SOURCE_DIR) + "/conformance/streams/GOM_B_1/stream.d3dmc";

std::vector<uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

// Hands out the stream a few bytes at a time and counts what has been read.
class TrickleSource : public d3dmc::ByteSource {
 public:
  TrickleSource(const std::vector<uint8_t>* bytes, size_t limit, size_t* read) : bytes_(bytes), limit_(limit), read_(read) {}
  size_t read(uint8_t* buffer, size_t size) override {
    size_t n = std::min({size, size_t(7), limit_ - *read_});
    std::copy(bytes_->begin() + long(*read_), bytes_->begin() + long(*read_ + n), buffer);
    *read_ += n;
    // Full reads until the limit, as a blocking source gives them.
    while (n < size && *read_ < limit_) n += read(buffer + n, size - n);
    return n;
  }

 private:
  const std::vector<uint8_t>* bytes_;
  size_t limit_;
  size_t* read_;
};

TEST(Api, TheHeaderSaysWhichCodingToolsTheStreamEnables) {
  const std::string streams = std::string(D3DMC_SOURCE_DIR) + "/conformance/streams/";
  const d3dmc::StreamInfo paper = d3dmc::Decoder::open_file(streams + "GOM_B_1/stream.d3dmc").info();
  EXPECT_FALSE(paper.spatial_prediction || paper.temporal_prediction || paper.residual_contexts ||
               paper.residual_prediction || paper.affine_prediction);
  // Every tool of versions 1.1 to 1.4; then the same without affine prediction; then version 1.5
  // with the tools of all (residual prediction not among them).
  const d3dmc::StreamInfo every = d3dmc::Decoder::open_file(streams + "AFFINE_A_1/stream.d3dmc").info();
  EXPECT_EQ(every.version_minor, 4);
  EXPECT_TRUE(every.spatial_prediction && every.temporal_prediction && every.residual_contexts &&
              every.residual_prediction && every.affine_prediction);
  const d3dmc::StreamInfo no_affine = d3dmc::Decoder::open_file(streams + "AFFINE_C_1/stream.d3dmc").info();
  EXPECT_TRUE(no_affine.residual_contexts && no_affine.residual_prediction);
  EXPECT_FALSE(no_affine.affine_prediction);
  const d3dmc::StreamInfo lean = d3dmc::Decoder::open_file(streams + "LEAN_A_1/stream.d3dmc").info();
  EXPECT_EQ(lean.version_minor, 5);
  EXPECT_TRUE(lean.residual_contexts && lean.affine_prediction);
  EXPECT_FALSE(lean.residual_prediction);
  EXPECT_FALSE(lean.affine_key_geometry || every.affine_key_geometry);
  // Version 1.7: the affine key geometry, on in all and off in a stream that clears it.
  const d3dmc::StreamInfo key = d3dmc::Decoder::open_file(streams + "KEYAFFINE_A_1/stream.d3dmc").info();
  EXPECT_EQ(key.version_minor, 7);
  EXPECT_TRUE(key.affine_prediction && key.affine_key_geometry);
  const d3dmc::StreamInfo no_key = d3dmc::Decoder::open_file(streams + "KEYAFFINE_C_1/stream.d3dmc").info();
  EXPECT_EQ(no_key.version_minor, 7);
  EXPECT_TRUE(no_key.affine_prediction);
  EXPECT_FALSE(no_key.affine_key_geometry);
  // The C API's info says the same.
  d3dmc_decoder* decoder = nullptr;
  ASSERT_EQ(d3dmc_decoder_open_file((streams + "AFFINE_C_1/stream.d3dmc").c_str(), &decoder), D3DMC_OK) << d3dmc_last_error();
  const d3dmc_stream_info* c = d3dmc_decoder_info(decoder);
  EXPECT_EQ(c->version_minor, 4);
  EXPECT_EQ(c->spatial_prediction, 1);
  EXPECT_EQ(c->temporal_prediction, 1);
  EXPECT_EQ(c->residual_contexts, 1);
  EXPECT_EQ(c->residual_prediction, 1);
  EXPECT_EQ(c->affine_prediction, 0);
  EXPECT_EQ(c->affine_key_geometry, 0);
  d3dmc_decoder_close(decoder);
  ASSERT_EQ(d3dmc_decoder_open_file((streams + "KEYAFFINE_A_1/stream.d3dmc").c_str(), &decoder), D3DMC_OK) << d3dmc_last_error();
  EXPECT_EQ(d3dmc_decoder_info(decoder)->affine_key_geometry, 1);
  EXPECT_EQ(d3dmc_decoder_info(decoder)->texcoords, 0);
  d3dmc_decoder_close(decoder);
}

TEST(Api, TexCoordsOfVersion18StreamsPerFaceCorner) {
  const std::string streams = std::string(D3DMC_SOURCE_DIR) + "/conformance/streams/";
  d3dmc::Decoder textured = d3dmc::Decoder::open_file(streams + "TEXCOORD_A_1/stream.d3dmc");
  EXPECT_EQ(textured.info().version_minor, 8);
  EXPECT_TRUE(textured.info().texcoords);
  d3dmc::Frame frame;
  size_t frames = 0;
  std::shared_ptr<const d3dmc::TexCoords> previous;
  while (textured.next(&frame)) {
    ASSERT_TRUE(frame.texcoords) << "frame " << frame.index;
    const d3dmc::TexCoords& t = *frame.texcoords;
    ASSERT_EQ(t.corners.size(), frame.face_count());
    ASSERT_EQ(t.uv.size(), t.values.size());
    for (const auto& c : t.corners)
      for (uint32_t i : c) ASSERT_LT(i, t.uv.size());
    for (size_t i = 0; i < t.uv.size(); ++i)
      for (int c = 0; c < 2; ++c) EXPECT_DOUBLE_EQ(t.uv[i][c], t.origin[c] + t.step * t.values[i][c]);
    // Shared by the frames of a GOM (GOMs of 4), new at each I-mesh.
    if (previous) {
      EXPECT_EQ(previous.get() == frame.texcoords.get(), !frame.intra) << "frame " << frame.index;
    }
    previous = frame.texcoords;
    ++frames;
  }
  EXPECT_EQ(frames, 12u);
  d3dmc::Decoder plain = d3dmc::Decoder::open_file(streams + "TEXCOORD_C_1/stream.d3dmc");
  EXPECT_EQ(plain.info().version_minor, 8);
  EXPECT_FALSE(plain.info().texcoords);
  ASSERT_TRUE(plain.next(&frame));
  EXPECT_FALSE(frame.texcoords);
  // The C API: the values and the corners' indices.
  d3dmc_decoder* decoder = nullptr;
  ASSERT_EQ(d3dmc_decoder_open_file((streams + "TEXCOORD_A_1/stream.d3dmc").c_str(), &decoder), D3DMC_OK) << d3dmc_last_error();
  EXPECT_EQ(d3dmc_decoder_info(decoder)->texcoords, 1);
  d3dmc_frame f;
  ASSERT_EQ(d3dmc_decoder_next(decoder, &f), D3DMC_FRAME) << d3dmc_last_error();
  ASSERT_GT(f.texcoord_count, f.vertex_count) << "the seams: more values than vertices";
  ASSERT_NE(f.texcoords, nullptr);
  ASSERT_NE(f.texcoord_corners, nullptr);
  for (uint32_t i = 0; i < 3 * f.face_count; ++i) ASSERT_LT(f.texcoord_corners[i], f.texcoord_count);
  d3dmc_decoder_close(decoder);
}

TEST(Api, HeaderFirstThenFramesAsTheBytesArrive) {
  const std::vector<uint8_t> bytes = read_file(kStream);
  ASSERT_GT(bytes.size(), 1000u);
  size_t read = 0;
  d3dmc::Decoder decoder =
      d3dmc::Decoder::open(std::make_unique<TrickleSource>(&bytes, bytes.size(), &read));
  const d3dmc::StreamInfo& info = decoder.info();
  EXPECT_EQ(info.frame_count, 12u);
  EXPECT_EQ(info.position_bits, 14);
  EXPECT_GT(info.lattice_step, 0);
  EXPECT_LT(read, 200u);  // the header, not the stream
  d3dmc::Frame frame;
  ASSERT_TRUE(decoder.next(&frame));
  EXPECT_EQ(frame.index, 0u);
  EXPECT_TRUE(frame.intra);
  EXPECT_TRUE(frame.hash_checked);
  EXPECT_LT(read, bytes.size() / 2);  // the first frame came before most of the stream was read
  size_t frames = 1, intra = 1;
  while (decoder.next(&frame)) {
    EXPECT_EQ(frame.index, frames);
    ++frames;
    intra += frame.intra;
    EXPECT_EQ(frame.vertex_count(), 290u);
    const std::vector<float> f = decoder.positions_float(frame);
    const std::vector<double> d = decoder.positions_double(frame);
    ASSERT_EQ(f.size(), 3 * frame.vertex_count());
    EXPECT_DOUBLE_EQ(d[0], info.lattice_origin[0] + info.lattice_step * frame.lattice[0][0]);
    EXPECT_NEAR(f[4], d[4], 1e-4 * std::fabs(d[4]) + 1e-6);
  }
  EXPECT_EQ(frames, 12u);
  EXPECT_EQ(intra, 3u);  // GOM_B_1 has three GOMs
  EXPECT_EQ(read, bytes.size());
}

TEST(Api, ATruncatedStreamDeliversItsFramesThenAnErrorNamingTheUnit) {
  std::vector<uint8_t> bytes = read_file(kStream);
  bytes.resize(bytes.size() * 2 / 3);
  d3dmc::Decoder decoder = d3dmc::Decoder::open_memory(bytes.data(), bytes.size());
  d3dmc::Frame frame;
  size_t frames = 0;
  try {
    while (decoder.next(&frame)) ++frames;
    FAIL() << "a truncated stream ended normally";
  } catch (const d3dmc::Error& error) {
    EXPECT_EQ(error.kind(), "truncated") << error.what();
    EXPECT_GT(error.unit_index(), 0);
    EXPECT_GT(error.byte_offset(), 0u);
  }
  EXPECT_GT(frames, 3u);
  EXPECT_LT(frames, 12u);
  EXPECT_THROW(decoder.next(&frame), d3dmc::Error);  // nothing more after an error
}

TEST(Api, OpeningSomethingElseFailsClearly) {
  const std::string text = "not a stream";
  try {
    d3dmc::Decoder::open_memory(text.data(), text.size());
    FAIL();
  } catch (const d3dmc::Error& error) {
    EXPECT_EQ(error.kind(), "bad_magic");
  }
  try {
    d3dmc::Decoder::open_file("/no/such/stream.d3dmc");
    FAIL();
  } catch (const d3dmc::Error& error) {
    EXPECT_EQ(error.kind(), "io");
    EXPECT_NE(std::string(error.what()).find("/no/such/stream.d3dmc"), std::string::npos);
  }
}

TEST(Api, EncoderFramesComeBackWithinTheLattice) {
  std::vector<uint32_t> triangles;
  const int side = 6;
  for (int y = 0; y + 1 < side; ++y)
    for (int x = 0; x + 1 < side; ++x) {
      const uint32_t v = uint32_t(y * side + x);
      triangles.insert(triangles.end(), {v, v + 1, v + side, v + 1, v + side + 1, v + side});
    }
  auto frame = [&](int f) {
    std::vector<float> xyz;
    for (int i = 0; i < side * side; ++i) xyz.insert(xyz.end(), {float(i % side), float(i / side), float(std::sin(0.3 * (i + f)))});
    return xyz;
  };
  d3dmc::EncoderSettings settings;
  settings.position_bits = 12;
  settings.time_scale = 25;
  d3dmc::Encoder encoder(settings);
  for (int f = 0; f < 6; ++f) encoder.add_frame(frame(f).data(), side * side, triangles.data(), triangles.size() / 3);
  EXPECT_THROW(encoder.add_frame(frame(0).data(), side * side, triangles.data(), triangles.size() / 3, 3), d3dmc::Error);
  std::vector<uint32_t> bad = triangles;
  bad[4] = 99;
  EXPECT_THROW(encoder.add_frame(frame(0).data(), side * side, bad.data(), bad.size() / 3), d3dmc::Error);
  EXPECT_EQ(encoder.frame_count(), 6u);
  d3dmc::EncodeSummary summary;
  const std::vector<uint8_t> stream = encoder.finish(&summary);
  EXPECT_EQ(summary.bytes, stream.size());
  EXPECT_EQ(summary.position_bits, 12);
  d3dmc::Decoder decoder = d3dmc::Decoder::open_memory(stream.data(), stream.size());
  EXPECT_EQ(decoder.info().frame_count, 6u);
  EXPECT_EQ(decoder.info().time_scale, 25u);
  d3dmc::Frame out;
  while (decoder.next(&out)) {
    const std::vector<float> input = frame(int(out.index));
    const std::vector<double> xyz = decoder.positions_double(out);
    for (size_t i = 0; i < xyz.size(); ++i) EXPECT_NEAR(xyz[i], input[i], 0.05) << "frame " << out.index << " value " << i;
  }
  EXPECT_EQ(decoder.frames_decoded(), 6u);
  EXPECT_THROW(d3dmc::Encoder(d3dmc::EncoderSettings{"fast"}), d3dmc::Error);
}

TEST(Api, TheCApiDecodesTheSameFrames) {
  d3dmc_decoder* decoder = nullptr;
  ASSERT_EQ(d3dmc_decoder_open_file(kStream.c_str(), &decoder), D3DMC_OK) << d3dmc_last_error();
  d3dmc::Decoder reference = d3dmc::Decoder::open_file(kStream);
  EXPECT_EQ(d3dmc_decoder_info(decoder)->frame_count, reference.info().frame_count);
  d3dmc_frame frame;
  d3dmc::Frame expected;
  int status;
  while ((status = d3dmc_decoder_next(decoder, &frame)) == D3DMC_FRAME) {
    ASSERT_TRUE(reference.next(&expected));
    EXPECT_EQ(frame.index, expected.index);
    ASSERT_EQ(frame.vertex_count, expected.vertex_count());
    EXPECT_EQ(frame.lattice[3 * 5 + 2], expected.lattice[5][2]);
    EXPECT_EQ(frame.faces[7], (*expected.faces)[2][1]);
  }
  EXPECT_EQ(status, D3DMC_END);
  EXPECT_FALSE(reference.next(&expected));
  d3dmc_decoder_close(decoder);
  EXPECT_EQ(d3dmc_decoder_open_file("/no/such.d3dmc", &decoder), D3DMC_ERROR);
  EXPECT_EQ(decoder, nullptr);
  EXPECT_NE(std::string(d3dmc_last_error()).find("/no/such.d3dmc"), std::string::npos);
}

// A wave over a grid whose second half is turned upside down (an I-mesh by the intra switch),
// as float positions, and its triangles.
struct Wave {
  int side = 8;
  int frames = 10;
  std::vector<uint32_t> triangles;
  Wave() {
    for (int y = 0; y + 1 < side; ++y)
      for (int x = 0; x + 1 < side; ++x) {
        const uint32_t v = uint32_t(y * side + x);
        triangles.insert(triangles.end(), {v, v + 1, v + uint32_t(side), v + 1, v + uint32_t(side) + 1, v + uint32_t(side)});
      }
  }
  size_t vertices() const { return size_t(side * side); }
  std::vector<float> frame(int f) const {
    std::vector<float> xyz;
    for (int i = 0; i < side * side; ++i) {
      const float z = float(std::sin(0.4 * (i % side) + 0.2 * f) * std::cos(0.3 * (i / side)));
      xyz.insert(xyz.end(), {float(i % side), float(i / side), f < frames / 2 ? z : -3 * z});
    }
    return xyz;
  }
  void box(double lo[3], double hi[3]) const {
    for (int c = 0; c < 3; ++c) {
      lo[c] = 1e300;
      hi[c] = -1e300;
    }
    for (int f = 0; f < frames; ++f) {
      const std::vector<float> xyz = frame(f);
      for (size_t i = 0; i < xyz.size(); ++i) {
        lo[i % 3] = std::min(lo[i % 3], double(xyz[i]));
        hi[i % 3] = std::max(hi[i % 3], double(xyz[i]));
      }
    }
  }
};

TEST(Api, FrameByFrameEncodeGivesTheWholeSequenceBytes) {
  const Wave wave;
  double lo[3], hi[3];
  wave.box(lo, hi);
  for (const bool timed : {false, true}) {
    d3dmc::EncoderSettings settings;
    settings.gom_length = 4;
    settings.threads = 2;
    d3dmc::Encoder whole(settings);
    for (int f = 0; f < wave.frames; ++f) {
      if (timed) whole.add_frame(wave.frame(f).data(), wave.vertices(), wave.triangles.data(), wave.triangles.size() / 3, uint32_t(3 * f + 1));
      else whole.add_frame(wave.frame(f).data(), wave.vertices(), wave.triangles.data(), wave.triangles.size() / 3);
    }
    const std::vector<uint8_t> expected = whole.finish();

    d3dmc::Encoder encoder(settings);
    encoder.begin(size_t(wave.frames), lo, hi);
    std::vector<uint8_t> stream;
    for (int f = 0; f < wave.frames; ++f) {
      if (timed) encoder.add_frame(wave.frame(f).data(), wave.vertices(), wave.triangles.data(), wave.triangles.size() / 3, uint32_t(3 * f + 1));
      else encoder.add_frame(wave.frame(f).data(), wave.vertices(), wave.triangles.data(), wave.triangles.size() / 3);
      const std::vector<uint8_t> bytes = encoder.take_output();
      stream.insert(stream.end(), bytes.begin(), bytes.end());
      // Each mesh's units come out once the frame after it is added, and are the stream's own.
      if (f >= 1) {
        EXPECT_FALSE(bytes.empty()) << "frame " << f;
      }
      ASSERT_LE(stream.size(), expected.size());
      EXPECT_TRUE(std::equal(stream.begin(), stream.end(), expected.begin())) << "frame " << f;
    }
    EXPECT_EQ(encoder.frame_count(), size_t(wave.frames));
    EXPECT_LT(stream.size(), expected.size());  // the last mesh and the end are still to come
    d3dmc::EncodeSummary summary;
    const std::vector<uint8_t> rest = encoder.finish(&summary);
    stream.insert(stream.end(), rest.begin(), rest.end());
    EXPECT_EQ(stream, expected) << (timed ? "timed" : "untimed");
    EXPECT_EQ(summary.bytes, expected.size());
  }
}

TEST(Api, FrameByFrameEncodeRefusesWhatTheDeclarationExcludes) {
  const Wave wave;
  double lo[3], hi[3];
  wave.box(lo, hi);
  d3dmc::Encoder encoder;
  encoder.begin(3, lo, hi);
  EXPECT_THROW(encoder.begin(3, lo, hi), d3dmc::Error);
  encoder.add_frame(wave.frame(0).data(), wave.vertices(), wave.triangles.data(), wave.triangles.size() / 3);
  std::vector<float> outside = wave.frame(1);
  outside[3 * 7 + 2] = float(hi[2] + 1);
  try {
    encoder.add_frame(outside.data(), wave.vertices(), wave.triangles.data(), wave.triangles.size() / 3);
    FAIL() << "a vertex outside the box was taken";
  } catch (const d3dmc::Error& error) {
    EXPECT_EQ(error.kind(), "input");
    EXPECT_NE(std::string(error.what()).find("frame 1 vertex 7"), std::string::npos) << error.what();
  }
  encoder.add_frame(wave.frame(1).data(), wave.vertices(), wave.triangles.data(), wave.triangles.size() / 3);
  EXPECT_THROW(encoder.finish(), d3dmc::Error);  // one frame short
  double bad[3] = {0, 0, std::nan("")};
  d3dmc::Encoder other;
  EXPECT_THROW(other.begin(3, bad, hi), d3dmc::Error);
}

std::vector<d3dmc::Frame> pull_all(const std::vector<uint8_t>& bytes) {
  d3dmc::Decoder decoder = d3dmc::Decoder::open_memory(bytes.data(), bytes.size());
  std::vector<d3dmc::Frame> frames;
  d3dmc::Frame frame;
  while (decoder.next(&frame)) frames.push_back(frame);
  return frames;
}

void expect_same(const d3dmc::Frame& a, const d3dmc::Frame& b) {
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.intra, b.intra);
  EXPECT_EQ(a.lattice, b.lattice);
  ASSERT_TRUE(a.faces && b.faces);
  EXPECT_EQ(*a.faces, *b.faces);
  EXPECT_EQ(a.hash_checked, b.hash_checked);
  EXPECT_EQ(a.md5, b.md5);
}

TEST(Api, PushDecodeOfAVersion16StreamByteByByte) {
  // Version 1.6 units have a unit_size of 1 to 5 bytes: the push decoder waits for the whole code.
  const std::vector<uint8_t> bytes =
      read_file(std::string(D3DMC_SOURCE_DIR) + "/conformance/streams/COMPACT_A_1/stream.d3dmc");
  ASSERT_EQ(bytes[5], 6);
  const std::vector<d3dmc::Frame> expected = pull_all(bytes);
  ASSERT_EQ(expected.size(), 22u);
  d3dmc::PushDecoder decoder;
  std::vector<d3dmc::Frame> frames;
  d3dmc::Frame frame;
  for (size_t fed = 0; fed < bytes.size(); ++fed) {
    decoder.feed(bytes.data() + fed, 1);
    while (decoder.next(&frame) == d3dmc::PushDecoder::Status::frame) frames.push_back(frame);
    // Every unit is decoded once its last byte is fed: with the end_of_stream unit still to come,
    // every frame but the last is out (the last waits for the end of the input).
    if (fed + 3 == bytes.size()) {
      EXPECT_EQ(frames.size(), expected.size() - 1);
    }
  }
  EXPECT_EQ(decoder.bytes_buffered(), 0u) << "every unit decoded as it completes";
  decoder.end_of_input();
  while (decoder.next(&frame) == d3dmc::PushDecoder::Status::frame) frames.push_back(frame);
  EXPECT_EQ(decoder.next(&frame), d3dmc::PushDecoder::Status::end);
  ASSERT_EQ(frames.size(), expected.size());
  for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i].md5, expected[i].md5) << "frame " << i;
}

TEST(Api, PushDecodeInSmallChunksGivesTheWholeBufferFrames) {
  const std::vector<uint8_t> bytes = read_file(kStream);
  const std::vector<d3dmc::Frame> expected = pull_all(bytes);
  ASSERT_EQ(expected.size(), 12u);
  for (const size_t chunk : {size_t(1), size_t(7), size_t(500), bytes.size()}) {
    d3dmc::PushDecoder decoder;
    EXPECT_EQ(decoder.info(), nullptr);
    std::vector<d3dmc::Frame> frames;
    d3dmc::Frame frame;
    size_t fed = 0, fed_at_first = 0;
    while (fed < bytes.size()) {
      const size_t n = std::min(chunk, bytes.size() - fed);
      decoder.feed(bytes.data() + fed, n);
      fed += n;
      if (decoder.info()) {
        EXPECT_EQ(decoder.info()->frame_count, 12u);
      }
      d3dmc::PushDecoder::Status status;
      while ((status = decoder.next(&frame)) == d3dmc::PushDecoder::Status::frame) {
        if (frames.empty()) fed_at_first = fed;
        frames.push_back(frame);
      }
      EXPECT_EQ(status, d3dmc::PushDecoder::Status::need_data);
    }
    // The last frame waits for the end of the input (bytes after end_of_stream are an error).
    EXPECT_EQ(frames.size(), 11u) << "chunk " << chunk;
    decoder.end_of_input();
    while (decoder.next(&frame) == d3dmc::PushDecoder::Status::frame) frames.push_back(frame);
    EXPECT_EQ(decoder.next(&frame), d3dmc::PushDecoder::Status::end);
    EXPECT_EQ(decoder.bytes_buffered(), 0u);
    ASSERT_EQ(frames.size(), expected.size()) << "chunk " << chunk;
    for (size_t i = 0; i < frames.size(); ++i) expect_same(frames[i], expected[i]);
    if (chunk < bytes.size()) {
      EXPECT_LT(fed_at_first, bytes.size() / 2) << "chunk " << chunk;
    }
    const std::vector<float> xyz = decoder.positions_float(frames[3]);
    EXPECT_FLOAT_EQ(xyz[5], float(decoder.info()->lattice_origin[2] + decoder.info()->lattice_step * frames[3].lattice[1][2]));
  }
}

TEST(Api, PushDecodeErrorsComeAsSoonAsTheirBytes) {
  const std::vector<uint8_t> bytes = read_file(kStream);
  {
    d3dmc::PushDecoder decoder;
    decoder.feed("D3MX", 4);
    d3dmc::Frame frame;
    try {
      decoder.next(&frame);
      FAIL() << "a wrong magic was taken";
    } catch (const d3dmc::Error& error) {
      EXPECT_EQ(error.kind(), "bad_magic");
    }
    EXPECT_THROW(decoder.next(&frame), d3dmc::Error);
  }
  d3dmc::PushDecoder decoder;
  decoder.feed(bytes.data(), bytes.size() * 2 / 3);
  d3dmc::Frame frame;
  size_t frames = 0;
  while (decoder.next(&frame) == d3dmc::PushDecoder::Status::frame) ++frames;
  EXPECT_GT(frames, 3u);
  decoder.end_of_input();  // truncated
  try {
    while (decoder.next(&frame) == d3dmc::PushDecoder::Status::frame) ++frames;
    FAIL() << "a truncated stream ended normally";
  } catch (const d3dmc::Error& error) {
    EXPECT_EQ(error.kind(), "truncated") << error.what();
  }
  EXPECT_LT(frames, 12u);
}

TEST(Api, TheCApiEncodesFrameByFrameAndDecodesPushedBytes) {
  const Wave wave;
  double lo[3], hi[3];
  wave.box(lo, hi);
  d3dmc_encoder_settings settings;
  d3dmc_encoder_default_settings(&settings);
  settings.threads = 2;
  const uint8_t* data = nullptr;
  size_t size = 0;
  d3dmc_encoder* whole = nullptr;
  ASSERT_EQ(d3dmc_encoder_create(&settings, &whole), D3DMC_OK) << d3dmc_last_error();
  for (int f = 0; f < wave.frames; ++f)
    ASSERT_EQ(d3dmc_encoder_add_frame(whole, wave.frame(f).data(), uint32_t(wave.vertices()), wave.triangles.data(),
                                      uint32_t(wave.triangles.size() / 3)),
              D3DMC_OK);
  ASSERT_EQ(d3dmc_encoder_finish(whole, &data, &size), D3DMC_OK) << d3dmc_last_error();
  const std::vector<uint8_t> expected(data, data + size);
  d3dmc_encoder_close(whole);

  d3dmc_encoder* encoder = nullptr;
  ASSERT_EQ(d3dmc_encoder_create(&settings, &encoder), D3DMC_OK);
  ASSERT_EQ(d3dmc_encoder_begin(encoder, uint32_t(wave.frames), lo, hi), D3DMC_OK) << d3dmc_last_error();
  d3dmc_decoder* decoder = nullptr;
  ASSERT_EQ(d3dmc_decoder_open_push(&decoder), D3DMC_OK);
  EXPECT_EQ(d3dmc_decoder_info(decoder), nullptr);
  std::vector<uint8_t> stream;
  size_t frames = 0;
  d3dmc_frame frame;
  auto pass_on = [&](const uint8_t* bytes, size_t n) {
    stream.insert(stream.end(), bytes, bytes + n);
    ASSERT_EQ(d3dmc_decoder_feed(decoder, bytes, n), D3DMC_OK);
    int status;
    while ((status = d3dmc_decoder_next(decoder, &frame)) == D3DMC_FRAME) {
      EXPECT_EQ(frame.index, frames);
      EXPECT_EQ(frame.vertex_count, wave.vertices());
      ++frames;
    }
    EXPECT_EQ(status, D3DMC_NEED_DATA) << d3dmc_last_error();
  };
  for (int f = 0; f < wave.frames; ++f) {
    ASSERT_EQ(d3dmc_encoder_add_frame(encoder, wave.frame(f).data(), uint32_t(wave.vertices()), wave.triangles.data(),
                                      uint32_t(wave.triangles.size() / 3)),
              D3DMC_OK)
        << d3dmc_last_error();
    ASSERT_EQ(d3dmc_encoder_output(encoder, &data, &size), D3DMC_OK);
    pass_on(data, size);
  }
  // Frames decoded while the encode still runs: each a mesh behind the encoder, and one more
  // behind for its frame_hash.
  EXPECT_EQ(frames, size_t(wave.frames) - 2);
  ASSERT_NE(d3dmc_decoder_info(decoder), nullptr);
  EXPECT_EQ(d3dmc_decoder_info(decoder)->frame_count, uint32_t(wave.frames));
  ASSERT_EQ(d3dmc_encoder_finish(encoder, &data, &size), D3DMC_OK) << d3dmc_last_error();
  pass_on(data, size);
  d3dmc_encoder_close(encoder);
  EXPECT_EQ(stream, expected);
  ASSERT_EQ(d3dmc_decoder_feed_end(decoder), D3DMC_OK);
  while (d3dmc_decoder_next(decoder, &frame) == D3DMC_FRAME) ++frames;
  EXPECT_EQ(d3dmc_decoder_next(decoder, &frame), D3DMC_END) << d3dmc_last_error();
  EXPECT_EQ(frames, size_t(wave.frames));
  std::vector<float> xyz(3 * frame.vertex_count);
  EXPECT_EQ(d3dmc_frame_positions(decoder, &frame, xyz.data()), D3DMC_OK);
  d3dmc_decoder_close(decoder);
  EXPECT_EQ(d3dmc_encoder_create(nullptr, &encoder), D3DMC_OK);
  EXPECT_EQ(d3dmc_encoder_finish(encoder, &data, &size), D3DMC_ERROR);  // no frames
  d3dmc_encoder_close(encoder);
}

}  // namespace
