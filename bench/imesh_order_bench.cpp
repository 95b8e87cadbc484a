// The I-mesh's size with each code of its vertex order (intra_order_mode, clause 7.4.4), against
// the same mesh in Draco's own order, on the first mesh of each sequence; the lattice is fitted to
// the whole sequence, as the encoder does.
//   d3dmc-imesh-bench [--position-bits N] [SEQUENCE_FOLDER ...]   (default: every shared sequence)
// Sizes are of the i_mesh unit (payload and 9 bytes of framing), without its frame_hash unit.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "encoder.h"
#include "intra_coder.h"
#include "lattice.h"
#include "mesh_io.h"
#include "vertex_map_coder.h"

using namespace d3dmc;

namespace {

constexpr uint64_t kHeaderBytes = 21;  // 7.3.4: the elements before draco_data
constexpr uint64_t kUnitFraming = 9;

uint64_t unit_bytes(const enc::IntraCoded& intra, uint64_t order_bits) {
  return kUnitFraming + kHeaderBytes + intra.draco.size() + (order_bits + 7) / 8;
}

uint64_t order_bits(const enc::IntraCoded& intra, uint32_t vertex_count) {
  switch (intra.mode) {
    case IntraOrderMode::edgebreaker_permuted: return enc::permutation_fixed_bits(intra.permutation);
    case IntraOrderMode::edgebreaker_delta_permuted: return enc::permutation_delta_bits(intra.permutation);
    case IntraOrderMode::edgebreaker_mapped:
      return enc::vertex_map_bits(intra.draco_points, intra.draco_faces, vertex_count, intra.map);
    default: return 0;
  }
}

// Order-0 empirical entropy, in bytes, of the differences of consecutive permutation values.
double delta_entropy_bytes(const std::vector<uint32_t>& permutation) {
  std::map<int64_t, double> counts;
  int64_t previous = 0;
  for (uint32_t v : permutation) {
    counts[int64_t(v) - previous] += 1;
    previous = v;
  }
  double bits = 0;
  for (const auto& [delta, n] : counts) bits -= n * std::log2(n / double(permutation.size()));
  return bits / 8;
}

void report(const std::string& folder, int position_bits) {
  std::vector<meshio::Mesh> frames;
  for (const std::string& f : meshio::list_sequence(folder)) frames.push_back(meshio::read_mesh(f));
  if (frames.empty()) throw std::runtime_error(folder + ": no frames");
  const enc::Lattice lattice = enc::Lattice::fit(frames, position_bits);
  std::vector<LatticePoint> points(frames[0].positions.size());
  for (size_t v = 0; v < points.size(); ++v) points[v] = lattice.to_lattice(frames[0].positions[v]);
  const std::vector<Triangle>& faces = frames[0].faces;
  const uint32_t n = uint32_t(points.size());
  const std::string name = std::filesystem::path(folder).filename().string();

  const enc::IntraCoded native = enc::encode_intra(points, faces, false, 0);
  const uint64_t native_bytes = unit_bytes(native, 0);
  std::printf("%s: %u vertices, %zu faces, %zu Draco points; Draco's order (mode 2): %llu bytes\n", name.c_str(), n,
              faces.size(), native.source_vertex.size(), (unsigned long long)native_bytes);
  struct Row {
    const char* what;
    IntraOrderMode forced;
    bool tool;
  };
  for (const Row& row : {Row{"1.0 encoder's choice", IntraOrderMode::sequential, false},
                         Row{"mode 1 (fixed-length permutation)", IntraOrderMode::edgebreaker_permuted, false},
                         Row{"mode 3 (se(v) differences)", IntraOrderMode::edgebreaker_delta_permuted, false},
                         Row{"mode 4 (CABAC vertex map)", IntraOrderMode::edgebreaker_mapped, true},
                         Row{"1.1 encoder's choice (order-map)", IntraOrderMode::sequential, true}}) {
    const enc::IntraCoded intra = enc::encode_intra(points, faces, true, 0, row.forced, row.tool);
    if (row.forced != IntraOrderMode::sequential && intra.mode != row.forced) {
      std::printf("  %-36s not possible (edgebreaker splits vertices)\n", row.what);
      continue;
    }
    const uint64_t bits = order_bits(intra, n);
    const uint64_t bytes = unit_bytes(intra, bits);
    std::printf("  %-36s mode %d: %7llu bytes (order %6llu), %.3f x Draco's order\n", row.what, int(intra.mode),
                (unsigned long long)bytes, (unsigned long long)((bits + 7) / 8), double(bytes) / double(native_bytes));
    if (row.forced == IntraOrderMode::edgebreaker_delta_permuted)
      std::printf("  %-36s %.0f bytes\n", "  entropy of the differences", delta_entropy_bytes(intra.permutation));
  }
}

}  // namespace

int main(int argc, char** argv) {
  int position_bits = 14;
  std::vector<std::string> folders;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--position-bits" && i + 1 < argc) position_bits = std::atoi(argv[++i]);
    else folders.push_back(arg);
  }
  if (folders.empty())
    for (const char* s : {"horse-gallop", "faerie-md2", "fox-walk", "morphsphere-globe"})
      if (std::filesystem::is_directory(std::string(D3DMC_SHARED_DATA) + "/" + s))
        folders.push_back(std::string(D3DMC_SHARED_DATA) + "/" + s);
  try {
    for (const std::string& f : folders) report(f, position_bits);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "d3dmc-imesh-bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
