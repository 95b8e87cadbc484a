// Encoder and decoder throughput on a real sequence, in vertex-frames per second, with ratios
// against the direct mode measured in the same run (the machine is noisy; ratios travel better).
//   d3dmc-bench [SEQUENCE_FOLDER] [repeats]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "decoder.h"
#include "encoder.h"
#include "mesh_io.h"

using namespace d3dmc;

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

template <typename F>
double best_of(int repeats, F&& run) {
  double best = 1e300;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    run();
    best = std::min(best, seconds_since(start));
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string folder = argc > 1 ? argv[1] : std::string(D3DMC_SHARED_DATA) + "/horse-gallop";
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  std::vector<meshio::Mesh> frames;
  try {
    for (const std::string& f : meshio::list_sequence(folder)) frames.push_back(meshio::read_mesh(f));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "d3dmc-bench: %s\n", e.what());
    return 2;
  }
  const double vertex_frames = double(frames.size()) * double(frames[0].positions.size());
  std::printf("%s: %zu frames x %zu vertices, best of %d runs\n\n", folder.c_str(), frames.size(),
              frames[0].positions.size(), repeats);

  struct Config {
    const char* name;
    enc::Mode mode;
    int qbits;
    int threads;
    bool tools;  // every version 1.1 tool and the encoder's defaults; else the paper's configuration
  };
  const Config configs[] = {
      {"direct, 8 bits", enc::Mode::direct, 8, 1, false},
      {"fixed, 8 bits", enc::Mode::fixed, 8, 1, false},
      {"rdo, 8 bits, 1 thread", enc::Mode::rdo, 8, 1, false},
      {"rdo, 5..11 bits, 1 thread", enc::Mode::rdo, 0, 1, false},
      {"rdo, 5..11 bits, 2 threads", enc::Mode::rdo, 0, 2, false},
      {"rdo-ti-direct, 5..11, 2 thr", enc::Mode::rdo_trilinear_direct, 0, 2, false},
      {"rdo-ti, 5..11, 2 threads", enc::Mode::rdo_trilinear, 0, 2, false},
      {"rdo + all tools, 2 threads", enc::Mode::rdo, 0, 2, true},
  };
  auto make_config = [](const Config& c) {
    enc::EncoderConfig config;
    config.mode = c.mode;
    config.mv_quant_bits = c.qbits;
    config.threads = c.threads;
    if (!c.tools) {
      config.tools = enc::CodingTools::paper();
      config.position_bits = 14;
      config.squared_error = false;
    }
    return config;
  };
  std::printf("%-30s %10s %14s %10s %10s %10s\n", "encode", "seconds", "vertex-frames/s", "x direct", "x rdo", "bpvf");
  double direct_seconds = 0, rdo_seconds = 0;
  std::vector<uint8_t> direct_stream, rdo_stream, tools_stream;
  for (const Config& c : configs) {
    const enc::EncoderConfig config = make_config(c);
    enc::EncodeResult result;
    const double s = best_of(repeats, [&] { result = enc::encode_sequence(frames, config); });
    if (c.mode == enc::Mode::direct) {
      direct_seconds = s;
      direct_stream = result.stream;
    }
    if (c.mode == enc::Mode::rdo && c.qbits == 0 && c.threads == 2) {
      if (c.tools) {
        tools_stream = result.stream;
      } else {
        rdo_stream = result.stream;
        rdo_seconds = s;
      }
    }
    std::printf("%-30s %10.3f %14.3e %10.2f %10s %10.3f\n", c.name, s, vertex_frames / s, s / direct_seconds,
                rdo_seconds > 0 ? (std::to_string(s / rdo_seconds).substr(0, 4)).c_str() : "-",
                8.0 * double(result.stream.size()) / vertex_frames);
  }

  std::printf("\n%-30s %10s %14s %10s %10s\n", "decode (one thread)", "seconds", "vertex-frames/s", "x direct", "x rdo");
  const Config& rdo_config = configs[4];
  const Config& tools_config = configs[7];
  double direct_decode = 0, rdo_decode = 0;
  for (const auto& [name, stream, md5, source] :
       {std::make_tuple("direct stream, hashes checked", &direct_stream, true, &configs[0]),
        std::make_tuple("rdo stream, hashes checked", &rdo_stream, true, &rdo_config),
        std::make_tuple("rdo + tools, hashes checked", &tools_stream, true, &tools_config),
        std::make_tuple("direct stream, no hashing", &direct_stream, false, &configs[0]),
        std::make_tuple("rdo stream, no hashing", &rdo_stream, false, &rdo_config),
        std::make_tuple("rdo + tools, no hashing", &tools_stream, false, &tools_config)}) {
    dec::DecoderOptions options;
    options.compute_md5 = md5;
    std::vector<uint8_t> bare;
    const std::vector<uint8_t>* input = stream;
    if (!md5) {  // the same stream without its frame_hash units
      enc::EncoderConfig config = make_config(*source);
      config.frame_hash = false;
      bare = enc::encode_sequence(frames, config).stream;
      input = &bare;
    }
    size_t decoded = 0;
    const double s = best_of(repeats, [&] {
      decoded = 0;
      dec::decode_stream(input->data(), input->size(), options, [&](const dec::DecodedFrame&) { ++decoded; });
    });
    if (direct_decode == 0) direct_decode = s;
    if (source == &rdo_config) rdo_decode = s;
    // The tools' stream against the paper's rdo stream of the same hashing, decoded just before.
    const double vs_rdo = source == &tools_config && rdo_decode > 0 ? s / rdo_decode : 0;
    std::printf("%-30s %10.3f %14.3e %10.2f %10s\n", name, s, vertex_frames / s, s / direct_decode,
                vs_rdo > 0 ? std::to_string(vs_rdo).substr(0, 4).c_str() : "-");
  }
  return 0;
}
