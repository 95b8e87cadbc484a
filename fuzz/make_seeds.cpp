// Writes the seed corpora of the fuzz targets from the conformance suite and the sample:
//   make_seeds OUT_FOLDER  ->  OUT_FOLDER/{stream,p_mesh,i_mesh,obj,ply}/...
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_seeds.h"
#include "animation_io.h"
#include "mesh_io.h"

namespace fs = std::filesystem;

namespace {

void write(const fs::path& file, const std::vector<uint8_t>& bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds OUT_FOLDER\n");
    return 2;
  }
  const fs::path out = argv[1];
  const fs::path suite = fs::path(D3DMC_SOURCE_DIR) / "conformance";
  int n = 0;
  for (const char* kind : {"streams", "reject"})
    for (const auto& folder : fs::directory_iterator(suite / kind)) {
      std::ifstream in(folder.path() / "stream.d3dmc", std::ios::binary);
      const std::vector<uint8_t> s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      if (!s.empty()) write(out / "stream" / folder.path().filename(), s);
    }
  // Payloads of the seed streams' units, each after the byte that selects its stream.
  const char* names[] = {"BASIC_A_1", "TOOLS_A_1", "TOOLS_C_1", "TOOLS_D_1",
                         "MODES_A_1", "MAP_B_1",   "RESID_A_1", "AFFINE_A_1", "LEAN_A_1"};
  for (size_t k = 0; k < sizeof names / sizeof names[0]; ++k) {
    std::ifstream in(suite / "streams" / names[k] / "stream.d3dmc", std::ios::binary);
    const std::vector<uint8_t> s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    int units = 0;
    for (size_t at = 6; at + 9 <= s.size() && units < 8;) {
      const size_t size = size_t(s[at + 1]) << 24 | size_t(s[at + 2]) << 16 | size_t(s[at + 3]) << 8 | s[at + 4];
      if (at + 9 + size > s.size()) break;
      if (s[at] == 2 || s[at] == 3) {
        std::vector<uint8_t> seed{uint8_t(k)};
        seed.insert(seed.end(), s.begin() + long(at + 5), s.begin() + long(at + 5 + size));
        write(out / (s[at] == 2 ? "i_mesh" : "p_mesh") / (std::string(names[k]) + "_" + std::to_string(units++)), seed);
        ++n;
      }
      at += 9 + size;
    }
  }
  // Mesh readers: a few sample frames, as OBJ and as binary PLY, and a small ascii PLY.
  const fs::path sample = fs::path(D3DMC_SOURCE_DIR) / "samples" / "fox-walk";
  int frames = 0;
  for (const auto& entry : fs::directory_iterator(sample)) {
    if (entry.path().extension() != ".obj" || frames >= 3) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    const std::vector<uint8_t> text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    write(out / "obj" / entry.path().filename(), text);
    fs::create_directories(out / "ply");
    d3dmc::meshio::write_mesh((out / "ply" / entry.path().filename().replace_extension(".ply")).string(),
                              d3dmc::meshio::read_mesh(entry.path().string()));
    ++frames;
  }
  const std::string ascii = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                            "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                            "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  write(out / "ply" / "ascii.ply", std::vector<uint8_t>(ascii.begin(), ascii.end()));
  // Texture coordinates: a vertex pair s t, and a face list texcoord of two values per corner.
  const std::string vertex_uv = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                "property float z\nproperty float s\nproperty float t\nelement face 1\n"
                                "property list uchar int vertex_indices\nend_header\n"
                                "0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n";
  write(out / "ply" / "vertex-uv.ply", std::vector<uint8_t>(vertex_uv.begin(), vertex_uv.end()));
  const std::string corner_uv = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                "property list uchar float texcoord\nend_header\n"
                                "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3 8 0 0 1 0 1 1 0 1\n";
  write(out / "ply" / "corner-uv.ply", std::vector<uint8_t>(corner_uv.begin(), corner_uv.end()));
  // Animation files, each after the byte that selects its format (fuzz_animation.cpp): the
  // committed glTF and MD2 files, and glTF text, point caches and VRML written from three frames.
  const char* const formats[] = {".glb", ".gltf", ".md2", ".pc2", ".mdd", ".wrl"};
  auto seed_file = [&](int format, const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::vector<uint8_t> seed{uint8_t(format)};
    seed.insert(seed.end(), std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    write(out / "animation" / (file.filename().string() + ".seed"), seed);
  };
  const fs::path data = fs::path(D3DMC_SOURCE_DIR) / "tests" / "data";
  seed_file(0, data / "Fox.glb");
  seed_file(2, data / "faerie.md2");
  std::vector<d3dmc::meshio::Mesh> three;
  for (const auto& entry : fs::directory_iterator(sample))
    if (entry.path().extension() == ".obj" && three.size() < 3) three.push_back(d3dmc::meshio::read_mesh(entry.path().string()));
  const fs::path scratch = out / "animation-scratch";
  fs::create_directories(scratch);
  for (int format : {1, 3, 4, 5}) {
    const fs::path file = scratch / (std::string("three") + formats[format]);
    d3dmc::meshio::write_animation(file.string(), three, {0.0, 1.0 / 30, 2.0 / 30});
    seed_file(format, file);
  }
  fs::remove_all(scratch);
  std::printf("seed corpora in %s (%d unit payloads, %d frames)\n", out.c_str(), n, frames);
  return 0;
}
