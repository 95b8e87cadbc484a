// encode_wave OUT.d3dmc: encodes a waving 16 x 16 grid of 24 frames with the encoder API,
// decodes the stream again with the decoder API and checks every position against the input
// within the lattice's precision. Exit status 1 if any is off.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

#include <d3dmc/encoder.h>

namespace {

constexpr int kSide = 16, kFrames = 24;

std::vector<double> grid(int frame) {
  std::vector<double> xyz;
  for (int y = 0; y < kSide; ++y)
    for (int x = 0; x < kSide; ++x) {
      xyz.push_back(x);
      xyz.push_back(y);
      xyz.push_back(2.0 * std::sin(0.4 * x + 0.25 * frame) * std::cos(0.3 * y));
    }
  return xyz;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: encode_wave OUT.d3dmc\n");
    return 2;
  }
  std::vector<uint32_t> triangles;
  for (int y = 0; y + 1 < kSide; ++y)
    for (int x = 0; x + 1 < kSide; ++x) {
      const uint32_t v = uint32_t(y * kSide + x);
      triangles.insert(triangles.end(), {v, v + 1, v + kSide, v + 1, v + kSide + 1, v + kSide});
    }
  try {
    d3dmc::EncoderSettings settings;
    settings.position_bits = 14;
    settings.lambda = 1e-6;
    d3dmc::Encoder encoder(settings);
    for (int f = 0; f < kFrames; ++f)
      encoder.add_frame(grid(f).data(), kSide * kSide, triangles.data(), triangles.size() / 3);
    d3dmc::EncodeSummary summary;
    const std::vector<uint8_t> stream = encoder.finish(&summary);
    std::ofstream(argv[1], std::ios::binary).write(reinterpret_cast<const char*>(stream.data()), std::streamsize(stream.size()));
    std::printf("%zu bytes, %.3f bpvf, %d position bits\n", summary.bytes, summary.bits_per_vertex_frame,
                summary.position_bits);

    d3dmc::Decoder decoder = d3dmc::Decoder::open_memory(stream.data(), stream.size());
    d3dmc::Frame frame;
    double worst = 0;
    while (decoder.next(&frame)) {
      const std::vector<double> input = grid(int(frame.index));
      const std::vector<double> xyz = decoder.positions_double(frame);
      for (size_t i = 0; i < xyz.size(); ++i) worst = std::fmax(worst, std::fabs(xyz[i] - input[i]));
    }
    std::printf("%zu frames decoded, largest coordinate error %.3g\n", decoder.frames_decoded(), worst);
    if (decoder.frames_decoded() != size_t(kFrames) || !(worst < 0.1)) {
      std::fprintf(stderr, "encode_wave: the decoded frames do not match the input\n");
      return 1;
    }
  } catch (const d3dmc::Error& error) {
    std::fprintf(stderr, "encode_wave: %s (%s)\n", error.what(), error.kind().c_str());
    return 1;
  }
  return 0;
}
