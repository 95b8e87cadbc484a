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

}  // namespace
