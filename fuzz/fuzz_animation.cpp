// libFuzzer target: the animation file readers (glTF 2.0 .glb and .gltf, Quake MD2, the PC2 and
// MDD point caches over a base mesh, VRML97). The first byte chooses the format; the rest is
// the file, written to a temporary file as the readers take paths.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "animation_io.h"
#include "mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const char* const extensions[] = {".glb", ".gltf", ".md2", ".pc2", ".mdd", ".wrl"};
  if (size < 1) return 0;
  const std::string path = "/tmp/d3dmc-fuzz-" + std::to_string(getpid()) + extensions[data[0] % 6];
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
  }
  d3dmc::meshio::AnimationOptions options;
  options.base_mesh = D3DMC_SOURCE_DIR "/samples/fox-walk/frame_0000.obj";
  options.read.max_file_bytes = 1 << 20;
  try {
    d3dmc::meshio::read_animation(path, options);
  } catch (const d3dmc::meshio::MeshIoError&) {
  }
  std::remove(path.c_str());
  return 0;
}
