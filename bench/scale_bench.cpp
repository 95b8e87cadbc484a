// Long sequences and large meshes: the encoder's and the decoder's peak memory and time on a
// synthetic sequence (a grid under a travelling wave) of several lengths, printed per vertex and
// per vertex-frame, with ratios to the shortest run measured in the same run.
//   d3dmc-scale-bench [--grid N] [--frames F1,F2,...] [--large N] [ENCODER DECODER]
// Defaults: a 32 x 32 grid at 48, 480 and 4800 frames, and one 1000 x 1000 grid (1 M vertices)
// at 3 frames (--large 0 skips it). The frames are written as OBJ files to a temporary folder.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "child_process.h"

namespace fs = std::filesystem;
using d3dmc::bench::measure_main;
using d3dmc::bench::Run;
using d3dmc::bench::run;

namespace {

// Frame f of an n x n grid of unit spacing whose height is a wave travelling along x.
void write_frame(const fs::path& path, int n, int f) {
  std::ofstream out(path);
  char line[96];
  const double phase = 0.07 * f;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double z = 2.0 * std::sin(0.3 * x - phase) * std::cos(0.2 * y + 0.5 * phase);
      std::snprintf(line, sizeof line, "v %d %d %.6f\n", x, y, z);
      out << line;
    }
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const int a = y * n + x + 1, b = a + 1, c = a + n, d = c + 1;
      out << "f " << a << ' ' << b << ' ' << d << "\nf " << a << ' ' << d << ' ' << c << '\n';
    }
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

struct Row {
  int grid, frames;
  Run encode, decode;
  double vertex_frames() const { return double(grid) * grid * frames; }
};

Row measure_sequence(const std::string& encoder, const std::string& decoder, const fs::path& work, int n,
                     int frames) {
  const fs::path folder = work / ("grid" + std::to_string(n) + "x" + std::to_string(frames));
  fs::create_directories(folder);
  for (int f = 0; f < frames; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.obj", f);
    write_frame(folder / name, n, f);
  }
  const std::string stream = (work / "s.d3dmc").string();
  Row row{n, frames, {}, {}};
  row.encode = run({encoder, folder.string(), "-o", stream, "-q", "-y", "--no-hash", "--threads", "1"});
  row.decode = run({decoder, stream, "-q"});
  fs::remove_all(folder);
  fs::remove(stream);
  return row;
}

void print(const Row& r, const Row& base) {
  const double vertices = double(r.grid) * r.grid;
  std::printf("%5d x %-5d %6d frames  encode %8.2f s %8.1f MB  %7.3f us/vf  %7.1f B/vertex  |  "
              "decode %7.2f s %7.1f MB  %7.3f us/vf  |  vs first: enc mem x%.2f, time/vf x%.2f; "
              "dec mem x%.2f, time/vf x%.2f%s\n",
              r.grid, r.grid, r.frames, r.encode.seconds, r.encode.peak_mb, 1e6 * r.encode.cpu_seconds / r.vertex_frames(),
              r.encode.peak_mb * 1048576.0 / vertices, r.decode.seconds, r.decode.peak_mb,
              1e6 * r.decode.cpu_seconds / r.vertex_frames(), r.encode.peak_mb / base.encode.peak_mb,
              (r.encode.cpu_seconds / r.vertex_frames()) / (base.encode.cpu_seconds / base.vertex_frames()),
              r.decode.peak_mb / base.decode.peak_mb,
              (r.decode.cpu_seconds / r.vertex_frames()) / (base.decode.cpu_seconds / base.vertex_frames()),
              r.encode.status || r.decode.status ? "  (A TOOL FAILED)" : "");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2 && std::string(argv[1]) == "--measure") return measure_main(argc, argv);
  int grid = 32, large = 1000;
  std::vector<int> lengths = {48, 480, 4800};
  std::vector<std::string> tools;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--grid" || arg == "--large" || arg == "--frames") && i + 1 < argc) {
      const std::string v = argv[++i];
      if (arg == "--grid") grid = std::atoi(v.c_str());
      else if (arg == "--large") large = std::atoi(v.c_str());
      else {
        lengths.clear();
        for (size_t at = 0; at < v.size();) {
          const size_t comma = std::min(v.find(',', at), v.size());
          lengths.push_back(std::atoi(v.substr(at, comma - at).c_str()));
          at = comma + 1;
        }
      }
    } else if (arg == "-h" || arg == "--help") {
      std::puts("usage: d3dmc-scale-bench [--grid N] [--frames F1,F2,...] [--large N] [ENCODER DECODER]");
      return 0;
    } else {
      tools.push_back(arg);
    }
  }
  if (grid < 2 || lengths.empty() || tools.size() == 1 || tools.size() > 2) {
    std::fputs("usage: d3dmc-scale-bench [--grid N] [--frames F1,F2,...] [--large N] [ENCODER DECODER]\n", stderr);
    return 2;
  }
  const fs::path self = fs::canonical("/proc/self/exe").parent_path().parent_path();
  const std::string encoder = tools.empty() ? (self / "encoder/d3dmc-enc").string() : tools[0];
  const std::string decoder = tools.empty() ? (self / "decoder/d3dmc-dec").string() : tools[1];
  const fs::path work = fs::temp_directory_path() / ("d3dmc-scale-" + std::to_string(getpid()));
  fs::create_directories(work);
  std::printf("encoder %s\ndecoder %s\nfull RDO, every tool, one thread, no frame hashes; peak resident memory of each "
              "process; s: wall time; us/vf: CPU microseconds (user and system) per vertex-frame, which the machine's other\n"
              "load changes least; the ratios to the first row are of memory and of CPU time per vertex-frame\n\n",
              encoder.c_str(), decoder.c_str());
  try {
    std::vector<Row> rows;
    for (const int frames : lengths) {
      rows.push_back(measure_sequence(encoder, decoder, work, grid, frames));
      print(rows.back(), rows.front());
      std::fflush(stdout);
    }
    if (large > 1) {
      const Row big = measure_sequence(encoder, decoder, work, large, 3);
      print(big, big);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "d3dmc-scale-bench: %s\n", e.what());
    fs::remove_all(work);
    return 1;
  }
  fs::remove_all(work);
  return 0;
}
