#include "mesh_lattice_cases.h"

#include <algorithm>
#include <string>

#include "encoder.h"
#include "lattice.h"

namespace d3dmc::conformance {

namespace {

std::vector<meshio::Mesh> faerie(size_t frames) {
  std::vector<std::string> files = meshio::list_sequence(D3DMC_SAMPLE_DIR "/faerie-md2");
  if (files.size() > frames) files.resize(frames);
  std::vector<meshio::Mesh> out;
  for (const std::string& f : files) out.push_back(meshio::read_mesh(f));
  return out;
}

// The axis along which the frames' lattice reaches LatticeMax (the longest side of the box).
int longest_axis(const std::vector<meshio::Mesh>& frames, int position_bits) {
  const enc::Lattice lattice = enc::Lattice::fit(frames, position_bits);
  const int32_t max = (int32_t{1} << position_bits) - 1;
  for (int c = 0; c < 3; ++c)
    for (const meshio::Mesh& m : frames)
      for (const auto& x : m.positions)
        if (lattice.to_lattice(x)[c] == max) return c;
  return 0;
}

}  // namespace

std::vector<Case> mesh_lattice_cases(const CaseBuilders& build) {
  std::vector<Case> out;
  {
    enc::EncoderConfig c;
    c.tools = enc::CodingTools::up_to_version_1_2();
    c.lambda = 1.5e-4;
    out.push_back(build.encoded_case(
        "MESHLAT_A_1",
        "The mesh lattice (version 1.2) as the reference encoder uses it, every tool on: a Quake-2 model whose "
        "frames each lie on a grid of their own (a byte per coordinate, a scale and an offset per frame); P-meshes "
        "with mesh_lattice_flag 1 are snapped to their grid (clause 8.4.8), coded in grid steps, others are coded "
        "without it (mesh_lattice_flag 0).",
        faerie(8), c, "samples/faerie-md2 frames 0-7", ""));
  }
  const std::vector<meshio::Mesh> fox = build.sample(5);
  const int bits = 12;
  const int axis = longest_axis(fox, bits);
  const int64_t lattice_max = (int64_t{1} << bits) - 1;
  // Identity along the other axes: a period of one lattice unit from 0.
  auto lattice = [axis](int64_t o, int64_t p, int64_t origin[3], int64_t period[3]) {
    for (int c = 0; c < 3; ++c) {
      origin[c] = c == axis ? o : 0;
      period[c] = c == axis ? p : 256;
    }
  };
  {
    enc::StreamOverrides overrides;
    overrides.mesh_lattice = [&](uint32_t mesh, int64_t origin[3], int64_t period[3]) {
      // Two points, 0 and LatticeMax + 2: the upper half rounds to the second and is clipped.
      if (mesh == 1) lattice(0, (lattice_max + 2) * 256, origin, period);
      else if (mesh == 2) lattice(lattice_max / 2, 3 * 256 + 77, origin, period);  // half the mesh below the origin
      else if (mesh == 3) lattice(5, 256, origin, period);  // a period of one lattice unit
      else return false;
      return true;
    };
    enc::EncoderConfig c;
    c.tools = enc::CodingTools::up_to_version_1_2();
    c.position_bits = bits;
    c.overrides = &overrides;
    out.push_back(build.encoded_case(
        "MESHLAT_B_1",
        "Mesh lattices the encoder would not choose, along the longest axis (period one lattice unit from 0, "
        "the identity, along the others): P-mesh 1 a lattice of period LatticeMax + 2 from 0, so that the "
        "upper half of the vertices rounds to its second point, above LatticeMax, and is clipped, the lower half to 0; P-mesh 2 "
        "one starting at LatticeMax / 2 with a period of 3.3 units (a fractional period), half the vertices "
        "below its origin; P-mesh 3 a period of one unit starting at 5; P-mesh 4 without a mesh lattice.",
        fox, c, "samples/fox-walk frames 0-4, 12-bit lattice",
        "overrides: mesh lattice of P-meshes 1, 2, 3 (see the description)\n"));
  }
  {
    enc::StreamOverrides overrides;
    overrides.min_version_minor = 2;
    enc::EncoderConfig c;
    c.tools = enc::CodingTools::up_to_version_1_2();
    c.overrides = &overrides;
    out.push_back(build.encoded_case(
        "MESHLAT_C_1",
        "A version 1.2 stream whose sequence header disables the mesh lattice (mesh_lattice_enabled_flag 0, then "
        "reserved_zero_5bits): its P-mesh headers carry no mesh_lattice_flag; otherwise every tool as the "
        "reference encoder chooses them.",
        std::vector<meshio::Mesh>(fox.begin(), fox.begin() + 4), c,
        "samples/fox-walk frames 0-3", "overrides: version_minor 2 (the encoder writes 1.1 when no frame lies on a grid)\n"));
  }
  {
    enc::StreamOverrides overrides;
    overrides.mesh_lattice = [&](uint32_t mesh, int64_t origin[3], int64_t period[3]) {
      if (mesh != 1) return false;
      lattice(0, 255, origin, period);
      return true;
    };
    enc::EncoderConfig c;
    c.tools = enc::CodingTools::up_to_version_1_2();
    c.position_bits = bits;
    c.overrides = &overrides;
    c.measure_quality = false;
    c.quant_distortion_weight = 1;  // as the committed stream was written
    std::vector<uint8_t> s = enc::encode_sequence(std::vector<meshio::Mesh>(fox.begin(), fox.begin() + 4), c).stream;
    out.push_back(build.reject_case("MESHLATRANGE_A_1", "out_of_range",
                                    "A mesh_lattice_period of 255, below one lattice unit (256): outside its static "
                                    "range (Table 7-1).",
                                    s, "encoded with every tool on a 12-bit lattice, P-mesh 1 written by "
                                       "the encoder with mesh_lattice_period 255 along the longest axis"));
  }
  return out;
}

}  // namespace d3dmc::conformance
