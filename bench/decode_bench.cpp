// d3dmc-decode-bench: the decoder core on given streams, in this process (no output, no
// hashes), as vertex-frames and CABAC bins per second and as a ratio to the first stream. The
// proposal page compares the coding tools' decode times at equal lambda; this takes any streams,
// so that a change to the decoder is measured on the same streams before and after, e.g.
//   d3dmc-enc horse -o paper.d3dmc --tools paper; d3dmc-enc horse -o all.d3dmc
//   d3dmc-decode-bench paper.d3dmc all.d3dmc
// The runs of the streams are interleaved, so that a change of the machine's load touches them
// alike, and timed in the thread's CPU time.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "decoder.h"
#include "engine_bins.h"

namespace {

const char* kUsage =
    "usage: d3dmc-decode-bench STREAM... [--repeats N]\n"
    "  STREAM        d3dmc streams to decode; each is decoded N times, the runs interleaved\n"
    "  --repeats N   timed decodes of each stream, the median is printed (default 15)\n"
    "Prints per stream: median seconds of CPU time, vertex-frames/s, P-mesh CABAC bins/s and the time per\n"
    "vertex-frame as a ratio to the first stream's. Then the arithmetic decoder alone, in bins/s: context-coded\n"
    "bins (independent, 10 % of them the less probable value, four contexts in turn) and bypass bins, one at a\n"
    "time and 8 at a time, with no binarization, parsing or reconstruction around them.\n"
    "Exit status: 0 done, 1 a stream did not decode, 2 usage error or a file that cannot be read.\n";

struct Stream {
  std::string name;
  std::vector<uint8_t> bytes;
  double vertex_frames = 0;
  uint64_t bins = 0;
  std::vector<double> times;
};

double decode_once(Stream& s) {
  d3dmc::dec::DecoderOptions options;
  options.check_hashes = false;
  options.compute_md5 = false;
  uint64_t bins = 0;
  options.bin_count = &bins;
  double vertex_frames = 0;
  const double start = d3dmc::bench::thread_seconds();
  d3dmc::dec::decode_stream(s.bytes.data(), s.bytes.size(), options, [&](const d3dmc::dec::DecodedFrame& f) {
    vertex_frames += double(f.frame.positions.size());
  });
  const double seconds = d3dmc::bench::thread_seconds() - start;
  s.vertex_frames = vertex_frames;
  s.bins = bins;
  return seconds;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<Stream> streams;
  int repeats = 15;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (arg == "--repeats") {
      if (i + 1 >= argc || (repeats = std::atoi(argv[i + 1])) < 1) {
        std::fprintf(stderr, "d3dmc-decode-bench: --repeats needs a count of 1 or more\n%s", kUsage);
        return 2;
      }
      ++i;
      continue;
    }
    if (!arg.empty() && arg[0] == '-') {
      std::fprintf(stderr, "d3dmc-decode-bench: unknown option %s\n%s", arg.c_str(), kUsage);
      return 2;
    }
    std::ifstream in(arg, std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "d3dmc-decode-bench: cannot read %s\n", arg.c_str());
      return 2;
    }
    Stream s;
    s.name = arg;
    s.bytes.assign(std::istreambuf_iterator<char>(in), {});
    streams.push_back(std::move(s));
  }
  if (streams.empty()) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  try {
    for (Stream& s : streams) decode_once(s);  // warm up: tables, caches, the workspace
    for (int r = 0; r < repeats; ++r)
      for (Stream& s : streams) s.times.push_back(decode_once(s));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "d3dmc-decode-bench: %s\n", e.what());
    return 1;
  }
  std::printf("%-40s %10s %10s %15s %12s %12s\n", "stream", "bytes", "seconds", "vertex-frames/s", "bins/s",
              "x first/vf");
  double first_per_vf = 0;
  for (Stream& s : streams) {
    std::sort(s.times.begin(), s.times.end());
    const double t = s.times[s.times.size() / 2];
    const double per_vf = t / s.vertex_frames;
    if (first_per_vf == 0) first_per_vf = per_vf;
    std::printf("%-40s %10zu %10.5f %15.4e %12.4e %12.3f\n", s.name.c_str(), s.bytes.size(), t, s.vertex_frames / t,
                double(s.bins) / t, per_vf / first_per_vf);
  }
  try {
    d3dmc::bench::print_engine_rates(std::max(3, repeats / 3));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "d3dmc-decode-bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
