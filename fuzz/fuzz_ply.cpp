// libFuzzer target: the strict PLY reader (ascii and binary).
#include <cstddef>
#include <cstdint>
#include <string>

#include "mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    d3dmc::meshio::parse_mesh("fuzz.ply", std::string(reinterpret_cast<const char*>(data), size));
  } catch (const d3dmc::meshio::MeshIoError&) {
  }
  return 0;
}
