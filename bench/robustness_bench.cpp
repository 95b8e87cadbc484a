// The hostile cases of the robustness work, run against the command-line tools: for each, the
// exit status, the wall time and the peak resident memory of the child process. Ratios are to
// the decode of a valid stream of the same mesh, measured in the same run.
//   d3dmc-robustness-bench [DECODER [ENCODER]]   (default: the tools of this build)
// One case gives --canonical /dev/null. Decoders older than the output rules of this build
// renamed a temporary over their output, so as root such a decoder replaces /dev/null with a
// regular file: measure other builds as an unprivileged user.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "child_process.h"
#include "encoder.h"
#include "mesh_io.h"

namespace fs = std::filesystem;
using namespace d3dmc;
using bench::Run;
using bench::run;
using bench::measure_main;

namespace {

void put_be32(std::vector<uint8_t>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (24 - 8 * i)));
}
void append_unit(std::vector<uint8_t>& out, int type, const std::vector<uint8_t>& payload) {
  const size_t start = out.size();
  out.push_back(uint8_t(type));
  put_be32(out, uint32_t(payload.size()));
  out.insert(out.end(), payload.begin(), payload.end());
  put_be32(out, uint32_t(crc32(crc32(0L, Z_NULL, 0), out.data() + start, uInt(out.size() - start))));
}
struct Unit {
  int type;
  std::vector<uint8_t> payload;
};
std::vector<Unit> split(const std::vector<uint8_t>& s) {
  std::vector<Unit> units;
  for (size_t at = 6; at + 9 <= s.size();) {
    const size_t size = size_t(s[at + 1]) << 24 | size_t(s[at + 2]) << 16 | size_t(s[at + 3]) << 8 | s[at + 4];
    units.push_back({s[at], std::vector<uint8_t>(s.begin() + long(at + 5), s.begin() + long(at + 5 + size))});
    at += 9 + size;
  }
  return units;
}
void write(const fs::path& p, const std::vector<uint8_t>& bytes) {
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}
void sparse(const fs::path& p, const std::vector<uint8_t>& head, uint64_t size) {
  write(p, head);
  fs::resize_file(p, size);
}

// A grid of n x n vertices, two triangles per cell.
meshio::Mesh grid(int n) {
  meshio::Mesh m;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) m.positions.push_back({double(x), double(y), std::sin(0.1 * x) * std::cos(0.1 * y)});
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const uint32_t v = uint32_t(y * n + x);
      m.faces.push_back({v, v + 1, v + uint32_t(n)});
      m.faces.push_back({v + 1, v + uint32_t(n) + 1, v + uint32_t(n)});
    }
  return m;
}

// One I-mesh of the grid, then `p_meshes` all-zero P-meshes: the last P-mesh of an encode of
// identical frames, whose CABAC contexts have settled, repeated.
std::vector<uint8_t> frame_bomb(const std::vector<uint8_t>& two_frames, uint32_t p_meshes) {
  const std::vector<Unit> units = split(two_frames);
  std::vector<uint8_t> out(two_frames.begin(), two_frames.begin() + 6);
  for (const Unit& u : units) {
    if (u.type == 1) {
      std::vector<uint8_t> header = u.payload;
      uint32_t frames = p_meshes;
      for (const Unit& v : units) frames += v.type == 2 || v.type == 3;
      for (int i = 0; i < 4; ++i) header[size_t(i)] = uint8_t(frames >> (24 - 8 * i));
      append_unit(out, 1, header);
    } else if (u.type == 2 || u.type == 3) {
      append_unit(out, u.type, u.payload);
    }
  }
  for (uint32_t k = 0; k < p_meshes; ++k) append_unit(out, 3, units[units.size() - 2].payload);
  append_unit(out, 5, {});
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2 && std::string(argv[1]) == "--measure") return measure_main(argc, argv);
  const std::string self_dir = fs::canonical("/proc/self/exe").parent_path().parent_path().string();
  const std::string decoder = argc > 1 ? argv[1] : self_dir + "/decoder/d3dmc-dec";
  const std::string encoder = argc > 2 ? argv[2] : self_dir + "/encoder/d3dmc-enc";
  const fs::path work = fs::temp_directory_path() / ("d3dmc-robustness-" + std::to_string(getpid()));
  fs::create_directories(work);
  std::printf("decoder %s\nencoder %s\n\n", decoder.c_str(), encoder.c_str());

  // A valid stream of a 300 x 300 grid (90,000 vertices): two identical frames.
  enc::EncoderConfig config;
  config.mode = enc::Mode::direct;
  config.frame_hash = false;
  config.position_bits = 16;
  std::string tools_error;
  enc::parse_tools("paper", &config.tools, &tools_error);  // version 1.0: every P-mesh header alike
  const meshio::Mesh mesh = grid(300);
  const std::vector<uint8_t> two = enc::encode_sequence({mesh, mesh}, config).stream;
  write(work / "valid.d3dmc", two);
  enc::EncoderConfig zero = config;
  zero.mode = enc::Mode::rdo;
  const std::vector<uint8_t> settled = enc::encode_sequence(std::vector<meshio::Mesh>(80, mesh), zero).stream;

  std::vector<uint8_t> header(two.begin(), two.begin() + 6);
  // Draco header of the I-mesh claiming 2^28 - 1 faces (the I-mesh header keeps its count).
  std::vector<uint8_t> draco_bomb = two;
  {
    std::vector<Unit> units = split(two);
    for (Unit& u : units)
      if (u.type == 2) {
        const size_t at = two[5] >= 1 ? 18 : 17;  // draco_size (7.3.4)
        std::vector<uint8_t>& p = u.payload;
        const size_t draco = at + 4;
        // The Draco payload is sequential (the encoder's order-keeping default) or edgebreaker.
        size_t faces_at = draco + 11 + (p[draco + 8] == 1 ? 1 : 0);
        if (p[draco + 8] == 1) {  // edgebreaker: encoded vertices first
          while (p[faces_at] & 0x80) ++faces_at;
          ++faces_at;
        }
        size_t end = faces_at;
        while (p[end] & 0x80) ++end;
        ++end;
        const std::vector<uint8_t> claim = {0xFF, 0xFF, 0xFF, 0x7F};
        p.erase(p.begin() + long(faces_at), p.begin() + long(end));
        p.insert(p.begin() + long(faces_at), claim.begin(), claim.end());
        uint32_t size = uint32_t(p[at]) << 24 | uint32_t(p[at + 1]) << 16 | uint32_t(p[at + 2]) << 8 | p[at + 3];
        size = size - uint32_t(end - faces_at) + uint32_t(claim.size());
        for (int i = 0; i < 4; ++i) p[at + size_t(i)] = uint8_t(size >> (24 - 8 * i));
      }
    draco_bomb = header;
    for (const Unit& u : units) append_unit(draco_bomb, u.type, u.payload);
  }
  write(work / "draco_bomb.d3dmc", draco_bomb);
  sparse(work / "wrong_magic_1g.d3dmc", {'N', 'O', 'P', 'E'}, uint64_t(1) << 30);
  std::vector<uint8_t> oversized = header;
  oversized.push_back(1);
  put_be32(oversized, 0x7FFFFFF0u);
  sparse(work / "oversized_unit_1g.d3dmc", oversized, uint64_t(1) << 30);
  write(work / "frames_50.d3dmc", frame_bomb(settled, 50));
  write(work / "frames_400.d3dmc", frame_bomb(settled, 400));
  fs::create_directories(work / "sparse_obj");
  sparse(work / "sparse_obj" / "f_0000.obj", {'v', ' ', '0', ' ', '0', ' ', '0', '\n'}, uint64_t(1) << 30);

  struct Case {
    const char* name;
    std::vector<std::string> argv;
  };
  const std::string w = work.string();
  const std::vector<Case> cases = {
      {"valid 90k-vertex stream, 2 frames", {decoder, w + "/valid.d3dmc", "-q"}},
      {"Draco header claims 2^28 faces", {decoder, w + "/draco_bomb.d3dmc", "-q"}},
      {"wrong magic, 1 GiB file", {decoder, w + "/wrong_magic_1g.d3dmc", "-q"}},
      {"unit_size 2^31 - 16 in a 1 GiB file", {decoder, w + "/oversized_unit_1g.d3dmc", "-q"}},
      {"frame bomb: 90k vertices, 130 frames", {decoder, w + "/frames_50.d3dmc", "-q"}},
      {"frame bomb: 90k vertices, 480 frames", {decoder, w + "/frames_400.d3dmc", "-q"}},
      {"frame bomb, 480 frames to --canonical", {decoder, w + "/frames_400.d3dmc", "-q", "--canonical", "/dev/null"}},
      {"encoder: 1 GiB sparse OBJ frame", {encoder, w + "/sparse_obj", "-o", w + "/never.d3dmc", "-q", "--mode", "direct"}},
  };
  std::printf("%-42s %6s %9s %10s %9s\n", "case", "exit", "seconds", "peak MB", "x valid");
  double baseline = 0;
  for (const Case& c : cases) {
    const Run r = run(c.argv);
    if (baseline == 0) baseline = r.peak_mb;
    std::printf("%-42s %6d %9.3f %10.1f %9.2f\n", c.name, r.status, r.seconds, r.peak_mb, r.peak_mb / baseline);
    std::fflush(stdout);
  }
  if (!getenv("KEEP")) fs::remove_all(work);
  return 0;
}
